"""Learned policies at two designs, against the scripted policies' gap between the same designs.

The shipped recipe trained at the paper's index-optimal tilt (gamma 90 deg, ``results/learned``, from
``learned.yaml``) and at the study's task-optimal one (gamma 60 deg, the default design,
``../recipe_seeds/previous_model/results``), each over its training seeds and on the same held-out episodes,
beside the scripted policies run on each robot over those episodes, with how the failed episodes ended (a physics
fault, a damaging force, stuck). Writes
``results/learned_comparison.md``::

    python experiments/design_study/learned.py

A design's learned score is the IQM over its seeds of each seed's success rate and mean peak contact force, with
a 95 % bootstrap interval over seeds; P(improvement) is the probability that a seed trained at the task-optimal
tilt beats one trained at the index-optimal tilt. A scripted policy's gap is the difference of its means over the
episodes, with a 95 % bootstrap interval that resamples the episodes in pairs (the same seed on both robots).
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections import Counter
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from pps_agents.evaluation.report import wilson_interval
from pps_agents.evaluation.rollouts import OUTCOMES, read_episodes
from pps_agents.runs import FINAL_EVAL
from pps_agents.stats import (
    MIN_RUNS_TO_TRIM,
    Estimate,
    improvement_estimate,
    iqm_difference_estimate,
    iqm_estimate,
    paired_difference_estimate,
)

HERE = Path(__file__).resolve().parent
INDEX_OPTIMAL = HERE / "results" / "learned"
TASK_OPTIMAL = HERE.parent / "recipe_seeds" / "previous_model" / "results"
OUT = HERE / "results" / "learned_comparison.md"


@dataclass(frozen=True)
class Design:
    """One design's sweep records: its trials (one configuration, one row per training seed) and the scripted
    policies' episodes on its robot."""

    label: str
    seeds: tuple[int, ...]
    success: np.ndarray  # per training seed, fraction
    peak_force: np.ndarray  # per training seed, mean over the episodes, N
    episodes: int
    first_episode: int
    scripted: dict[str, list[dict]]  # policy -> its episodes, ordered by episode seed
    learned_outcomes: Counter[str]  # how the trained policies' episodes ended, over all seeds


def load_design(label: str, folder: Path) -> Design:
    """The records a ``pps-sweep --records`` run left in ``folder`` (``trials.csv``, ``scripted_eval.csv``)."""
    with open(folder / "trials.csv", newline="") as fh:
        trials = list(csv.DictReader(fh))
    configurations = {t["configuration"] for t in trials}
    if len(configurations) != 1:
        raise ValueError(f"{folder}/trials.csv: expected the trials of one configuration, got {sorted(configurations)}")
    episodes = {int(t["episodes"]) for t in trials}
    if len(episodes) != 1:
        raise ValueError(f"{folder}/trials.csv: the trials were evaluated on different episode counts {episodes}")
    scripted: dict[str, list[dict]] = {}
    for row in read_episodes(folder / "scripted_eval.csv"):
        scripted.setdefault(row["policy"], []).append(row)
    for rows in scripted.values():
        rows.sort(key=lambda r: r["seed"])
    first = int(min(r["seed"] for rows in scripted.values() for r in rows))
    outcomes: Counter[str] = Counter()
    for t in trials:
        outcomes.update(
            r["outcome"] for r in read_episodes(folder / "runs" / f"{t['configuration']}_s{t['seed']}" / FINAL_EVAL)
        )
    return Design(
        label=label,
        seeds=tuple(int(t["seed"]) for t in trials),
        success=np.array([float(t["success"]) for t in trials]),
        peak_force=np.array([float(t["peak_force"]) for t in trials]),
        episodes=episodes.pop(),
        first_episode=first,
        scripted=scripted,
        learned_outcomes=outcomes,
    )


def _failures(outcomes: Counter[str]) -> str:
    """How the failed episodes ended (``OUTCOMES`` after the success), e.g. "physics 11, damage 31"; "-" for none."""
    counts = [f"{o} {outcomes[o]}" for o in OUTCOMES[1:] if outcomes[o]]
    return ", ".join(counts) if counts else "-"


def _scripted_cell(rows: list[dict]) -> str:
    k = sum(r["success"] for r in rows)
    low, high = wilson_interval(k, len(rows))
    force = np.mean([r["peak_force"] for r in rows])
    return (
        f"{k / len(rows):.3f} [{low:.3f}, {high:.3f}] / {force:.1f} / {_failures(Counter(r['outcome'] for r in rows))}"
    )


def _plain(e: Estimate) -> str:
    """``e`` without its note (the table says once that an IQM of few seeds is their mean)."""
    return str(replace(e, note=""))


def _pct(e: Estimate) -> str:
    return f"{100 * e.value:+.1f} [{100 * e.low:+.1f}, {100 * e.high:+.1f}]"


def _newton(e: Estimate) -> str:
    return f"{e.value:+.2f} [{e.low:+.2f}, {e.high:+.2f}]"


def comparison(task: Design, index: Design) -> str:
    """The markdown report: both designs' learned and scripted figures, and each policy's gap, ``task`` minus
    ``index`` (a positive success gap and a negative force gap favour ``task``)."""
    if (task.episodes, task.first_episode) != (index.episodes, index.first_episode):
        raise ValueError(
            f"the designs were evaluated on different episodes: {task.episodes} from {task.first_episode} "
            f"against {index.episodes} from {index.first_episode}"
        )
    policies = [p for p in task.scripted if p in index.scripted]
    for p in policies:
        if [r["seed"] for r in task.scripted[p]] != [r["seed"] for r in index.scripted[p]]:
            raise ValueError(f"scripted policy {p}: the two designs ran different episode seeds")
    lines = [
        f"The shipped recipe at {task.label} (training seeds {' '.join(map(str, task.seeds))}) and at {index.label} "
        f"(training seeds {' '.join(map(str, index.seeds))}); every policy on the held-out episodes "
        f"{task.first_episode}-{task.first_episode + task.episodes - 1}, the scripted ones on each robot.",
        "",
        f"| policy | {task.label}: success / mean peak force (N) / failed episodes | {index.label}: the same |",
        "|---|---|---|",
    ]
    task_success, task_force = iqm_estimate(task.success), iqm_estimate(task.peak_force)
    index_success, index_force = iqm_estimate(index.success), iqm_estimate(index.peak_force)
    cells = [
        f"{_plain(s)} / {_plain(f)} / {_failures(d.learned_outcomes)} (of {len(d.seeds) * d.episodes})"
        for d, s, f in ((task, task_success, task_force), (index, index_success, index_force))
    ]
    lines.append(f"| learned (IQM over seeds) | {cells[0]} | {cells[1]} |")
    lines += [
        f"| {p} (scripted) | {_scripted_cell(task.scripted[p])} | {_scripted_cell(index.scripted[p])} |"
        for p in policies
    ]
    fewest = min(len(task.seeds), len(index.seeds))
    if fewest < MIN_RUNS_TO_TRIM:
        lines += ["", f"With {fewest} < {MIN_RUNS_TO_TRIM} seeds a side the IQM trims none: it is the seeds' mean."]
    lines += [
        "",
        f"The gap, {task.label} minus {index.label} (success in points, force in N; + success and - force favour "
        f"{task.label}):",
        "",
        "| policy | success gap [95 % CI] | peak force gap [95 % CI] | P(a seed at "
        f"{task.label} beats one at {index.label}): success / force |",
        "|---|---|---|---|",
        f"| learned | {_pct(iqm_difference_estimate(task.success, index.success))} "
        f"| {_newton(iqm_difference_estimate(task.peak_force, index.peak_force))} "
        f"| {improvement_estimate(task.success, index.success)} "
        f"/ {improvement_estimate(task.peak_force, index.peak_force, higher_is_better=False)} |",
    ]
    for p in policies:
        a, b = task.scripted[p], index.scripted[p]
        success = paired_difference_estimate(*(np.array([float(r["success"]) for r in rows]) for rows in (a, b)))
        force = paired_difference_estimate(*(np.array([r["peak_force"] for r in rows]) for rows in (a, b)))
        lines.append(f"| {p} (scripted) | {_pct(success)} | {_newton(force)} | - |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--task-optimal", type=Path, default=TASK_OPTIMAL, help="records of the gamma 60 deg sweep")
    parser.add_argument("--index-optimal", type=Path, default=INDEX_OPTIMAL, help="records of the gamma 90 deg sweep")
    parser.add_argument("--out", type=Path, default=OUT, help="the report to write (- for standard output only)")
    args = parser.parse_args(argv)
    text = comparison(load_design("gamma 60 deg", args.task_optimal), load_design("gamma 90 deg", args.index_optimal))
    print(text, end="")
    if str(args.out) != "-":
        args.out.write_text(
            f"# Learned policies at two designs\n\n`python experiments/design_study/learned.py`\n\n{text}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
