"""Reproduce the paper's index maps (Figures 3, 6, 10) and write ``reproduction.md``.

Usage: ``pps-maps [--out DIR]`` or ``python -m pps_gym.maps``. Writes ``DIR/figures/*.png``,
``DIR/data/*.csv`` and ``DIR/reproduction.md``; every number in the report is computed here.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .core import (
    Design,
    IndexMaps,
    Workspace,
    cartesian_compliance,
    complete_pose,
    free_twists,
    index_maps,
    jacobian,
    limb_points,
    pose_delta0,
    screw_axis,
    wrench_rank,
)

PAPER = {"gci_max": 0.01285, "gpi_max": 1.7321}
K_ACTUATOR, K_CONSTRAINT = 2e4, 1e5  # N/m: actuator and limb-plane constraint springs, as in SimConfig
RIDGE_RTOL = 1e-9


def _write_csv(path: Path, maps: IndexMaps, values: np.ndarray) -> None:
    header = "delta_deg\\gamma_deg," + ",".join(f"{g:g}" for g in np.degrees(maps.gammas))
    rows = np.column_stack([np.degrees(maps.deltas), values])
    np.savetxt(path, rows, delimiter=",", header=header, comments="", fmt="%.10g")


def _heatmap(path: Path, maps: IndexMaps, values: np.ndarray, title: str, log: bool = False) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    fig, ax = plt.subplots(figsize=(5.6, 4.4), dpi=110)
    shown = np.ma.masked_invalid(np.where(np.isinf(values), np.nan, values))
    norm = LogNorm(vmin=float(shown.min()), vmax=float(shown.max())) if log else None
    cmap = matplotlib.colormaps["viridis"].with_extremes(bad="0.75")
    d, g = np.degrees(maps.deltas), np.degrees(maps.gammas)
    im = ax.pcolormesh(d, g, shown.T, shading="nearest", cmap=cmap, norm=norm)
    fig.colorbar(im, ax=ax)
    ax.set_xlabel("delta (deg)")
    ax.set_ylabel("gamma (deg)")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _ridge(maps: IndexMaps, values: np.ndarray) -> tuple[float, str]:
    """Maximum and a description of where it is attained (to RIDGE_RTOL)."""
    vmax = float(np.max(values))
    hits = np.argwhere(values >= vmax * (1 - RIDGE_RTOL))
    d, g = np.degrees(maps.deltas)[hits[:, 0]], np.degrees(maps.gammas)[hits[:, 1]]
    if len(hits) == 1:
        return vmax, f"delta = {d[0]:g}, gamma = {g[0]:g} deg"
    if np.all(g == g[0]):
        return vmax, f"tie along gamma = {g[0]:g} deg for delta in [{d.min():g}, {d.max():g}] deg ({len(hits)} points)"
    return vmax, f"{len(hits)} grid points"


def _kappas(jac: np.ndarray, length: float) -> dict[str, float]:
    j = jac.copy()
    j[:, 1:] /= length
    return {
        "2": float(np.linalg.cond(j, 2)),
        "fro": float(np.linalg.cond(j, "fro")),
        "fro / 3": float(np.linalg.cond(j, "fro")) / 3.0,
        "1": float(np.linalg.cond(j, 1)),
        "inf": float(np.linalg.cond(j, np.inf)),
    }


@dataclass(frozen=True)
class ComplianceCurves:
    """Lateral compliance against delta (6x6 model, a = b, level MP at height z), m/N: per gamma (deg),
    x and y at the MP centre and x 0.1 m below it, at the shapes ``deltas`` (rad)."""

    deltas: np.ndarray
    curves: dict[float, tuple[np.ndarray, np.ndarray, np.ndarray]]  # gamma -> (x centre, y centre, x below)


def _compliance_curves(a: float, z: float) -> ComplianceCurves:
    deltas = np.radians(np.geomspace(0.5, 90.0, 80))
    curves = {}
    for gamma_deg in (90.0, 60.0):
        cx, cy, ctip = [], [], []
        for dl in deltas:
            design = Design(a, a, float(dl), math.radians(gamma_deg))
            pose = complete_pose(design, z, 0.0, 0.0)
            c = cartesian_compliance(design, pose, K_ACTUATOR, K_CONSTRAINT)
            tip = cartesian_compliance(design, pose, K_ACTUATOR, K_CONSTRAINT, point=pose[:3] - [0, 0, 0.1])
            cx.append(c[0, 0])
            cy.append(c[1, 1])
            ctip.append(tip[0, 0])
        curves[gamma_deg] = (np.array(cx), np.array(cy), np.array(ctip))
    return ComplianceCurves(deltas, curves)


def _compliance_plot(path: Path, comp: ComplianceCurves, a: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    deltas, dd = comp.deltas, np.degrees(comp.deltas)
    fig, ax = plt.subplots(figsize=(6.0, 4.2), dpi=110)
    for (gamma_deg, (cx, cy, ctip)), colour in zip(comp.curves.items(), ("C0", "C1"), strict=True):
        ax.loglog(dd, cx * 1e6, color=colour, label=f"x at MP centre, gamma={gamma_deg:g}")
        ax.loglog(dd, ctip * 1e6, "--", color=colour, label=f"x 0.1 m below centre, gamma={gamma_deg:g}")
        ax.loglog(dd, cy * 1e6, ":", color=colour, label=f"y at MP centre, gamma={gamma_deg:g}")
    first = comp.curves[90.0][0][0]
    ref = 1.0 / (K_CONSTRAINT * np.sin(deltas) ** 2) * 1e6 * (first * K_CONSTRAINT * np.sin(deltas[0]) ** 2)
    ax.loglog(dd, ref, color="0.5", lw=0.8, label="~ 1 / (k_c sin^2 delta)")
    ax.set_xlabel("delta (deg)")
    ax.set_ylabel("lateral compliance (um/N)")
    ax.set_title(f"6x6 model, k_a = {K_ACTUATOR:g} N/m, k_c = {K_CONSTRAINT:g} N/m, a = b = {a * 1e3:g} mm", fontsize=8)
    ax.legend(fontsize=6)
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


@dataclass(frozen=True)
class Reproduction:
    """Everything the report states, computed (no files written): the index maps (2-norm and Frobenius
    in mm units, 2-norm in SI), their ridges, the condition numbers at D1, the wrench ranks and free
    twists at the singular shapes, the point G, and the lateral compliance curves."""

    a: float
    z: float
    n_workspace: int
    seconds: float
    maps: dict[str, IndexMaps]  # "2", "fro" (1 mm), "si" (2-norm, 1 m)
    ridges: dict[str, tuple[float, str]]  # "gci", "gpi", "fro", "si" -> (maximum, where)
    ridge_spread: float
    kappas: dict[str, float]
    ranks: dict[str, int]  # "star", "delta0", "gamma0"
    twist_delta0: np.ndarray
    twist_gamma0: np.ndarray
    axis: Any  # the screw axis of the free twist at delta = 0
    g_paper: np.ndarray
    g_level_depth: float  # m below the MP centre, level MP
    gamma_delta0: float
    compliance: ComplianceCurves


def compute(a: float = 0.125, n_workspace: int = 11) -> Reproduction:
    """Compute the paper's results and this project's additions for MP side ``a`` (m)."""
    ws = Workspace(n_psi=n_workspace, n_theta=n_workspace)
    length = 1e-3
    t0 = time.perf_counter()
    maps = {norm: index_maps(a, workspace=ws, norm=norm, characteristic_length=length) for norm in ("2", "fro")}
    maps["si"] = index_maps(a, workspace=ws, norm="2", characteristic_length=1.0)
    seconds = time.perf_counter() - t0
    main = maps["2"]
    ridges = {
        "gci": _ridge(main, main.gci),
        "gpi": _ridge(main, main.gpi),
        "fro": _ridge(maps["fro"], maps["fro"].gci),
        "si": _ridge(maps["si"], maps["si"].gci),
    }
    i90 = int(np.argmin(np.abs(main.gammas - np.pi / 2)))
    t_shape = Design(a, a, math.pi / 2, math.pi / 2)
    star = Design(a, a, math.pi / 3, math.pi / 2)
    d0 = Design(a, a, 0.0, math.radians(60))
    g0 = Design(a, a, math.pi / 3, 0.0)
    d0_pose = pose_delta0(d0, 0.0, ws.z, math.radians(1))
    g0_pose = complete_pose(g0, ws.z, math.radians(1), math.radians(-1))
    tw_d0 = free_twists(d0, d0_pose)
    axis = screw_axis(tw_d0[0])
    assert axis.point is not None
    (x1, _, z1), (x2, _, z2), _ = limb_points(d0, d0_pose)
    g = d0.gamma
    g_paper = np.array([(z1 - z2) / 2 / math.tan(g) + (x1 + x2) / 2, 0.0, (x1 - x2) / 2 * math.tan(g) + (z1 + z2) / 2])
    g_level = screw_axis(free_twists(d0, pose_delta0(d0, 0.0, ws.z, 0.0))[0]).point
    assert g_level is not None
    return Reproduction(
        a=a,
        z=ws.z,
        n_workspace=n_workspace,
        seconds=seconds,
        maps=maps,
        ridges=ridges,
        ridge_spread=float(np.ptp(main.gci[1:, i90])),
        kappas=_kappas(np.asarray(jacobian(t_shape, ws.z, 0.0, 0.0)), length),
        ranks={
            "star": wrench_rank(star, complete_pose(star, ws.z, math.radians(1), math.radians(-1))),
            "delta0": wrench_rank(d0, d0_pose),
            "gamma0": wrench_rank(g0, g0_pose),
        },
        twist_delta0=tw_d0[0],
        twist_gamma0=free_twists(g0, g0_pose)[0],
        axis=axis,
        g_paper=g_paper,
        g_level_depth=float(ws.z - g_level[2]),
        gamma_delta0=g,
        compliance=_compliance_curves(a, ws.z),
    )


def write_figures_and_data(r: Reproduction, out: Path) -> None:
    """The PNG maps and compliance plot into ``out/figures``, the CSV maps into ``out/data``."""
    figures, data = out / "figures", out / "data"
    figures.mkdir(parents=True, exist_ok=True)
    data.mkdir(parents=True, exist_ok=True)
    main = r.maps["2"]
    for key, title, log in (
        ("gci", "GCI (Fig. 3): 2-norm, characteristic length 1 mm", False),
        ("gpi", "GPI (Fig. 6): characteristic length 1 mm", False),
        ("gsi", "GSI (Fig. 10, log scale; grey = infinite): 1 mm", True),
    ):
        _heatmap(figures / f"{key}.png", main, getattr(main, key), title, log)
        _write_csv(data / f"{key}.csv", main, getattr(main, key))
    _heatmap(figures / "gci_fro.png", r.maps["fro"], r.maps["fro"].gci, "GCI, Frobenius norm / 3, 1 mm")
    _heatmap(
        figures / "gci_si.png", r.maps["si"], r.maps["si"].gci, "GCI, 2-norm, SI units (characteristic length 1 m)"
    )
    _compliance_plot(figures / "lateral_compliance.png", r.compliance, r.a)


def _fmt(v: np.ndarray) -> str:
    return "(" + ", ".join(f"{x:+.4f}" for x in v) + ")"


def _values(r: Reproduction) -> dict[str, Any]:
    """The report's numbers by name (shared by its sections)."""
    main = r.maps["2"]
    return {
        "main": main,
        "gsi_at": lambda di, gi: f"{main.gsi[di, gi]:.4g}",
        "kappa_paper": 1.0 / PAPER["gci_max"],
        **{f"{k}_max": v[0] for k, v in r.ridges.items()},
        **{f"{k}_where": v[1] for k, v in r.ridges.items()},
    }


def _results_table(r: Reproduction) -> list[str]:
    """The header and the table comparing every result with the paper."""
    v = _values(r)
    main, gsi_at, fmt, cmd = v["main"], v["gsi_at"], _fmt, "`pps-maps --out docs`"
    a, n_workspace, t_maps, g, axis, g_paper = r.a, r.n_workspace, r.seconds, r.gamma_delta0, r.axis, r.g_paper
    gci_max, gci_where, gpi_max, gpi_where = v["gci_max"], v["gci_where"], v["gpi_max"], v["gpi_where"]
    fro_max, fro_where, si_max, si_where, ridge_spread = (
        v["fro_max"],
        v["fro_where"],
        v["si_max"],
        v["si_where"],
        r.ridge_spread,
    )
    return [
        "# Reproduction of the paper's results",
        "",
        "Generated by `pps-maps --out docs` (also `python -m pps_gym.maps`, `make reproduce`); every number",
        "below is computed by that command. Workspace: the paper's (z = 300 mm, psi, theta in [-2, +2] deg),",
        f"uniform {n_workspace} x {n_workspace} grid; a = {a * 1e3:g} mm; delta, gamma in [0, 90] deg at 1 deg.",
        "Unless stated, the condition number uses the **2-norm** and the rotational Jacobian columns are divided",
        "by a **characteristic length of 1 mm** (the paper computes in millimetres and names neither).",
        f"Computing the three maps for both norms and the SI map took {t_maps:.2f} s.",
        "",
        "| result | paper | this project | command |",
        "|---|---|---|---|",
        f"| GCI maximum (Fig. 3) | 0.01285 at D1 (delta = gamma = 90 deg, T shape) | {gci_max:.5f}, {gci_where} "
        f"(spread along the ridge {ridge_spread:.1e}) | {cmd} |",
        f"| GCI maximum, Frobenius norm / 3 | - | {fro_max:.5f}, {fro_where} | {cmd} |",
        f"| GCI maximum, SI units (length 1 m) | - | {si_max:.5f}, {si_where} | {cmd} |",
        f"| GPI maximum (Fig. 6) | 1.7321 at D2 (delta = 60, gamma = 90 deg, star) | {gpi_max:.5f}, "
        f"{gpi_where} | {cmd} |",
        f"| GCI, GPI at delta = 0 | 0 | max GCI {main.gci[0].max():g}, max GPI {main.gpi[0].max():g} | {cmd} |",
        f"| GCI, GPI at gamma = 0 | 0 | max GCI {main.gci[:, 0].max():g}, max GPI {main.gpi[:, 0].max():g} | {cmd} |",
        f"| rank Q, star shape (ordinary) | 6 | {r.ranks['star']} | {cmd} |",
        f"| rank Q, delta = 0 (gamma = 60 deg) | < 6 | {r.ranks['delta0']} | {cmd} |",
        f"| rank Q, gamma = 0 (delta = 60 deg) | < 6 | {r.ranks['gamma0']} | {cmd} |",
        f"| free twist (v; w) at delta = 0, eq. (62) | rotation about an axis parallel to Y0 through G | "
        f"{fmt(r.twist_delta0)}: axis direction {fmt(axis.direction)}, pitch {axis.pitch:.1e} m | {cmd} |",
        f"| point G, eq. (63) (x = 0, z = 300 mm, theta = 1 deg) | {fmt(g_paper)} m from eq. (63) | "
        f"{fmt(axis.point)} m from the null space of Q | {cmd} |",
        f"| G at psi = theta = 0 | sqrt(3)/4 a tan(gamma) = {math.sqrt(3) / 4 * a * math.tan(g) * 1e3:.3f} mm "
        f"below the MP centre | {r.g_level_depth * 1e3:.3f} mm below | {cmd} |",
        f"| free twist at gamma = 0, eq. (65) | translation along Z0 | {fmt(r.twist_gamma0)} | {cmd} |",
        "| GSI near delta = 0 (gamma = 45 deg), Fig. 10 | grows near the singular shape | "
        "delta = 1, 5, 15, 45, 90 deg: "
        f"{gsi_at(1, 45)}, {gsi_at(5, 45)}, {gsi_at(15, 45)}, {gsi_at(45, 45)}, {gsi_at(90, 45)}; inf at 0 | {cmd} |",
        "| GSI near gamma = 0 (delta = 45 deg), Fig. 10 | grows near the singular shape | "
        "gamma = 1, 5, 15, 45, 90 deg: "
        f"{gsi_at(45, 1)}, {gsi_at(45, 5)}, {gsi_at(45, 15)}, {gsi_at(45, 45)}, {gsi_at(45, 90)}; inf at 0 | {cmd} |",
        "",
        "Figures: [GCI](figures/gci.png), [GPI](figures/gpi.png), [GSI](figures/gsi.png),",
        "[GCI, Frobenius](figures/gci_fro.png), [GCI, SI units](figures/gci_si.png),",
        "[lateral compliance versus delta](figures/lateral_compliance.png). Data: `data/gci.csv`, `data/gpi.csv`,",
        "`data/gsi.csv` (rows delta, columns gamma, degrees).",
        "",
        "![GCI](figures/gci.png) ![GPI](figures/gpi.png) ![GSI](figures/gsi.png)",
        "",
    ]


def _disagreements(r: Reproduction) -> list[str]:
    """Where the reproduction and the paper differ, and why; the errata used."""
    v = _values(r)
    gsi_at, kap, a, kappa_paper = v["gsi_at"], r.kappas, r.a, v["kappa_paper"]
    gci_max, si_max, si_where = v["gci_max"], v["si_max"], v["si_where"]
    return [
        "## Disagreements with the paper, and why",
        "",
        "**The GCI value.** At gamma = 90 deg every actuator is vertical and l_i = z_Ai, so the Jacobian does",
        "not depend on delta: GCI and GPI are constant along the whole gamma = 90 deg",
        "line, and D1 (T shape) and D2 (star) lie on one ridge rather than being isolated maxima. At the",
        "workspace centre J has orthogonal columns of norms sqrt(3), a/sqrt(2) and a/sqrt(2) (in mm), so",
        f"kappa_2 = a / (sqrt(6) mm) = {kap['2']:.2f} and LCI = {1 / kap['2']:.5f}; the tilts of +-2 deg barely",
        f"change it (GCI {gci_max:.5f}). The paper's 0.01285 means kappa = {kappa_paper:.1f}. The condition",
        "number of the same Jacobian under other norms:",
        "",
        "| norm | kappa at D1, workspace centre | 1 / kappa |",
        "|---|---|---|",
        *[f"| {k} | {v:.2f} | {1 / v:.5f} |" for k, v in kap.items()],
        "",
        "None gives 0.01285; the closest is the unweighted Frobenius norm (0.01385, 8 % high). The paper's",
        "value cannot be reproduced without knowing its norm and length unit; the shape of its map (high and",
        "flat for delta, gamma >= 15 deg, zero on both singular edges) is reproduced.",
        "",
        f"**Units matter.** In SI units (length 1 m) the GCI maximum moves to {si_where}",
        f"({si_max:.4f}): the rotational columns (m/rad) then weigh about a/sqrt(2) = {a / math.sqrt(2):.3f}",
        "against the unit translational column, so tilted actuators balance them better. See",
        "[the SI map](figures/gci_si.png).",
        "",
        "**GPI.** The reproduced maximum sqrt(3) = 1.73205 matches the paper's 1.7321: it is the norm of the",
        "translational column (three vertical unit actuators), the smallest singular value in mm units. It",
        "holds for every delta in (0, 90] deg at gamma = 90 deg, so the star shape is one of many optima.",
        "",
        "**GSI near delta = 0.** The paper's GSI (eq. 12, K = J^T J on the actuated subspace, rigid",
        f"constraints) grows only mildly as delta -> 0 (gamma = 45 deg: {gsi_at(1, 45)} at 1 deg against",
        f"{gsi_at(45, 45)} at 45 deg) and jumps to infinity at delta = 0: with rigid limb-plane constraints the",
        "MP is laterally rigid for every delta > 0. Near gamma = 0 it does grow smoothly,",
        "because the actuated subspace itself loses stiffness there. The smooth growth near delta = 0 that",
        "Figure 10 suggests appears only once the constraint compliance is modelled: see the 6x6 plot below.",
        "",
        "**Errata used here** (tests in `tests/core/test_kinematics.py`):",
        "",
        "- Eqs. (36)-(37) carry a stray cos(delta): from the general form (34),",
        "  l_2 = z_A2 sin(gamma) + (x_A2 - sqrt(3)/6 b) cos(gamma) / cos(delta); the printed J1 (45) inherits it.",
        "- Eqs. (39)-(40), delta = 90 deg: the constant is b/2 cos(gamma), not sqrt(3)/2 b cos(gamma)",
        "  (y_B2 = -b/2). The offset does not change the Jacobian J2 (46). Found while testing.",
        "- The workspace '-2 deg <= psi <= -2 deg' is read as [-2, +2] deg.",
        "- delta = 0 is assemblable only with a = b (psi = phi = 0); it uses (x, z, theta) and J3, eq. (47),",
        "  whose rows 2 and 3 are identical, so LCI = P_min = 0 exactly there.",
        "",
    ]


def _compliance_section(r: Reproduction) -> list[str]:
    """The lateral compliance against delta, with a table at chosen shapes."""
    lines = [
        "## A plot the paper lacks: lateral compliance versus delta (6x6 model)",
        "",
        f"k_a = {K_ACTUATOR:g} N/m per actuator, k_c = {K_CONSTRAINT:g} N/m per limb-plane constraint,",
        "a = b, z = 300 mm, psi = theta = 0. With rigid constraints the MP would be laterally rigid for every",
        "delta > 0; with constraint compliance the lateral (x) compliance grows like 1 / (k_c sin^2 delta).",
        "",
        "![lateral compliance](figures/lateral_compliance.png)",
        "",
        "| delta (deg) | C_xx at MP centre, gamma = 90 deg (um/N) | C_yy (um/N) |",
        "|---|---|---|",
    ]
    picks = [0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 60.0, 90.0]
    cx, cy, _ = r.compliance.curves[90.0]
    dd = np.degrees(r.compliance.deltas)
    for target in picks:
        i = int(np.argmin(np.abs(dd - target)))
        lines.append(f"| {dd[i]:.2f} | {cx[i] * 1e6:.4g} | {cy[i] * 1e6:.4g} |")
    lines.append("")
    return lines


def report_text(r: Reproduction) -> str:
    """The report (Markdown): the comparison table, the disagreements and the compliance section."""
    return "\n".join([*_results_table(r), *_disagreements(r), *_compliance_section(r)])


def build(out: Path, a: float = 0.125, n_workspace: int = 11) -> Path:
    """Compute everything, write figures, CSVs and the report into ``out``; return the report path."""
    r = compute(a, n_workspace)
    write_figures_and_data(r, out)
    report = out / "reproduction.md"
    report.write_text(report_text(r))
    return report


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point ``pps-maps``."""
    parser = argparse.ArgumentParser(prog="pps-maps", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/maps"), help="output folder (default: out/maps)")
    parser.add_argument("--a", type=float, default=0.125, help="MP side in metres (default: the paper's 0.125)")
    parser.add_argument("--n-workspace", type=int, default=11, help="grid points per tilt axis (default 11)")
    args = parser.parse_args(argv)
    if not (args.a > 0 and math.isfinite(args.a)):
        parser.error(f"--a must be a positive length in metres, got {args.a}")
    if args.n_workspace < 1:
        parser.error(f"--n-workspace must be >= 1, got {args.n_workspace}")
    report = build(args.out, args.a, args.n_workspace)
    print(f"wrote {report} and figures/, data/ beside it")
    return 0


if __name__ == "__main__":
    sys.exit(main())
