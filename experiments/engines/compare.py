"""Compare the scripted policies' episodes in the two engines: ``python compare.py RESULTS`` reads
``RESULTS/<engine>/<task>/episodes.csv`` and writes ``RESULTS/agreement.md``.

A policy agrees when its success rate is within ``SUCCESS_POINTS`` points of PyBullet's and its mean peak
contact force within ``FORCE_RATIO`` of PyBullet's (Track has no contact: its RMS tool pose error is shown).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

SUCCESS_POINTS = 5.0
FORCE_RATIO = 0.15
#: task folder -> (env id, the episode column compared beside success, its label, its scale to the label's unit)
METRICS = {
    "insert": ("PPS-Insert-v0", "peak_force", "mean peak contact force (N)", 1.0),
    "track": ("PPS-Track-v0", "rms_tracking_error", "mean RMS tool pose error (mm)", 1.0),
    "flush": ("PPS-Flush-v0", "peak_contact_force", "mean peak contact force (N)", 1.0),
}
CONTACT = ("insert", "flush")


def _policies(path: Path) -> dict[str, list[dict[str, str]]]:
    rows: dict[str, list[dict[str, str]]] = {}
    with path.open() as fh:
        for row in csv.DictReader(fh):
            rows.setdefault(row["policy"], []).append(row)
    return rows


def _summary(rows: list[dict[str, str]], column: str, scale: float) -> tuple[float, float, list[int]]:
    success = 100.0 * sum(r["success"] == "True" for r in rows) / len(rows)
    metric = scale * sum(float(r[column]) for r in rows) / len(rows)
    return success, metric, sorted(int(r["seed"]) for r in rows)


def compare(results: Path) -> list[str]:
    lines = [
        "# The scripted policies in PyBullet and in MuJoCo",
        "",
        f"`bash experiments/engines/run.sh`: 200 episodes per policy, the same seeds in both engines. A policy"
        f" agrees when its success is within {SUCCESS_POINTS:g} points of PyBullet's and, in a contact task, its mean"
        f" peak contact force within {FORCE_RATIO:.0%} of PyBullet's.",
        "",
        "| task | policy | seeds | success PyBullet / MuJoCo (%) | metric | PyBullet | MuJoCo | MuJoCo / PyBullet |"
        " agrees |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    agree_all = True
    for task, (env_id, column, label, scale) in METRICS.items():
        bullet = _policies(results / "pybullet" / task / "episodes.csv")
        mujoco = _policies(results / "mujoco" / task / "episodes.csv")
        for policy, rows in bullet.items():
            s_b, m_b, seeds_b = _summary(rows, column, scale)
            s_m, m_m, seeds_m = _summary(mujoco[policy], column, scale)
            assert seeds_b == seeds_m, f"{task} {policy}: the engines ran other episodes"
            ratio = m_m / m_b
            ok = abs(s_m - s_b) <= SUCCESS_POINTS and (task not in CONTACT or abs(ratio - 1) <= FORCE_RATIO)
            agree_all &= ok
            lines.append(
                f"| {env_id} | {policy} | {seeds_b[0]}-{seeds_b[-1]} | {s_b:.1f} / {s_m:.1f} | {label} | {m_b:.3g} |"
                f" {m_m:.3g} | {ratio:.2f} | {'yes' if ok else 'no'} |"
            )
    lines += ["", f"Every policy agrees: {'yes' if agree_all else 'no'}.", "", *_shipped(results)]
    return lines


def _shipped(results: Path) -> list[str]:
    """The shipped policy (trained on PyBullet) beside ``stiff`` in each engine, on the same episodes."""
    lines = [
        "## The shipped policy, trained on PyBullet, in each engine",
        "",
        "| engine | policy | seeds | success (%) | mean peak contact force (N) |",
        "|---|---|---|---|---|",
    ]
    for engine in ("pybullet", "mujoco"):
        for policy, rows in _policies(results / engine / "shipped" / "episodes.csv").items():
            success, force, seeds = _summary(rows, "peak_force", 1.0)
            lines.append(f"| {engine} | {policy} | {seeds[0]}-{seeds[-1]} | {success:.1f} | {force:.3g} |")
    return [*lines, ""]


if __name__ == "__main__":
    results = Path(sys.argv[1])
    (results / "agreement.md").write_text("\n".join(compare(results)))
    print(f"wrote {results / 'agreement.md'}")
