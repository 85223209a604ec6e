"""Each trial's first training steps from its committed records, beside its final result: what a run that ends
without switching did differently from one that switches.

    python experiments/scratch_over_seeds/early.py [--until 200000]

Per trial of ``results/sweep_1m`` and ``results/budget_409600``: the final success on the held-out episodes and
whether the policy switches (``trials.csv``), then at each training evaluation up to ``--until`` env steps the
evaluation's success, mean shape delta in free space and in contact (deg) and the policy's exploration noise on
the shape action (``eval_log.csv``), and the curriculum's difficulty at that step (``curriculum.csv``). Then, per
trial, where the curriculum reached the full task, the first training evaluation that switches, and how much
learning the trial's learning-rate schedule (``config.yaml``) gave after the curriculum, up to that evaluation
and up to the run's end. Writes ``results/early.md``.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

import yaml
from pps_agents.evaluation.protocol import INSERT_PROTOCOL

HERE = Path(__file__).resolve().parent
SWEEPS = (HERE / "results" / "sweep_1m", HERE / "results" / "budget_409600")
OUT = HERE / "results" / "early.md"
UNTIL = 200_000
#: a policy switches when its mean contact delta is at most this (deg), as the sweep's summary says
SWITCH_DEG = INSERT_PROTOCOL.max_delta_contact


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
        lines.append(f"| {t['configuration']} | {t['seed']} | {final} | " + " | ".join(cells) + " |")
    header = "| configuration | seed | held-out success, switching | " + " | ".join(f"{s:,} steps" for s in steps or [])
    return [header + " |", "|---|---|---|" + "---|" * len(steps or []), *lines]


def full_rate_steps(start: float, end: float, horizon: float) -> float:
    """Env steps at the full learning rate that a ``lin_<x>`` schedule falling to 0 at env step ``horizon``
    (inf: a constant rate) gives from step ``start`` to ``end``: the integral of ``1 - t / horizon``."""
    end = min(end, horizon)
    if end <= start:
        return 0.0
    return (end - start) - (0.0 if math.isinf(horizon) else (end**2 - start**2) / (2 * horizon))


def schedule_of(run: Path) -> tuple[int, float] | None:
    """A kept trial's budget and the env step at which its learning rate reaches 0 (inf for a constant rate),
    from its ``config.yaml``: ``max(n_timesteps, schedule_min_timesteps)`` for ``lin_<x>``; None without it."""
    if not (run / "config.yaml").exists():
        return None
    section = next(iter(yaml.safe_load((run / "config.yaml").read_text()).values()))
    budget = int(section["n_timesteps"])
    if not str(section["hyperparameters"].get("learning_rate", "")).startswith("lin_"):
        return budget, math.inf
    return budget, float(max(budget, section.get("schedule_min_timesteps") or 0))


def _first_step(rows: list[dict[str, str]], key: str, passes) -> float:
    found = [float(r["timesteps"]) for r in rows if passes(_number(r, key))]
    return found[0] if found else math.nan


def schedule_lines(sweep: Path) -> list[str]:
    """One row per trial: where its curriculum reached the full task, its first training evaluation that
    switches, and the learning it had after the curriculum (env steps at the full rate) up to that evaluation
    and up to the end of the run."""
    lines = []
    for t in _rows(sweep / "trials.csv"):
        run = sweep / "runs" / f"{t['configuration']}_s{t['seed']}"
        schedule = schedule_of(run)
        curriculum = _rows(run / "curriculum.csv") if (run / "curriculum.csv").exists() else []
        log = _rows(run / "eval_log.csv")
        done = _first_step(curriculum, "difficulty", lambda d: d >= 1.0 - 1e-9)
        switched = _first_step(log, "mean_delta_contact", lambda d: d <= SWITCH_DEG)
        if schedule is None or math.isnan(done):
            to_switch = to_end = math.nan
        else:
            budget, horizon = schedule
            to_end = full_rate_steps(done, budget, horizon)
            to_switch = full_rate_steps(done, switched, horizon) if not math.isnan(switched) else math.nan
        cells = ["-" if math.isnan(v) else f"{v / 1000:,.0f} k" for v in (done, switched, to_switch, to_end)]
        final = f"{100 * float(t['success']):.1f} %, {'switches' if t['switches'] == 'True' else 'no switch'}"
        lines.append(f"| {t['configuration']} | {t['seed']} | {final} | " + " | ".join(cells) + " |")
    header = (
        "| configuration | seed | held-out success, switching | curriculum at 1.0 | first switching evaluation | "
        "learning from the curriculum's end to that evaluation | learning from the curriculum's end to the run's end |"
    )
    return [header, "|---|---|---|---|---|---|---|", *lines]


def report(sweeps: tuple[Path, ...], until: int) -> str:
    parts = [
        f"Each training evaluation up to {until:,} env steps: success / mean delta in free space, in contact / "
        "the shape action's exploration noise (std, action units) / the curriculum's difficulty.",
    ]
    for sweep in sweeps:
        parts += ["", f"`{sweep.name}`:", "", *trial_lines(sweep, until)]
    parts += [
        "",
        "## Learning after the curriculum",
        "",
        "Per trial, env steps: where the curriculum reached the full task (difficulty 1.0), the first training "
        f"evaluation whose mean contact delta is at most {SWITCH_DEG:g} deg, and the learning the schedule gave "
        "from the curriculum's end to that evaluation and to the run's end, in env steps at the full learning "
        "rate (the integral of the rate over the start rate; a run of the 1 M schedule reaching 400 k steps "
        "after a curriculum that ended at 130 k has 198 k).",
    ]
    for sweep in sweeps:
        parts += ["", f"`{sweep.name}`:", "", *schedule_lines(sweep)]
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
