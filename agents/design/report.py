"""A design study's report: ``designs.csv``, heat maps of every task metric beside every index map, Spearman
rank correlations with bootstrap intervals, each map's best design with its bootstrap spread, Pareto fronts
and hypervolumes, and ``summary.md`` with the answer in numbers."""

from __future__ import annotations

import csv
import json
import math
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from .evaluate import METRICS
from .rows import read_episodes, read_rows
from .study import DesignStudy, TaskPart

__all__ = ["PRIMARY", "hypervolume", "pareto_front", "spearman_estimate", "write_report", "write_search_report"]

INDICES = ("gci_2", "gpi_2", "gsi_2", "gci_fro", "gpi_fro", "gsi_fro")
#: the metric each task is judged on (lower is better) and the trade-off's two axes
PRIMARY = {"PPS-Track-v0": "rms_error_mm", "PPS-Flush-v0": "peak_force", "PPS-Insert-v0": "peak_force"}
#: the paper's index optima: the T shape (best GCI) and the star shape (best GPI), (gamma, delta) in degrees
PAPER_OPTIMA = {"T shape (GCI)": (90.0, 90.0), "star shape (GPI)": (90.0, 60.0)}
RESAMPLES = 2000


def _metrics(part: TaskPart) -> list[str]:
    return ["success", *(name for _, name, _ in METRICS[part.env_id])]


def _indices(part: TaskPart) -> list[str]:
    return list(INDICES) if part.shape == "fixed" else [f"{p}{i}" for p in ("pos_", "contact_") for i in INDICES]


def _lower_is_better(metric: str) -> bool:
    return metric != "success"


def spearman_estimate(x: np.ndarray, y: np.ndarray, seed: int = 0) -> tuple[float, float, float]:
    """Spearman's rank correlation of ``x`` and ``y`` and its 95 % percentile-bootstrap interval over the pairs
    (NaN where either is constant)."""
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return float("nan"), float("nan"), float("nan")
    value = float(stats.spearmanr(x, y).statistic)
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(RESAMPLES):
        i = rng.integers(0, len(x), len(x))
        if np.ptp(x[i]) > 0 and np.ptp(y[i]) > 0:
            draws.append(stats.spearmanr(x[i], y[i]).statistic)
    low, high = np.percentile(draws, [2.5, 97.5])
    return value, float(low), float(high)


def pareto_front(points: np.ndarray) -> np.ndarray:
    """The non-dominated rows of ``points`` (n, 2), both objectives minimised, sorted by the first."""
    pts = points[np.all(np.isfinite(points), axis=1)]
    order = pts[np.lexsort((pts[:, 1], pts[:, 0]))]
    front, best = [], math.inf
    for p in order:
        if p[1] < best:
            front.append(p)
            best = p[1]
    return np.array(front).reshape(-1, 2)


def hypervolume(points: np.ndarray, reference: tuple[float, float]) -> float:
    """The area dominated by ``points`` (both minimised) and bounded by ``reference``."""
    front = pareto_front(points)
    front = front[(front[:, 0] < reference[0]) & (front[:, 1] < reference[1])]
    area = 0.0
    for i, (f1, f2) in enumerate(front):
        right = front[i + 1, 0] if i + 1 < len(front) else reference[0]
        area += (right - f1) * (reference[1] - f2)
    return float(area)


def _key(row: dict[str, Any], part: TaskPart) -> str:
    return ",".join(f"{k}={row[k]:g}" for k, _ in part.grid)


def _best_spread(episodes: dict[str, dict[str, list[float]]], metric: str, seed: int = 0) -> list[tuple[str, float]]:
    """Which design is best on ``metric`` when each design's episodes are resampled: designs and their shares."""
    keys = [k for k, e in episodes.items() if e]
    if not keys:
        return []
    rng = np.random.default_rng(seed)
    sign = 1.0 if _lower_is_better(metric) else -1.0
    wins: Counter[str] = Counter()
    for _ in range(RESAMPLES // 4):
        means = [
            sign
            * np.mean(
                np.asarray(episodes[k][metric])[rng.integers(0, len(episodes[k][metric]), len(episodes[k][metric]))]
            )
            for k in keys
        ]
        wins[keys[int(np.argmin(means))]] += 1
    total = sum(wins.values())
    return [(k, n / total) for k, n in wins.most_common() if n / total >= 0.05]


def _write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    columns = list(dict.fromkeys(k for r in rows for k in r))
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, columns)
        writer.writeheader()
        writer.writerows(rows)


def _maps(part: TaskPart, rows: list[dict[str, Any]], out: Path) -> Path | None:
    """Heat maps over the part's two gridded angles: every index beside every task metric, same axes."""
    from matplotlib.figure import Figure

    axes_vars = [k for k, v in part.grid if len(v) > 1]
    if len(axes_vars) != 2:
        return None
    xv, yv = axes_vars
    xs, ys = dict(part.grid)[xv], dict(part.grid)[yv]
    panels = [
        *(_indices(part)[:3] if part.shape == "fixed" else ["pos_gci_2", "pos_gpi_2", "contact_gsi_2"]),
        *_metrics(part),
    ]
    fig = Figure(figsize=(3.2 * len(panels), 3.0), dpi=100)
    for ax, column in zip(fig.subplots(1, len(panels)), panels, strict=True):
        grid = np.full((len(ys), len(xs)), np.nan)
        for r in rows:
            if r.get("feasible") and column in r:
                grid[ys.index(r[yv]), xs.index(r[xv])] = r[column]
        image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs], fontsize=7)
        ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys], fontsize=7)
        ax.set_xlabel(xv, fontsize=8)
        ax.set_ylabel(yv, fontsize=8)
        ax.set_title(column, fontsize=9)
        fig.colorbar(image, ax=ax, fraction=0.046)
    fig.tight_layout()
    path = out / f"maps_{part.name}.png"
    fig.savefig(path)
    return path


def _correlations(part: TaskPart, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    ok = [r for r in rows if r.get("feasible")]
    table = []
    for index in _indices(part):
        for metric in _metrics(part):
            x = np.array([r[index] for r in ok], dtype=float)
            y = np.array([r[metric] for r in ok], dtype=float)
            rho, low, high = spearman_estimate(x, y)
            table.append(
                {
                    "part": part.name,
                    "index": index,
                    "metric": metric,
                    "rho": rho,
                    "low": low,
                    "high": high,
                    "designs": len(ok),
                }
            )
    return table


def _qualified(rows: list[dict[str, Any]], floor: float) -> list[dict[str, Any]]:
    """The feasible designs whose success rate is at least ``floor``: the ones a task's optimum is taken from."""
    return [r for r in rows if r.get("feasible") and r["success"] >= floor]


def _best(rows: list[dict[str, Any]], column: str, lower: bool) -> dict[str, Any] | None:
    ok = [r for r in rows if r.get("feasible") and column in r and np.isfinite(r[column])]
    if not ok:
        return None
    return (min if lower else max)(ok, key=lambda r: r[column])


def _ties(rows: list[dict[str, Any]], best: dict[str, Any], column: str) -> list[dict[str, Any]]:
    """The feasible designs whose ``column`` equals ``best``'s to 1e-9 (relative): an index can be flat along a
    ridge (at gamma = 90 deg the GCI and GPI do not depend on delta), and then its optimum is all of them."""
    value = best[column]
    return [r for r in rows if r.get("feasible") and abs(r.get(column, math.nan) - value) <= 1e-9 * abs(value)]


def _cell(row: dict[str, Any], metric: str) -> str:
    return f"{row[metric]:.3g} [{row[metric + '_low']:.3g}, {row[metric + '_high']:.3g}]"


def _relative(same: bool, diff: float, base: float) -> str:
    if same:
        return "the same design"
    return f"{diff / base:+.0%}" if base else "the task's best is 0"


def _answer(
    part: TaskPart, rows: list[dict[str, Any]], episodes: dict[str, dict[str, list[float]]], floor: float
) -> list[str]:
    metric = PRIMARY[part.env_id]
    qualified = _qualified(rows, floor)
    task_best = _best(qualified, metric, lower=True)
    if task_best is None:
        return [f"- **{part.name}**: no feasible design succeeds in {floor:.0%} of its episodes."]
    lines = [
        f"- **{part.name}** ({part.env_id}, `{part.policy}`, {metric}): of the {len(qualified)} designs that succeed "
        f"in at least {floor:.0%} of their episodes, the best is {_key(task_best, part)} with "
        f"{_cell(task_best, metric)} (success {task_best['success']:.0%})."
    ]
    keys = {_key(r, part) for r in qualified}
    spread = _best_spread({k: e for k, e in episodes.items() if k in keys}, metric)
    if spread:
        lines.append(
            "  Best under a bootstrap of the episodes: " + ", ".join(f"{k} ({s:.0%})" for k, s in spread) + "."
        )
    for index in ["gci_2", "gpi_2"] if part.shape == "fixed" else ["pos_gci_2", "pos_gpi_2"]:
        best = _best(rows, index, lower=False)
        if best is None:
            continue
        tied = _ties(rows, best, index)
        if len(tied) > 1:
            values = [r[metric] for r in tied]
            worst, best_tied = max(values), min(values)
            lines.append(
                f"  The {index} optimum is a tie of {len(tied)} designs ({', '.join(_key(r, part) for r in tied)}); "
                f"over them {metric} ranges from {best_tied:.3g} to {worst:.3g}: {worst - task_best[metric]:+.3g} "
                f"from the task's best at worst ({_relative(False, worst - task_best[metric], task_best[metric])})."
            )
            continue
        diff = best[metric] - task_best[metric]
        lines.append(
            f"  The {index} optimum among its designs, {_key(best, part)}, has {_cell(best, metric)} (success "
            f"{best['success']:.0%}): {diff:+.3g} from the task's best "
            f"({_relative(best is task_best, diff, task_best[metric])})."
        )
    if part.shape == "fixed":
        for name, (gamma, delta) in PAPER_OPTIMA.items():
            hit = [r for r in rows if r["gamma_deg"] == gamma and r["delta_deg"] == delta]
            for r in hit:
                what = f"{r[metric]:.3g}" if r.get("feasible") else f"infeasible ({r['reason']})"
                lines.append(
                    f"  The paper's {name}, gamma {gamma:g}, delta {delta:g} deg, b/a {r['b_over_a']:g}: {what}."
                )
    return lines


def _tradeoff(study: DesignStudy, rows: list[dict[str, Any]]) -> tuple[list[str], dict[str, Any]]:
    """Positioning error (Track) against contact force (Flush) over the designs both fixed-shape parts ran and
    both succeed with (``success_floor``)."""
    track = [p for p in study.parts if p.env_id == "PPS-Track-v0" and p.shape == "fixed"]
    flush = [p for p in study.parts if p.env_id == "PPS-Flush-v0" and p.shape == "fixed"]
    if not track or not flush:
        return [], {}
    key = ("gamma_deg", "delta_deg", "b_over_a")
    ok = _qualified(rows, study.success_floor)
    a = {tuple(r[k] for k in key): r for r in ok if r["part"] == track[0].name}
    b = {tuple(r[k] for k in key): r for r in ok if r["part"] == flush[0].name}
    both = sorted(set(a) & set(b))
    if not both:
        return ["No design is feasible and successful in both the positioning and the contact task."], {}
    pts = np.array([[a[d]["rms_error_mm"], b[d]["peak_force"]] for d in both])
    front = pareto_front(pts)
    reference = (float(pts[:, 0].max() * 1.1), float(pts[:, 1].max() * 1.1))
    on_front = [d for d, p in zip(both, pts, strict=True) if any(np.allclose(p, f) for f in front)]
    lines = [
        f"Over the {len(both)} designs feasible in both `{track[0].name}` and `{flush[0].name}` and successful in at "
        f"least {study.success_floor:.0%} of the episodes of each: the Pareto front of "
        f"positioning error (RMS tool pose error, mm) against contact force (peak, N) has {len(front)} designs: "
        + "; ".join(
            f"gamma {d[0]:g}, delta {d[1]:g} ({a[d]['rms_error_mm']:.3g} mm, {b[d]['peak_force']:.3g} N)"
            for d in on_front
        )
        + f". Hypervolume {hypervolume(pts, reference):.4g} (reference point {reference[0]:.3g} mm, "
        f"{reference[1]:.3g} N).",
    ]
    for name, (gamma, delta) in PAPER_OPTIMA.items():
        d = next((d for d in both if d[0] == gamma and d[1] == delta), None)
        lines.append(
            f"The paper's {name}: "
            + (
                "not feasible and successful in both tasks."
                if d is None
                else ("on the front." if d in on_front else "dominated.")
            )
        )
    front_info = {
        "parts": (track[0].name, flush[0].name),
        "reference": reference,
        "front": front.tolist(),
        "points": pts.tolist(),
    }
    return lines, front_info


def write_report(study: DesignStudy, out: Path, command: str) -> Path:
    """Write ``designs.csv``, ``correlations.csv``, ``front.json``, the maps and ``summary.md`` into ``out``."""
    rows = read_rows(out)
    _write_csv(rows, out / "designs.csv")
    correlations, answers, maps = [], [], []
    for part in study.parts:
        mine = [r for r in rows if r["part"] == part.name]
        correlations += _correlations(part, mine)
        answers += _answer(part, mine, read_episodes(out, part.name), study.success_floor)
        path = _maps(part, mine, out)
        if path is not None:
            maps.append(path.name)
    _write_csv(correlations, out / "correlations.csv")
    trade, front = _tradeoff(study, rows)
    (out / "front.json").write_text(json.dumps(front))
    feasible = sum(bool(r.get("feasible")) for r in rows)
    lines = [
        "# Design study",
        "",
        f"`{command}`",
        "",
        f"{len(rows)} designs of {study.n_designs} ({feasible} feasible), {study.episodes} episodes each from seed "
        f"{study.seed}; indices with the characteristic length {study.characteristic_length:g} m "
        "(2-norm and Frobenius).",
        "",
        "## The answer",
        "",
        *answers,
        "",
        "## The trade-off",
        "",
        *trade,
        "",
        "## Rank correlations",
        "",
        "Spearman's rho over a part's feasible designs, with a 95 % bootstrap interval over the designs (the 2-norm "
        "indices where the index varies; every pair, the Frobenius norm's too, in `correlations.csv`).",
        "",
        "| part | index | metric | rho [95 % CI] |",
        "|---|---|---|---|",
        *(
            f"| {c['part']} | {c['index']} | {c['metric']} | {c['rho']:.2f} [{c['low']:.2f}, {c['high']:.2f}] |"
            for c in correlations
            if c["index"].endswith("_2") and np.isfinite(c["rho"])
        ),
        "",
        *(f"![{m}]({m})" for m in maps),
        "",
        "Infeasible designs: "
        + (
            "; ".join(
                f"{r['part']} {_key(r, study.part(r['part']))}: {r['reason']}" for r in rows if not r.get("feasible")
            )
            or "none"
        )
        + ".",
    ]
    path = out / "summary.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def write_search_report(study: DesignStudy, out: Path, command: str) -> Path:
    """The search's designs (``search.csv``), its front and its hypervolume against the grid's, same reference."""
    assert study.search is not None
    search = study.search
    rows = read_rows(out / "search")
    _write_csv(rows, out / "search.csv")
    keys = [k for k, _ in search.objectives]

    def points(source: list[dict[str, Any]]) -> np.ndarray:
        by_design: dict[tuple[float, ...], dict[str, float]] = {}
        for r in source:
            if r["part"] in search.parts and r.get("feasible"):
                d = tuple(r[k] for k in ("gamma_deg", "delta_deg", "b_over_a"))
                by_design.setdefault(d, {}).update(
                    {f"{r['part']}.{c}": v for c, v in r.items() if isinstance(v, float)}
                )
        sign = [1.0 if d == "minimize" else -1.0 for _, d in search.objectives]
        return np.array(
            [
                [s * m[k] for s, k in zip(sign, keys, strict=True)]
                for m in by_design.values()
                if all(k in m for k in keys)
            ]
        ).reshape(-1, len(keys))

    found, grid = points(rows), points(read_rows(out))
    lines = [
        "# Design search",
        "",
        f"`{command}`",
        "",
        f"{len(found)} feasible designs of {search.trials} trials "
        f"({search.sampler}, seed {search.seed}); objectives: "
        + ", ".join(f"{k} ({d})" for k, d in search.objectives)
        + ".",
    ]
    if len(grid) and len(found) and len(keys) == 2:
        both = np.vstack([grid, found])
        reference = (float(both[:, 0].max() * 1.1), float(both[:, 1].max() * 1.1))
        hv_grid, hv_found = hypervolume(grid, reference), hypervolume(found, reference)
        lines += [
            "",
            f"Hypervolume: search {hv_found:.4g}, grid {hv_grid:.4g} ({len(grid)} designs), ratio "
            f"{hv_found / hv_grid:.1%}, on the reference point ({reference[0]:.4g}, {reference[1]:.4g}).",
        ]
    path = out / "search.md"
    path.write_text("\n".join(lines) + "\n")
    return path
