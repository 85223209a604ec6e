"""Evaluation reports: success intervals, the per-policy tables of a task, the benchmark targets of a
trained policy, and the plots of a contact task."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..runs import PolicySpec, source_steps, training_steps
from ..tasks import task
from .protocol import BenchmarkProtocol
from .rollouts import OUTCOMES

__all__ = ["FAILURES_NOTE", "conditions", "plots", "summary", "targets", "wilson_interval"]


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate; exactly 1 above all successes and 0 below none (the
    formula's rounding would put them a few ulps inside, so 100 % would count as below 100 %)."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return (low, high)


def _nanmean(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(finite.mean()) if finite.size else float("nan")


def _name(spec: str, env_id: str) -> str:
    return spec if spec in task(env_id).policies else PolicySpec.parse(spec).label


def _metric_summary(rows: list[dict[str, Any]], env_id: str) -> str:
    """Markdown table of a task's metrics per policy (mean over episodes), with success intervals."""
    metrics = task(env_id).metrics
    lines = [
        "| policy | episodes | success (95 % CI) | " + " | ".join(m.label for m in metrics) + " | mean delta (deg) "
        "| physics faults |",
        "|---|---|---|" + "---|" * (len(metrics) + 2),
    ]
    for spec in dict.fromkeys(r["policy"] for r in rows):
        sel = [r for r in rows if r["policy"] == spec]
        n, k = len(sel), sum(r["success"] for r in sel)
        lo, hi = wilson_interval(k, n)
        values = " | ".join(f"{np.mean([r[m.key] for r in sel]):.2f}" for m in metrics)
        faults = sum(not r["physics_ok"] for r in sel)
        lines.append(
            f"| {_name(spec, env_id)} | {n} | {k / n:.1%} ({lo:.1%}-{hi:.1%}) | {values} | "
            f"{np.mean([r['mean_delta'] for r in sel]):.1f} | {faults} |"
        )
    return "\n".join(lines)


def summary(rows: list[dict[str, Any]], env_id: str) -> str:
    """Markdown table of task ``env_id``'s metrics per policy (means over episodes), with success intervals;
    a contact task's table describes the contact phase (:class:`~pps_agents.tasks.ContactReport`)."""
    report = task(env_id).contact_report
    if report is None:
        return _metric_summary(rows, env_id)
    others = [m for m in task(env_id).metrics if m.key != "peak_contact_force"]
    lines = [
        "| policy | episodes | success (95 % CI) | mean / peak contact force (N) | "
        + "".join(f"{m.label} | " for m in others)
        + f"{report.time_label} | mean delta free / contact (deg) | switches | failures |",
        "|---|---|---|---|" + "---|" * len(others) + "---|---|---|---|",
    ]
    for spec in dict.fromkeys(r["policy"] for r in rows):
        sel = [r for r in rows if r["policy"] == spec]
        n, k = len(sel), sum(r["success"] for r in sel)
        lo, hi = wilson_interval(k, n)
        col = {k: np.array([r[k] for r in sel], dtype=float) for k in sel[0] if k not in ("policy", "trace", "outcome")}
        metrics = "".join(f"{np.mean(col[m.key]) * m.scale:.2f} | " for m in others)
        lines.append(
            f"| {_name(spec, env_id)} | {n} | {k / n:.1%} ({lo:.1%}-{hi:.1%}) | "
            f"{np.mean(col['mean_contact_force']):.1f} / {np.mean(col['peak_force']):.1f} | {metrics}"
            f"{_nanmean(col['time_to_success']):.2f} | {_nanmean(col['delta_free']):.1f} / "
            f"{_nanmean(col['delta_contact']):.1f} | {np.mean(col['switches']):.1f} | {_failures(sel)} |"
        )
    return "\n".join(lines) + "\n\n" + FAILURES_NOTE


#: the summary's note on what each failure reason of the failures column means
FAILURES_NOTE = (
    "Failures: how the failed episodes ended (stuck: the time limit after touching the fixture; "
    "no_contact: without touching it; damage: a contact force above the limit; physics: a physics fault)."
)


def _failures(rows: list[dict[str, Any]]) -> str:
    """The failed episodes' outcomes, e.g. ``stuck 5, damage 1`` (``-`` when none failed)."""
    counts = {o: sum(r.get("outcome") == o for r in rows) for o in OUTCOMES[1:]}
    return ", ".join(f"{o} {n}" for o, n in counts.items() if n) or "-"


def _policy_stats(rows: list[dict[str, Any]], spec: str) -> dict[str, float]:
    sel = [r for r in rows if r["policy"] == spec]
    return {
        "n": len(sel),
        "success": float(np.mean([r["success"] for r in sel])),
        "peak": float(np.mean([r["peak_force"] for r in sel])),
        "free": _nanmean(np.array([r["delta_free"] for r in sel], dtype=float)),
        "contact": _nanmean(np.array([r["delta_contact"] for r in sel], dtype=float)),
    }


def _budget_check(trained: str, demo: int, ppo: int, budget: int) -> tuple[str, bool]:
    source = source_steps(trained)
    text = f"trained within {budget / 1e6:g} M environment steps: {demo:,} demonstration + {ppo:,} PPO"
    if source is None:
        return text + ", fine-tuned from a policy whose steps init_from.yaml does not record", False
    if source:
        text += f" + {source:,} of the policy it was fine-tuned from"
    return text, demo + ppo + source <= budget


def targets(rows: list[dict[str, Any]], trained: str, protocol: BenchmarkProtocol) -> str:
    """Markdown checklist of ``protocol``'s targets for ``trained``: success, peak force against the
    reference's, at least as good as the best scripted policy in ``rows`` on success and on peak force (each
    against the best on that measure), visible shape switching and the training budget."""
    env_id, ref = protocol.env_id, protocol.reference
    t, reference = _policy_stats(rows, trained), _policy_stats(rows, ref)
    scripted = {p: _policy_stats(rows, p) for p in task(env_id).policies if any(r["policy"] == p for r in rows)}
    best_success = max(scripted, key=lambda p: scripted[p]["success"])
    best_force = min(scripted, key=lambda p: scripted[p]["peak"])
    demo, ppo = training_steps(trained)
    ratio = protocol.max_force_ratio
    checks = [
        (f"success >= {protocol.min_success:.0%}: {t['success']:.1%}", t["success"] >= protocol.min_success),
        (
            f"mean peak contact force <= {ratio:.0%} of {ref}'s: {t['peak']:.1f} N vs "
            f"{ratio * reference['peak']:.1f} N ({t['peak'] / reference['peak']:.0%} of {reference['peak']:.1f} N)",
            t["peak"] <= ratio * reference["peak"],
        ),
        (
            f"success at least the best scripted policy's ({best_success}): {t['success']:.1%} vs "
            f"{scripted[best_success]['success']:.1%}",
            t["success"] >= scripted[best_success]["success"],
        ),
        (
            f"peak force at most the best scripted policy's ({best_force}): {t['peak']:.1f} N vs "
            f"{scripted[best_force]['peak']:.1f} N",
            t["peak"] <= scripted[best_force]["peak"],
        ),
        (
            f"free-space mean delta >= {protocol.min_delta_free:g} deg: {t['free']:.1f} deg",
            t["free"] >= protocol.min_delta_free,
        ),
        (
            f"contact mean delta <= {protocol.max_delta_contact:g} deg: {t['contact']:.1f} deg",
            t["contact"] <= protocol.max_delta_contact,
        ),
        _budget_check(trained, demo, ppo, protocol.max_env_steps),
    ]
    lines = [f"Targets for `{trained}` on {int(t['n'])} episodes:", ""]
    lines += [f"- [{'x' if ok else ' '}] {text}{'' if ok else ' (missed)'}" for text, ok in checks]
    return "\n".join(lines)


def plots(rows: list[dict[str, Any]], out: Path, dt: float, env_id: str) -> None:
    """A contact task's plots in ``out``: contact force and delta over time (s, step ``dt``) of a
    representative episode per policy (``traces.png``), and success against peak force
    (``success_vs_force.png``)."""
    from matplotlib.figure import Figure  # the plots only: matplotlib costs half a second to import

    specs = list(dict.fromkeys(r["policy"] for r in rows))
    fig = Figure(figsize=(7.5, 5.5), dpi=100)
    axes = fig.subplots(2, 1, sharex=True)
    for i, spec in enumerate(specs):
        traced = [r for r in rows if r["policy"] == spec and r["trace"] is not None]
        rep = next((r for r in traced if r["success"]), traced[0] if traced else None)
        if rep is None:
            continue
        force, delta = rep["trace"]
        t = np.arange(1, len(force) + 1) * dt
        label = _name(spec, env_id)
        axes[0].plot(t, force, color=f"C{i}", label=f"{label} (seed {rep['seed']})")
        axes[1].plot(t, delta, color=f"C{i}")
    axes[0].set_ylabel("contact force (N)")
    axes[1].set_ylabel("delta (deg)")
    axes[1].set_xlabel("time (s)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "traces.png")
    fig = Figure(figsize=(5.5, 4), dpi=100)
    ax = fig.subplots()
    for i, spec in enumerate(specs):
        sel = [r for r in rows if r["policy"] == spec]
        rate = np.mean([r["success"] for r in sel])
        force = np.mean([r["peak_force"] for r in sel])
        ax.scatter(force, rate, color=f"C{i}", s=40, label=_name(spec, env_id))
    ax.set_xlabel("mean peak contact force (N)")
    ax.set_ylabel("success rate")
    ax.set_ylim(0, 1.05)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "success_vs_force.png")


def conditions(env_kwargs: dict[str, Any]) -> str:
    """One line naming the conditions an evaluation ran under (its ``--env-set`` items)."""
    if not env_kwargs:
        return "default conditions"
    items = []
    for key, value in env_kwargs.items():
        if isinstance(value, dict):
            items += [f"{key}.{field}={v!r}" for field, v in value.items()]
        else:
            items.append(f"{key}={value!r}")
    return "conditions changed from the defaults: " + ", ".join(items)
