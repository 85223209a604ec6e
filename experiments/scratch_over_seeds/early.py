"""Each trial's first training steps from its committed records, beside its final result: what a run that ends
without switching did differently from one that switches.

    python experiments/scratch_over_seeds/early.py [--until 200000]

Per trial of ``results/sweep_1m`` and ``results/budget_409600``: the final success on the held-out episodes and
whether the policy switches (``trials.csv``), then at each training evaluation up to ``--until`` env steps the
evaluation's success, mean shape delta in free space and in contact (deg) and the policy's exploration noise on
the shape action (``eval_log.csv``), and the curriculum's difficulty at that step (``curriculum.csv``). Writes
``results/early.md``.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SWEEPS = (HERE / "results" / "sweep_1m", HERE / "results" / "budget_409600")
OUT = HERE / "results" / "early.md"
UNTIL = 200_000


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _number(row: dict[str, str], key: str) -> float:
    """A column's value, NaN where the log has no such column (written before it existed) or left it empty."""
    value = row.get(key) or "nan"
    return float(value)


def difficulty_at(curriculum: list[dict[str, str]], step: float) -> float:
    """The curriculum's difficulty at env step ``step``: the last raise at or before it (its log starts at 0)."""
    reached = [float(r["difficulty"]) for r in curriculum if float(r["timesteps"]) <= step]
    return reached[-1] if reached else float("nan")


def _cell(success: float, free: float, contact: float, std: float, difficulty: float) -> str:
    def num(x: float, fmt: str) -> str:
        return "-" if math.isnan(x) else format(x, fmt)

    return (
        f"{num(100 * success, '.0f')} % / {num(free, '.0f')}, {num(contact, '.0f')} deg / "
        f"{num(std, '.2f')} / {num(difficulty, '.1f')}"
    )


def trial_lines(sweep: Path, until: int) -> list[str]:
    """One table row per trial of ``sweep`` (a ``pps-sweep --records`` folder); its columns are the steps of the
    training evaluations up to ``until``, the same for every trial."""
    trials = _rows(sweep / "trials.csv")
    lines = []
    steps: list[int] | None = None
    for t in trials:
        run = sweep / "runs" / f"{t['configuration']}_s{t['seed']}"
        log = [r for r in _rows(run / "eval_log.csv") if int(r["timesteps"]) <= until]
        curriculum = _rows(run / "curriculum.csv") if (run / "curriculum.csv").exists() else []
        these = [int(r["timesteps"]) for r in log]
        if steps is None:
            steps = these
        elif these != steps:
            raise ValueError(f"{run}: training evaluations at {these}, the sweep's first trial at {steps}")
        cells = [
            _cell(
                _number(r, "success_rate"),
                _number(r, "mean_delta_free"),
                _number(r, "mean_delta_contact"),
                _number(r, "shape_action_std"),
                difficulty_at(curriculum, int(r["timesteps"])),
            )
            for r in log
        ]
        final = f"{100 * float(t['success']):.1f} %, {'switches' if t['switches'] == 'True' else 'no switch'}"
        lines.append(f"| {t['seed']} | {final} | " + " | ".join(cells) + " |")
    header = "| seed | held-out success, switching | " + " | ".join(f"{s:,} steps" for s in steps or []) + " |"
    return [header, "|---|---|" + "---|" * len(steps or []), *lines]


def report(sweeps: tuple[Path, ...], until: int) -> str:
    parts = [
        f"Each training evaluation up to {until:,} env steps: success / mean delta in free space, in contact / "
        "the shape action's exploration noise (std, action units) / the curriculum's difficulty.",
    ]
    for sweep in sweeps:
        parts += ["", f"`{sweep.name}`:", "", *trial_lines(sweep, until)]
    return "\n".join(parts) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sweeps", type=Path, nargs="+", default=list(SWEEPS), help="pps-sweep --records folders")
    parser.add_argument("--until", type=int, default=UNTIL, help="the last env step shown")
    parser.add_argument("--out", type=Path, default=OUT, help="the report to write (- for standard output only)")
    args = parser.parse_args(argv)
    if args.until < 1:
        raise SystemExit(f"--until must be a positive number of env steps, got {args.until}")
    text = report(tuple(args.sweeps), args.until)
    print(text, end="")
    if str(args.out) != "-":
        args.out.write_text(f"# The first training steps\n\n`python experiments/scratch_over_seeds/early.py`\n\n{text}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
