"""A sweep's statistics over seeds: ``summary.md``, ``summary.csv``, ``curves.csv`` and plots.

Read from the trials' run directories (``trial.yaml``, ``final_eval.csv``, ``eval_log.csv``) and the
scripted policies' ``scripted_eval.csv``: per configuration, the final success rate and mean peak contact
force over seeds as IQM with 95 % bootstrap intervals, the probability of improvement over the baseline
configuration, and learning curves (median and interquartile range over seeds against env steps).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..evaluation.protocol import INSERT_PROTOCOL
from ..evaluation.report import wilson_interval
from ..evaluation.rollouts import read_episodes
from ..ppo.recipe import load_recipe
from ..runs import EVAL_LOG, FINAL_EVAL, RECIPE_RECORD, TRIAL_RECORD
from ..stats import Estimate, improvement_estimate, iqm_estimate

__all__ = ["TrialResult", "collect", "learning_curves", "write_summary"]


@dataclass(frozen=True)
class TrialResult:
    """One finished trial: its configuration, seed, final success rate and mean peak force (N) on the
    ``episodes`` held-out episodes, the mean shape delta (deg) in free space and in contact (NaN for a task
    that does not record it), its eval log (env steps, success rate, mean peak force) and, for a staged recipe,
    its training wall time (s; NaN when the trial does not record it)."""

    configuration: str
    seed: int
    success: float
    peak_force: float
    curve: np.ndarray  # (evaluations, 3)
    episodes: int = 0
    delta_free: float = float("nan")
    delta_contact: float = float("nan")
    train_seconds: float = float("nan")  # the training's wall time (a staged recipe's stages together), s
    stage_starts: tuple[int, ...] = ()  # env steps at which each stage after the first began (a staged recipe)

    @property
    def switches(self) -> bool:
        """Whether the policy turns compliant in contact: its mean contact delta is at most the benchmark's
        ``INSERT_PROTOCOL.max_delta_contact`` (deg)."""
        return bool(self.delta_contact <= INSERT_PROTOCOL.max_delta_contact)


def _mean_column(rows: list[dict[str, Any]], name: str) -> float:
    """The mean of a column over the episodes that have a finite value in it (NaN when none has)."""
    values = np.array([r[name] for r in rows if name in r], dtype=float)
    values = values[np.isfinite(values)]
    return float(values.mean()) if len(values) else float("nan")


def _read_csv(path: Path) -> list[dict[str, str]]:
    with open(path) as fh:
        return list(csv.DictReader(fh))


def collect(out: Path) -> list[TrialResult]:
    """Every trial of the sweep in ``out`` that finished its final evaluation, by configuration and seed."""
    results = []
    for trial in sorted((out / "runs").glob(f"*/{TRIAL_RECORD}")):
        run = trial.parent
        if not (run / FINAL_EVAL).exists():
            continue
        meta = yaml.safe_load(trial.read_text())
        rows = read_episodes(run / FINAL_EVAL)
        log = _read_csv(run / EVAL_LOG) if (run / EVAL_LOG).exists() else []
        curve = np.array(
            [[float(r["timesteps"]), float(r["success_rate"]), float(r["mean_peak_contact_force"])] for r in log]
        ).reshape(-1, 3)
        results.append(
            TrialResult(
                meta["configuration"],
                int(meta["seed"]),
                float(np.mean([r["success"] for r in rows])),
                float(np.mean([r["peak_force"] for r in rows])),
                curve,
                len(rows),
                _mean_column(rows, "delta_free"),
                _mean_column(rows, "delta_contact"),
                *_recipe_figures(run),
            )
        )
    return sorted(results, key=lambda t: (t.configuration, t.seed))  # seed 10 after 9, not after 1


def _recipe_figures(run: Path) -> tuple[float, tuple[int, ...]]:
    """A staged run's training wall time (s; its stages' ``seconds`` in ``recipe.yaml`` together) and the env
    steps at which each stage after the first began; NaN and none without a recipe record."""
    if not (run / RECIPE_RECORD).exists():
        return float("nan"), ()
    stages = yaml.safe_load((run / RECIPE_RECORD).read_text())["stages"]
    seconds = float(sum(stage.get("seconds", float("nan")) for stage in stages))
    return seconds, tuple(int(stage["env_steps"]) for stage in stages[:-1] if stage.get("env_steps"))


def _budget(spec: Any) -> int:
    """A trial's env steps: the sweep's ``n_timesteps``, or its base config's (a staged recipe's in all)."""
    return spec.n_timesteps if spec.n_timesteps is not None else load_recipe(spec.base_config).n_timesteps


TRIAL_FIELDS = (
    "configuration",
    "seed",
    "episodes",
    "success",
    "success_low",
    "success_high",
    "peak_force",
    "delta_free",
    "delta_contact",
    "switches",
    "train_seconds",
)


def _trial_values(t: TrialResult) -> list[Any]:
    low, high = wilson_interval(round(t.success * t.episodes), t.episodes)
    return [
        t.configuration,
        t.seed,
        t.episodes,
        t.success,
        low,
        high,
        t.peak_force,
        t.delta_free,
        t.delta_contact,
        t.switches if np.isfinite(t.delta_contact) else "",
        t.train_seconds,
    ]


def _trial_lines(trials: list[TrialResult]) -> list[str]:
    """The per-trial table of the summary: each seed's held-out success (Wilson 95 % interval), mean peak
    force, mean delta in free space and in contact, and whether it switches."""
    lines = [
        "",
        "Per trial, on the held-out episodes (success with its Wilson 95 % interval; a policy switches when its mean "
        f"contact delta is at most {INSERT_PROTOCOL.max_delta_contact:g} deg):",
        "",
        "| configuration | seed | success [95 % CI] | mean peak force (N) | delta free / contact (deg) | switches "
        "| training wall time (min) |",
        "|---|---|---|---|---|---|---|",
    ]
    for t in trials:
        _, _, _, success, low, high, peak, free, contact, switches, seconds = _trial_values(t)
        switch = "-" if switches == "" else ("yes" if switches else "no")
        minutes = f"{seconds / 60:.0f}" if np.isfinite(seconds) else "-"
        lines.append(
            f"| {t.configuration} | {t.seed} | {success:.3f} [{low:.3f}, {high:.3f}] | {peak:.1f} | "
            f"{free:.1f} / {contact:.1f} | {switch} | {minutes} |"
        )
    for name in dict.fromkeys(t.configuration for t in trials):
        sel = [t for t in trials if t.configuration == name and np.isfinite(t.delta_contact)]
        if sel:
            lines.append(f"\n{name}: {sum(t.switches for t in sel)} of {len(sel)} seeds switch.")
    return lines


def learning_curves(trials: list[TrialResult]) -> dict[str, np.ndarray]:
    """Per configuration: rows (env steps, success median, q25, q75, peak force median, q25, q75) at the
    evaluation steps that every seed reached."""
    curves = {}
    for name in dict.fromkeys(t.configuration for t in trials):
        logs = [t.curve for t in trials if t.configuration == name and len(t.curve)]
        if not logs:
            continue
        n = min(len(c) for c in logs)
        stack = np.stack([c[:n] for c in logs])  # (seeds, evaluations, 3)
        q = np.percentile(stack[:, :, 1:], [50, 25, 75], axis=0)  # (3, evaluations, 2)
        curves[name] = np.column_stack(
            [stack[0, :, 0], q[0, :, 0], q[1, :, 0], q[2, :, 0], q[0, :, 1], q[1, :, 1], q[2, :, 1]]
        )
    return curves


def _configuration_rows(trials: list[TrialResult], baseline: str | None) -> list[dict[str, Any]]:
    rows = []
    names = list(dict.fromkeys(t.configuration for t in trials))
    base = [t for t in trials if t.configuration == baseline]
    for name in names:
        sel = [t for t in trials if t.configuration == name]
        success = np.array([t.success for t in sel])
        force = np.array([t.peak_force for t in sel])
        row: dict[str, Any] = {
            "configuration": name,
            "seeds": " ".join(str(t.seed) for t in sel),
            "success": iqm_estimate(success),
            "peak_force": iqm_estimate(force),
        }
        if base and name != baseline:
            base_success, base_force = np.array([t.success for t in base]), np.array([t.peak_force for t in base])
            row["improvement_success"] = improvement_estimate(success, base_success)
            row["improvement_force"] = improvement_estimate(force, base_force, higher_is_better=False)
        rows.append(row)
    return rows


def _scripted_rows(out: Path) -> list[str]:
    path = out / "scripted_eval.csv"
    if not path.exists():
        return []
    rows = read_episodes(path)
    lines = []
    for policy in dict.fromkeys(r["policy"] for r in rows):
        sel = [r for r in rows if r["policy"] == policy]
        k = sum(r["success"] for r in sel)
        lo, hi = wilson_interval(k, len(sel))
        force = np.mean([r["peak_force"] for r in sel])
        lines.append(
            f"| {policy} (scripted) | - | {k / len(sel):.3f} [{lo:.3f}, {hi:.3f}] (Wilson) | {force:.1f} | - | - |"
        )
    return lines


def _cell(e: Estimate | None) -> str:
    return "-" if e is None else str(e)


def _plot(curves: dict[str, np.ndarray], out: Path, stage_starts: tuple[int, ...] = ()) -> None:
    """The curves against env steps (in millions), with a dashed line where each later stage of a recipe began."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), dpi=100)
    for i, (name, c) in enumerate(curves.items()):
        for ax, (mid, lo, hi) in zip(axes, ((1, 2, 3), (4, 5, 6)), strict=True):
            ax.plot(c[:, 0], c[:, mid], color=f"C{i}", label=name)
            ax.fill_between(c[:, 0], c[:, lo], c[:, hi], color=f"C{i}", alpha=0.2)
    axes[0].set_ylabel("evaluation success rate")
    axes[1].set_ylabel("mean peak contact force (N)")
    for ax in axes:
        for start in stage_starts:
            ax.axvline(start, color="0.5", ls="--", lw=0.8)
        ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 1e6:g}"))
        ax.set_xlabel("env steps (millions)" + ("; dashed: a stage begins" if stage_starts else ""))
        ax.grid(True, lw=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("median and interquartile range over seeds", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "learning_curves.png")
    plt.close(fig)


def _curves_note(trials: list[TrialResult]) -> str:
    note = "Curves: the training's evaluations (`curves.csv`; per trial: `runs/*/eval_log.csv`)"
    if any(t.stage_starts for t in trials):
        note += ", each stage's on its own training env, counted in env steps from the recipe's start"
    return note + "."


def write_summary(spec: Any, out: Path, command: str) -> Path:
    """Write ``summary.md``, ``summary.csv`` (per configuration), ``trials.csv`` (per trial), ``curves.csv`` and
    ``learning_curves.png`` into ``out``."""
    trials = collect(out)
    rows = _configuration_rows(trials, spec.baseline)
    fields = ["configuration", "seeds", "success", "peak_force", "improvement_success", "improvement_force"]
    with open(out / "summary.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(
            [
                f"{f}{s}" if f not in ("configuration", "seeds") else f
                for f in fields
                for s in (("",) if f in ("configuration", "seeds") else ("", "_low", "_high"))
            ]
        )
        for r in rows:
            line: list[Any] = [r["configuration"], r["seeds"]]
            for f in fields[2:]:
                e = r.get(f)
                line += [e.value, e.low, e.high] if e is not None else ["", "", ""]
            writer.writerow(line)
    with open(out / "trials.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(TRIAL_FIELDS)
        writer.writerows(_trial_values(t) for t in trials)
    curves = learning_curves(trials)
    with open(out / "curves.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(
            [
                "configuration",
                "timesteps",
                "success_median",
                "success_q25",
                "success_q75",
                "force_median",
                "force_q25",
                "force_q75",
            ]
        )
        for name, c in curves.items():
            writer.writerows([name, *row] for row in c.tolist())
    if curves:
        _plot(curves, out, next((t.stage_starts for t in trials if t.stage_starts), ()))
    ev = spec.evaluation
    base = f"`{spec.baseline}`" if spec.baseline else "none named"
    lines = [
        "# Sweep summary",
        "",
        f"`{command}`",
        "",
        f"{len(trials)} finished trials of {_budget(spec):,} env steps each; final evaluation on {ev.episodes} "
        f"held-out episodes, seeds {ev.seed}-{ev.seed + ev.episodes - 1} (disjoint from training, training-evaluation "
        "and demonstration seeds), the same for every trial and for the scripted policies.",
        "",
        "Per configuration over seeds: IQM with 95 % percentile-bootstrap intervals (2000 resamples; with fewer "
        "than 4 seeds the IQM trims none and is the mean, which the cell says); probability "
        f"of improvement over the baseline ({base}): that a seed of this configuration beats a seed of the baseline "
        "(higher success; lower peak force).",
        "",
        "| configuration | seeds | final success, IQM [95 % CI] | mean peak contact force (N), IQM [95 % CI] "
        "| P(improvement) success | P(improvement) force |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['configuration']} | {r['seeds']} | {r['success']} | {r['peak_force']} | "
            f"{_cell(r.get('improvement_success'))} | {_cell(r.get('improvement_force'))} |"
        )
    lines += _scripted_rows(out)
    lines += _trial_lines(trials)
    if curves:
        lines += ["", "![learning curves](learning_curves.png)", "", _curves_note(trials)]
    path = out / "summary.md"
    path.write_text("\n".join(lines) + "\n")
    return path
