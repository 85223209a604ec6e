"""Seed and configuration sweeps on Ray Tune: ``pps-sweep SWEEP.yaml --out DIR [--address ADDR] [--resume]``.

A sweep file (``configs/sweeps/*.yaml``) names a base training config, named ``variants`` (each a set of
``pps-train --set`` overrides), a ``grid`` and a ``random`` search over any training-config key, the
``seeds``, the per-trial budget ``n_timesteps`` (null or absent: the config's own; a staged recipe, run
stage by stage in each trial, keeps its stages' budgets), ``cpus_per_trial``, ``max_failures`` and the final
``evaluation`` (episodes, first held-out seed). Every (configuration, seed) is one Tune trial, and every
trial is an ordinary pps-train run in ``DIR/runs/<configuration>_s<seed>`` (resolved config, model,
normalisation, eval log, TensorBoard) that reports to Tune at each evaluation and, at the end, the
final evaluation of its policy on the held-out seeds (``final_eval.csv``). The driver only schedules
(Tune, state in ``DIR/tune``), evaluates the scripted policies once on the same seeds (as a Ray task)
and aggregates (:mod:`pps_agents.sweep.report`: ``DIR/summary.md``, ``summary.csv``, plots).

``--records KEPT`` lets a sweep span machines: the trials' records kept in ``KEPT``
(:mod:`pps_agents.sweep.records`: a few small files for a finished trial, and for an unfinished one also the
policy it goes on from) go into ``DIR`` first, where a finished trial reports its kept final evaluation and
trains nothing and an unfinished one resumes; every trial's records and the summary are copied to ``KEPT``
after.

Without ``--address`` (or ``RAY_ADDRESS``) Ray starts embedded on this machine; with it, the trials go
to that cluster (``ray start --head``; ``DIR`` must be on storage that every node sees). A failed trial
is retried up to ``max_failures`` times and resumes from its newest checkpoint; Ctrl-C stops the sweep
and ``--resume`` continues it.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import itertools
import re
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pps_gym.envs.config_io import load_mapping

from ..evaluation.rollouts import evaluate, write_episodes
from ..ppo.config import config_env_id
from ..ppo.pretrain import DEMO_SEED
from ..ppo.recipe import Recipe, continues, load_recipe, recipe_of_run, train_recipe
from ..resources import package_path
from ..runs import CONFIG, FINAL_EVAL, RECIPE_RECORD, TRIAL_RECORD, robot_env_kwargs
from ..tasks import task
from ..tuning import add_tune_arguments, new_or_restored, ray_session, run_config
from .records import restore_records, save_records
from .report import write_summary

__all__ = ["SweepSpec", "FinalEvaluation", "load_sweep", "run_trial", "run_sweep", "main"]

_KEYS = {
    "base_config",
    "n_timesteps",
    "seeds",
    "variants",
    "grid",
    "random",
    "samples",
    "cpus_per_trial",
    "max_failures",
    "evaluation",
    "baseline",
}
_DISTRIBUTIONS = ("uniform", "loguniform", "choice", "randint")


@dataclass(frozen=True)
class FinalEvaluation:
    """The held-out evaluation of each trial's final policy: ``episodes`` seeds from ``seed``."""

    episodes: int = 200
    seed: int = 3_000_000


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep file (see the module docstring); ``base_config`` is resolved to a path."""

    base_config: str
    n_timesteps: int | None
    seeds: tuple[int, ...]
    variants: dict[str, dict[str, Any]] = field(default_factory=lambda: {"default": {}})
    grid: dict[str, list[Any]] = field(default_factory=dict)
    random: dict[str, dict[str, list[Any]]] = field(default_factory=dict)
    samples: int = 1
    cpus_per_trial: int = 1
    max_failures: int = 1
    evaluation: FinalEvaluation = field(default_factory=FinalEvaluation)
    baseline: str | None = None
    #: the env's robot kwargs (design, tool_length) every trial trains on, and the scripted policies run on
    robot: dict[str, Any] = field(default_factory=dict)

    def configurations(self) -> list[tuple[str, dict[str, Any]]]:
        """Each variant's name with each point of the grid (the searched keys and their values; random draws
        are added per trial)."""
        points = [dict(zip(self.grid, combo, strict=True)) for combo in itertools.product(*self.grid.values())]
        return [(name, point) for name in self.variants for point in points]

    def labels(self) -> list[str]:
        """The configurations' labels: variant names, with the grid's values."""
        return [label(name, searched) for name, searched in self.configurations()]


def label(variant: str, values: dict[str, Any]) -> str:
    """``variant`` followed by ``key=value`` for each searched key."""
    return ",".join([variant, *(f"{k}={v}" for k, v in values.items())])


def slug(text: str) -> str:
    """A folder name for a label."""
    return re.sub(r"[^A-Za-z0-9_.=,-]+", "_", text)[:120]


def _int(name: str, value: Any, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ValueError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
    return value


def _base_config(sweep: Path, base: Path) -> Path:
    """A sweep's ``base_config``: a path, absolute or relative to the sweep file (or, as before, to the
    working directory), or the name of one of the package's configs."""
    candidates = [base] if base.is_absolute() else [sweep.parent / base, base, package_path("configs", str(base))]
    for candidate in candidates:
        if candidate.exists():
            return candidate.resolve()  # trials run in other working directories
    raise ValueError(
        f"base_config {str(base)!r} is neither a file (beside the sweep file or from here) nor one of the "
        "package's configs"
    )


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep file; errors name the key and what is allowed."""
    data = load_mapping(path, _KEYS, required=("base_config", "seeds"))
    base = _base_config(Path(path), Path(data["base_config"]))
    seeds = data["seeds"]
    if not isinstance(seeds, list) or not seeds or len(set(seeds)) != len(seeds):
        raise ValueError(f"seeds must be a non-empty list of distinct integers, got {seeds!r}")
    variants = data.get("variants") or {"default": {}}
    if not isinstance(variants, dict) or not all(isinstance(v, dict | type(None)) for v in variants.values()):
        raise ValueError(f"variants must map names to mappings of overrides, got {variants!r}")
    grid = data.get("grid") or {}
    if not isinstance(grid, dict) or not all(isinstance(v, list) and v for v in grid.values()):
        raise ValueError(f"grid must map config keys to non-empty lists of values, got {grid!r}")
    random = data.get("random") or {}
    for key, dist in random.items():
        if not (isinstance(dist, dict) and len(dist) == 1 and next(iter(dist)) in _DISTRIBUTIONS):
            raise ValueError(f"random.{key} must be one of {{{', '.join(_DISTRIBUTIONS)}: [...]}}, got {dist!r}")
    evaluation = data.get("evaluation") or {}
    if not isinstance(evaluation, dict) or set(evaluation) - {"episodes", "seed"}:
        raise ValueError(f"evaluation must be a mapping with keys episodes and seed, got {evaluation!r}")
    spec = SweepSpec(
        base_config=str(base),
        n_timesteps=None if data.get("n_timesteps") is None else _int("n_timesteps", data["n_timesteps"], 1, 10**9),
        seeds=tuple(_int("seeds[]", s, 0, 10_000) for s in seeds),
        variants={str(k): dict(v or {}) for k, v in variants.items()},
        grid={str(k): list(v) for k, v in grid.items()},
        random={str(k): dict(v) for k, v in random.items()},
        samples=_int("samples", data.get("samples", 1), 1, 10_000),
        cpus_per_trial=_int("cpus_per_trial", data.get("cpus_per_trial", 1), 1, 1024),
        max_failures=_int("max_failures", data.get("max_failures", 1), 0, 100),
        evaluation=FinalEvaluation(
            _int("evaluation.episodes", evaluation.get("episodes", 200), 1, 10**6),
            _int("evaluation.seed", evaluation.get("seed", 3_000_000), 0, 2**31 - 1 - 10**6),
        ),
        baseline=data.get("baseline"),
    )
    first = {k: v[0] for k, v in spec.grid.items()}
    robots = []
    for name in spec.variants:  # every variant and every grid value must make a valid training config
        robots.append(trained_robot(trial_config(spec, spec.variants[name], first)))
        for key, values in spec.grid.items():
            for value in values:
                robots.append(trained_robot(trial_config(spec, spec.variants[name], {**first, key: value})))
    if any(robot != robots[0] for robot in robots):
        raise ValueError(
            "every configuration of a sweep must train on one robot (env_kwargs design and tool_length), on which "
            f"the scripted policies are evaluated too; got {robots}"
        )
    if spec.baseline is not None and spec.baseline not in spec.labels():
        raise ValueError(f"baseline {spec.baseline!r} is not one of the configurations {spec.labels()}")
    check_seeds_disjoint(spec)
    return dataclasses.replace(spec, robot=robots[0])


def trial_config(spec: SweepSpec, overrides: dict[str, Any], searched: dict[str, Any]) -> Recipe:
    """The validated pps-train recipe of one trial: the base config (one config or a staged recipe), the
    variant's and the searched overrides, the sweep's budget (``n_timesteps``; null keeps the config's own,
    as a staged recipe must), and a vector env that stays inside ``cpus_per_trial`` CPUs (in the trial's
    own process with one CPU; unpinned workers with more, since trials share the machine)."""
    items = [f"{k}={yaml.safe_dump(v, default_flow_style=True).strip()}" for k, v in {**overrides, **searched}.items()]
    items = [i.removesuffix("\n...") for i in items]
    cpus = spec.cpus_per_trial
    if spec.n_timesteps is not None:
        items.append(f"n_timesteps={spec.n_timesteps}")
    items.append("torch_threads=1")
    if cpus == 1:
        items += ["vec_env=dummy", "vec_env_kwargs=null"]
    else:
        items += ["vec_env=pinned", f"vec_env_kwargs={{n_workers: {cpus}, pin_cpus: false}}"]
    return load_recipe(spec.base_config).with_overrides(items)


def trained_robot(recipe: Recipe) -> dict[str, Any]:
    """The robot (the env's ``ROBOT`` arguments: design, tool) the recipe's final policy is trained on."""
    return robot_env_kwargs(recipe.stages[-1].config.env_kwargs, recipe.env_id)


def check_seeds_disjoint(spec: SweepSpec) -> None:
    """The held-out evaluation seeds must not be training, training-evaluation or demonstration seeds."""
    first, n = spec.evaluation.seed, spec.evaluation.episodes
    stages = [stage.config for stage in load_recipe(spec.base_config).stages]
    used = [("training evaluation", cfg.eval_seed, cfg.eval_episodes) for cfg in stages]
    pretrain = stages[0].pretrain
    for seed in spec.seeds:
        used.append((f"training (seed {seed})", seed, max(cfg.n_envs for cfg in stages)))
        episodes = (pretrain.episodes if pretrain is not None else None) or 300
        used.append((f"demonstrations (seed {seed})", DEMO_SEED + 100_000 * seed, episodes))
    for what, start, count in used:
        if start < first + n and first < start + count:
            raise ValueError(
                f"evaluation seeds {first}-{first + n - 1} overlap the {what} seeds {start}-{start + count - 1}; "
                "choose another evaluation.seed"
            )


def trial_folder(out: Path, configuration: str, seed: int) -> Path:
    """The run folder of the trial of ``configuration`` (its label) with training seed ``seed``."""
    return Path(out) / "runs" / f"{slug(configuration)}_s{seed}"


def check_kept_trial(run: Path, recipe: Recipe, seed: int) -> None:
    """A trial's folder, finished or not (e.g. restored from kept records), must hold a run of the recipe and
    seed the sweep trains now; otherwise ``ValueError`` names the first difference, so that no result of another
    config is reported as this one's."""
    if not ((run / RECIPE_RECORD).exists() or (run / CONFIG).exists()):
        return
    kept, kept_seed = recipe_of_run(run)
    difference = f"training seed {kept_seed} there, {seed} here" if kept_seed != seed else recipe.difference(kept)
    if difference is not None:
        raise ValueError(
            f"the trial {run} was trained with another config than the sweep's ({difference}): move it "
            "(or its kept records) out of the way, or choose another --out and --records"
        )


def check_kept_trials(spec: SweepSpec, out: Path) -> None:
    """:func:`check_kept_trial` for every kept or unfinished trial of the sweep's variants and grid (a random
    search's trials are checked as they start)."""
    for variant, searched in spec.configurations():
        for seed in spec.seeds:
            run = trial_folder(out, label(variant, searched), seed)
            if run.exists():
                check_kept_trial(run, trial_config(spec, spec.variants[variant], searched), seed)


def _report_evaluation(record: Any) -> None:
    from ray import tune

    tune.report({**asdict(record), "phase": "training"})


def run_trial(config: dict[str, Any], spec: dict[str, Any], out: str) -> None:
    """One trial: an ordinary pps-train run (resumed from its newest checkpoint after a failure or an
    interrupted sweep), then the final evaluation of its policy on the held-out seeds."""
    import ray
    from ray import tune

    sweep = _spec_from_dict(spec)
    searched = dict(config.get("grid", {}), **config.get("random", {}))
    name = label(config["variant"], searched)
    run = trial_folder(Path(out), name, config["seed"])
    recipe = trial_config(sweep, sweep.variants[config["variant"]], searched)
    final = run / FINAL_EVAL
    check_kept_trial(run, recipe, config["seed"])  # a kept or resumed run must be of this trial's recipe
    run.mkdir(parents=True, exist_ok=True)
    (run / TRIAL_RECORD).write_text(yaml.safe_dump({"configuration": name, "seed": config["seed"]}))
    if not final.exists():
        resume = continues(run, recipe.staged)
        train_recipe(recipe, run, config["seed"], resume=resume, progress_bar=False, on_evaluation=_report_evaluation)
        evaluation = sweep.evaluation
        rows = evaluate(recipe.env_id, [str(run)], evaluation.episodes, evaluation.seed, workers=sweep.cpus_per_trial)
        # the trial's folder name, not its path: the record is kept on other machines
        write_episodes([{**row, "policy": run.name} for row in rows], final)
    with open(final) as fh:
        rows = list(csv.DictReader(fh))
    tune.report(
        {
            "phase": "final",
            "configuration": name,
            "run_dir": str(run),
            "node": ray.get_runtime_context().get_node_id(),
            "final_success": sum(r["success"] == "True" for r in rows) / len(rows),
            "final_peak_force": sum(float(r.get("peak_force", "nan")) for r in rows) / len(rows),
        }
    )


def _spec_from_dict(data: dict[str, Any]) -> SweepSpec:
    data = dict(data)
    data["seeds"] = tuple(data["seeds"])
    data["evaluation"] = FinalEvaluation(**data["evaluation"])
    return SweepSpec(**data)


def _param_space(spec: SweepSpec) -> dict[str, Any]:
    from ray import tune

    samplers = {"uniform": tune.uniform, "loguniform": tune.loguniform, "randint": tune.randint}
    random = {}
    for key, dist in spec.random.items():
        ((kind, args),) = dist.items()
        random[key] = tune.choice(args) if kind == "choice" else samplers[kind](*args)
    return {
        "variant": tune.grid_search(list(spec.variants)),
        "grid": {k: tune.grid_search(v) for k, v in spec.grid.items()},
        "random": random,
        "seed": tune.grid_search(list(spec.seeds)),
    }


def _tuner(spec: SweepSpec, out: Path, resume: bool, trainable: Any) -> Any:
    from ray import tune

    fn = tune.with_resources(
        tune.with_parameters(trainable, spec=asdict(spec), out=str(out)), {"cpu": spec.cpus_per_trial}
    )
    state = out / "tune"

    def new() -> Any:
        config = tune.TuneConfig(num_samples=spec.samples)
        return tune.Tuner(
            fn, param_space=_param_space(spec), tune_config=config, run_config=run_config(state, spec.max_failures)
        )

    return new_or_restored(state, fn, resume, "sweep", new)


def _scripted(spec: SweepSpec, out: Path) -> Path:
    """The task's scripted policies on the held-out seeds, once per sweep, as a Ray task (kept on resume)."""
    import ray

    path = out / "scripted_eval.csv"
    if path.exists():
        return path
    env_id = config_env_id(spec.base_config)
    remote = ray.remote(num_cpus=spec.cpus_per_trial)(evaluate)
    policies = list(task(env_id).policies)
    first, episodes, cpus = spec.evaluation.seed, spec.evaluation.episodes, spec.cpus_per_trial
    rows = ray.get(remote.remote(env_id, policies, episodes, first, workers=cpus, env_kwargs=spec.robot or None))
    write_episodes(rows, path)
    return path


def unfinished_trials(results: Any) -> list[Any]:
    """The trials of a ``ResultGrid`` that errored or stopped (e.g. by Ctrl-C) before their final report."""
    return [r for r in results if r.error is not None or (r.metrics or {}).get("phase") != "final"]


def nothing_left(spec: SweepSpec, out: Path, resume: bool) -> bool:
    """Whether every trial of the sweep in ``out`` has finished (its final evaluation kept) and the scripted
    policies were evaluated, in a sweep restored from kept records (no Tune state in ``out``) or resumed: then
    no trial runs and Ray is not started. A sweep with a random search draws its trials in Tune: it runs."""
    if spec.random or spec.samples != 1 or not (resume or not (out / "tune").exists()):
        return False
    runs = [trial_folder(out, label(v, searched), seed) for v, searched in spec.configurations() for seed in spec.seeds]
    done = all((run / FINAL_EVAL).exists() and (run / TRIAL_RECORD).exists() for run in runs)
    return done and (out / "scripted_eval.csv").exists()


def run_sweep(
    spec: SweepSpec, out: Path, address: str | None = None, resume: bool = False, trainable: Any = run_trial
) -> Any:
    """Run (or ``resume``) the sweep into ``out`` on embedded Ray or the cluster at ``address``; returns
    Tune's ``ResultGrid`` (empty where ``nothing_left``). ``trainable`` is the trial function
    (``run_trial``). The scripted policies are evaluated only once every trial has finished, so an
    interrupted sweep stops at once."""
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    (out / "sweep.yaml").write_text(yaml.safe_dump(asdict(spec), sort_keys=False))
    if nothing_left(spec, out, resume):
        print(f"every trial of the sweep has finished in {out}: nothing to run")
        return []
    with ray_session(address):
        tuner = _tuner(spec, out, resume, trainable)
        results = tuner.fit()
        if not unfinished_trials(results):  # fit() also returns normally after Ctrl-C
            _scripted(spec, out)
    return results


def continue_command(args: argparse.Namespace) -> str:
    """The ``pps-sweep`` command that resumes the sweep of ``args``: with its ``--address`` and ``--records``,
    so that the resumed sweep still keeps its trials' records."""
    parts = ["pps-sweep", str(args.sweep), "--out", str(args.out)]
    if args.address:
        parts += ["--address", args.address]
    if args.records is not None:
        parts += ["--records", str(args.records)]
    return " ".join([*parts, "--resume"])


def build_parser() -> argparse.ArgumentParser:
    """The command line of ``pps-sweep``."""
    parser = argparse.ArgumentParser(prog="pps-sweep", description="seed and configuration sweeps on Ray Tune")
    parser.add_argument("sweep", type=Path, help="sweep file, e.g. configs/sweeps/seeds.yaml")
    add_tune_arguments(parser, "sweep", "runs/, tune/, summary.md")
    parser.add_argument(
        "--records",
        type=Path,
        metavar="KEPT",
        help="kept records of the trials (pps_agents.sweep.records): restored into --out first, so that finished "
        "trials train nothing and unfinished ones resume; every trial's records and the summary are copied "
        "there after",
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-sweep``."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        spec = load_sweep(args.sweep)
    except (ValueError, FileNotFoundError) as exc:
        parser.error(str(exc))
    if args.records is not None:
        restored = restore_records(args.records, args.out.resolve())
        print(f"restored {len(restored)} trial(s) from {args.records}: {', '.join(restored) or 'none'}")
    try:
        check_kept_trials(spec, args.out.resolve())
        results = run_sweep(spec, args.out, args.address, args.resume)
    except ValueError as exc:
        parser.error(str(exc))
    command = " ".join(["pps-sweep", *(argv if argv is not None else sys.argv[1:])])
    summary = write_summary(spec, args.out.resolve(), command)
    unfinished = unfinished_trials(results)
    print(f"wrote {summary}")
    if args.records is not None:
        print(f"kept the records of {len(save_records(args.out.resolve(), args.records))} trial(s) in {args.records}")
    if unfinished:
        print(f"{len(unfinished)} trial(s) did not finish; continue: {continue_command(args)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
