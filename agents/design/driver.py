"""Design studies on Ray Tune: ``pps-design STUDY.yaml --out DIR [--address ADDR] [--resume] [--search]``.

Every design of every part of the study (:mod:`pps_agents.design.study`) is one Tune trial, an ordinary
evaluation (:func:`~pps_agents.design.evaluate.evaluate_design`) that writes its row to
``DIR/designs/<part>/<design>.json`` (atomically) and reports it. A trial whose file is there reports it and
evaluates nothing, so a trial retried after a failure or a lost node, or an interrupted study continued with
``--resume``, neither loses a design nor counts one twice: the study's rows are its files. The driver only
schedules, and aggregates (:mod:`pps_agents.design.report`): ``designs.csv``, heat maps, rank correlations,
Pareto fronts and ``summary.md``.

``--search`` runs the study's ``search`` instead: a budgeted multi-objective search with Optuna's sampler
through Ray Tune's ``OptunaSearch`` (no scheduler: ASHA and PBT need one scalar), each trial one design
evaluated on the search's parts, into ``DIR/search/``; its front is compared with the grid's (same
reference point) when the grid's rows are in ``DIR``.

Without ``--address`` (or ``RAY_ADDRESS``) Ray starts embedded; with it, the trials go to that cluster
(``DIR`` must be on storage that every node sees).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from ..tuning import add_tune_arguments, new_or_restored, ray_session, run_config
from .evaluate import evaluate_design
from .report import write_report, write_search_report
from .rows import design_file
from .study import DesignPoint, DesignStudy, load_study

__all__ = ["grid_trials", "main", "run_design_trial", "run_study"]


def _evaluate_or_read(study: DesignStudy, part_name: str, point: DesignPoint, out: Path) -> dict[str, Any]:
    path = design_file(out, part_name, point)
    if path.exists():
        return json.loads(path.read_text())["row"]
    result = evaluate_design(study, study.part(part_name), point)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps({"row": result.row, "episodes": result.episodes}))
    tmp.replace(path)  # atomic: a trial killed while writing leaves no row
    return result.row


def _numbers(row: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    return {f"{prefix}{k}": v for k, v in row.items() if isinstance(v, int | float) and not isinstance(v, bool)}


def run_design_trial(config: dict[str, Any], study_path: str, out: str) -> dict[str, Any]:
    """One trial: a grid design (``config["trial"]`` has ``part`` and ``values``) or a searched one (``config``
    holds the searched variables; it is evaluated on every part of the search). Returns (and Tune records)
    its numbers, a searched design's as ``part.column``."""
    study, folder = load_study(study_path), Path(out)
    config = config.get("trial", config)
    if "part" in config:
        row = _evaluate_or_read(study, config["part"], DesignPoint(tuple(config["values"].items())), folder)
        return {**_numbers(row), "feasible": bool(row["feasible"])}
    assert study.search is not None
    search = study.search
    values = {**dict(search.fixed), **{k: float(config[k]) for k, _ in search.variables}}
    metrics: dict[str, Any] = {}
    feasible = True
    for name in search.parts:
        names = [k for k, _ in study.part(name).grid]
        row = _evaluate_or_read(study, name, DesignPoint(tuple((k, values[k]) for k in names)), folder / "search")
        metrics.update(_numbers(row, f"{name}."))
        feasible &= bool(row["feasible"]) and row["success"] >= study.success_floor
    for key, direction in search.objectives:  # an infeasible or failing design is the worst on every objective
        if not feasible or key not in metrics:
            metrics[key] = float("inf") if direction == "minimize" else float("-inf")
    return {**metrics, "feasible": feasible}


def grid_trials(study: DesignStudy) -> list[dict[str, Any]]:
    """The grid's trials: one per design of every part."""
    return [{"part": p.name, "values": pt.as_dict()} for p in study.parts for pt in p.points()]


def _search_alg(study: DesignStudy) -> Any:
    import optuna
    from ray.tune.search.optuna import OptunaSearch

    search = study.search
    assert search is not None
    startup = max(2, search.trials // 3)
    sampler: optuna.samplers.BaseSampler
    if search.sampler == "nsga2":
        sampler = optuna.samplers.NSGAIISampler(population_size=startup, seed=search.seed)
    else:
        sampler = optuna.samplers.TPESampler(n_startup_trials=startup, seed=search.seed, multivariate=True)
    keys = [k for k, _ in search.objectives]
    modes = ["max" if d == "maximize" else "min" for _, d in search.objectives]
    return OptunaSearch(metric=keys, mode=modes, sampler=sampler)


def _tuner(study: DesignStudy, study_path: Path, out: Path, resume: bool, search: bool) -> Any:
    from ray import tune

    fn = tune.with_resources(
        tune.with_parameters(run_design_trial, study_path=str(study_path.resolve()), out=str(out)),
        {"cpu": study.cpus_per_trial},
    )
    state = out / ("tune_search" if search else "tune")

    def new() -> Any:
        config = run_config(state, study.max_failures)
        if search:
            assert study.search is not None
            space = {k: tune.uniform(lo, hi) for k, (lo, hi) in study.search.variables}
            tune_config = tune.TuneConfig(search_alg=_search_alg(study), num_samples=study.search.trials)
            return tune.Tuner(fn, param_space=space, tune_config=tune_config, run_config=config)
        return tune.Tuner(fn, param_space={"trial": tune.grid_search(grid_trials(study))}, run_config=config)

    return new_or_restored(state, fn, resume, "study", new)


def run_study(
    study: DesignStudy,
    study_path: Path,
    out: Path,
    address: str | None = None,
    resume: bool = False,
    search: bool = False,
) -> Any:
    """Run (or resume) the grid, or the search, into ``out`` on embedded Ray or the cluster at ``address``."""
    if search and study.search is None:
        raise ValueError(f"{study_path} has no search section")
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    with ray_session(address):
        return _tuner(study, study_path, out, resume, search).fit()


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-design``."""
    parser = argparse.ArgumentParser(prog="pps-design", description="design studies: indices against task performance")
    parser.add_argument("study", type=Path, help="study file, e.g. configs/design/grid.yaml")
    add_tune_arguments(parser, "study", "designs/, tune/, summary.md")
    parser.add_argument("--search", action="store_true", help="run the study's multi-objective search")
    args = parser.parse_args(argv)
    try:
        study = load_study(args.study)
        results = run_study(study, args.study, args.out, args.address, args.resume, args.search)
    except (ValueError, FileNotFoundError) as exc:
        parser.error(str(exc))
    errors = [r for r in results if r.error is not None]
    command = " ".join(["pps-design", *(argv if argv is not None else sys.argv[1:])])
    out = args.out.resolve()
    path = write_search_report(study, out, command) if args.search else write_report(study, out, command)
    print(f"wrote {path}")
    if errors:
        print(f"{len(errors)} trial(s) failed; continue: pps-design {args.study} --out {args.out} --resume")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
