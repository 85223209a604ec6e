"""``pps-eval``: trained runs and scripted policies on the same seeded episodes of a task.

``pps-eval stiff switch runs/ppo_insert_... --episodes 200 --out out/eval`` writes ``episodes.csv``,
``summary.md`` and, for a contact task, plots (contact force and delta over time for a representative
episode of each policy; success against peak force). ``pretrained`` names the shipped policy.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from pps_gym.envs.config_io import env_overrides
from pps_gym.envs.robot import CONTROL_PERIOD

from ..tasks import task
from .media import record_video
from .policies import resolve_policy
from .protocol import BenchmarkProtocol, default_protocol
from .report import conditions, plots, summary, targets
from .rollouts import check_env_kwargs, evaluate, write_episodes

__all__ = ["DEFAULT_ENV_ID", "main"]

#: the task pps-eval evaluates unless told another
DEFAULT_ENV_ID = "PPS-Insert-v0"


def _parse(argv: list[str] | None) -> tuple[argparse.Namespace, dict[str, Any]]:
    parser = argparse.ArgumentParser(prog="pps-eval", description="evaluate shape policies on a PPS task")
    parser.add_argument(
        "policies",
        nargs="+",
        help="the task's scripted policies (PPS-Insert-v0: stiff, compliant, switch, early_switch; PPS-Flush-v0: "
        "stiff, compliant, switch, stiff_active; PPS-Track-v0: stiff, compliant), 'pretrained' (the shipped "
        "PPS-Insert-v0 policy), pps-train "
        "run directories, their checkpoints (RUN@STEPS, e.g. runs/ppo_insert@300000) and rl-zoo3 experiment folders; "
        "any trained policy with ':stochastic' samples its actions",
    )
    parser.add_argument(
        "--env-id",
        default=DEFAULT_ENV_ID,
        help=f"the task (default {DEFAULT_ENV_ID}); MODULE:ID imports MODULE first, which registers the task",
    )
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seed", type=int, default=500_000, help="first seed (default 500000)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("out/eval"))
    parser.add_argument(
        "--env-set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="change a condition: an env kwarg or section field, e.g. clearance=3e-4, randomisation.friction=[0.4,0.6]",
    )
    parser.add_argument(
        "--targets",
        type=Path,
        metavar="FILE",
        help="check each trained policy against this benchmark protocol (default for PPS-Insert-v0: "
        "configs/benchmark_insert.yaml, when its reference policy is evaluated too)",
    )
    parser.add_argument("--video", action="store_true", help="record one episode per policy (640x480, mp4)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.workers < 1:
        parser.error("--episodes and --workers must be >= 1")
    try:
        scripted = task(args.env_id).policies
        args.resolved = [resolve_policy(spec, scripted) for spec in args.policies]  # named and looked up once
        env_kwargs = env_overrides(args.env_set)
        check_env_kwargs(env_kwargs, args.env_id)
        args.protocol = _protocol(args)
    except ValueError as exc:
        parser.error(str(exc))
    return args, env_kwargs


def _trained(args: argparse.Namespace) -> list[str]:
    """The evaluated policies that are not the task's scripted ones: trained runs and checkpoints."""
    return [p.label for p in args.resolved if p.run is not None]


def _protocol(args: argparse.Namespace) -> BenchmarkProtocol | None:
    """The protocol the trained policies are checked against: ``--targets``' (which must fit the evaluation),
    or the task's default when its reference policy is evaluated beside a trained one; None: no check."""
    trained = _trained(args)
    if args.targets is None:
        protocol = default_protocol(args.env_id)
        return protocol if protocol is not None and trained and protocol.reference in args.policies else None
    protocol = BenchmarkProtocol.load(args.targets)
    if protocol.env_id != args.env_id:
        raise ValueError(f"--targets {args.targets} is a protocol of {protocol.env_id}, not of --env-id {args.env_id}")
    if not trained or protocol.reference not in args.policies:
        raise ValueError(
            f"--targets {args.targets} checks trained policies against {protocol.reference!r}: evaluate at least one "
            f"trained policy and {protocol.reference!r}, got {args.policies}"
        )
    return protocol


def main(argv: list[str] | None = None) -> int:
    """Console entry point ``pps-eval``."""
    args, env_kwargs = _parse(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    env_id = args.env_id
    rows = evaluate(
        env_id,
        args.resolved,
        args.episodes,
        args.seed,
        args.workers,
        env_kwargs=env_kwargs,
        progress=not args.no_progress,
    )
    write_episodes(rows, args.out / "episodes.csv")
    table = f"{env_id}: {args.episodes} episodes per policy, seeds {args.seed}-{args.seed + args.episodes - 1}; "
    table += conditions(env_kwargs) + ".\n\n" + summary(rows, env_id)
    contact = task(env_id).contact_report is not None
    if args.protocol is not None:
        table += "\n\n" + "\n\n".join(targets(rows, spec, args.protocol) for spec in _trained(args))
    command = " ".join(["pps-eval", *(argv if argv is not None else sys.argv[1:])])
    figures = "![traces](traces.png) ![success vs force](success_vs_force.png)\n" if contact else ""
    (args.out / "summary.md").write_text(f"# {env_id} evaluation\n\n`{command}`\n\n{table}\n\n{figures}")
    if contact:
        plots(rows, args.out, CONTROL_PERIOD, env_id)
    if args.video:
        for policy in args.resolved:
            record_video(policy, args.seed, args.out / "videos", env_id, env_kwargs)
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
