"""pps-design: study files, one design's evaluation, the report's statistics, an embedded study and its report,
the multi-objective search, and a study that loses a node of a loopback cluster."""

from __future__ import annotations

import json
import math
import os
import secrets
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from pps_agents.design.evaluate import evaluate_design, tool_length
from pps_agents.design.report import hypervolume, pareto_front, spearman_estimate
from pps_agents.design.rows import design_file, read_rows
from pps_agents.design.study import DesignPoint, load_study

from pps_gym.core import Design
from pps_gym.sim import SimConfig
from tests.ray_cluster import cmdline, descendants, free_port, kill, raylets, stop_cluster

REPO = Path(__file__).resolve().parents[3]
TINY = REPO / "configs" / "design" / "tiny.yaml"
GRID = REPO / "experiments" / "design_study" / "grid.yaml"


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"episodes": 0}, r"episodes must be an integer in \[1, 100000\]"),
        ({"seedz": 1}, r"unknown keys \['seedz'\]"),
        ({"parts": []}, "parts must be a non-empty list"),
        ({"parts": [{"name": "x", "env_id": "PPS-Nope-v0"}]}, r"missing keys"),
    ],
)
def test_bad_study_files_name_the_key(tmp_path, change, match):
    data = {**yaml.safe_load(TINY.read_text()), **change}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ValueError, match=match):
        load_study(path)


@pytest.mark.parametrize(
    ("field", "value", "match"),
    [
        ("env_id", "PPS-Nope-v0", "env_id must be one of"),
        ("policy", "wiggle", r"policy must be one of \['stiff', 'compliant'\]"),
        ("shape", "switch", "shape switch needs a policy with positioning and contact shapes"),
        ("tool", "long", r"tool must be one of \['task', 'rcc'\]"),
        (
            "grid",
            {"gamma_deg": [95], "delta_deg": [60], "b_over_a": [1.0]},
            r"gamma_deg\[\] must be a number in \[1, 90\]",
        ),
        ("grid", {"gamma_deg": [60], "delta_deg": [60]}, r"missing keys \['b_over_a'\]"),
    ],
)
def test_a_bad_part_names_its_field_and_range(tmp_path, field, value, match):
    data = yaml.safe_load(TINY.read_text())
    data["parts"][0][field] = value
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ValueError, match=match):
        load_study(path)


def test_the_committed_grid_study_is_the_size_it_claims():
    study = load_study(GRID)
    sizes = {p.name: len(p.points()) for p in study.parts}
    assert sizes["track"] >= 48 and sizes["flush"] >= 48 and sizes["insert"] >= 25 and study.episodes >= 30
    assert (
        study.search is not None
        and study.search.trials * len(study.search.parts) <= (sizes["track"] + sizes["flush"]) / 4
    )


def test_the_tool_tip_goes_to_the_designs_centre_of_compliance():
    physics = SimConfig()
    for gamma in (30.0, 45.0, 60.0):
        g = math.sqrt(3) / 4 * 0.125 * math.tan(math.radians(gamma))  # G, the limit as delta -> 0
        assert tool_length(Design.from_degrees(0.125, 0.125, 60, gamma), physics) == pytest.approx(g, rel=0.01)


def test_a_design_out_of_reach_is_recorded_as_infeasible_with_its_reason():
    study = load_study(TINY)
    flush = study.part("flush")

    def reason(gamma: float) -> str:
        point = DesignPoint((("gamma_deg", gamma), ("delta_deg", 60.0), ("b_over_a", 1.0)))
        row = evaluate_design(study, flush, point).row
        assert row["feasible"] is False
        return row["reason"]

    assert "outside the 30-300 mm a tool reaches" in reason(85.0)  # G about 540 mm below the MP
    assert "within the task's 80 mm tool width" in reason(45.0)  # G 54 mm: shorter than flush's pad is wide
    assert reason(90.0).startswith("the remote centre of compliance is 0 mm below")  # it turns about its centre


def test_pareto_front_hypervolume_and_rank_correlation():
    pts = np.array([[1.0, 5.0], [2.0, 3.0], [3.0, 4.0], [4.0, 1.0], [np.nan, 0.0]])
    assert pareto_front(pts).tolist() == [[1.0, 5.0], [2.0, 3.0], [4.0, 1.0]]
    # the area under the staircase up to (5, 6): 1 x 1 + 2 x 3 + 1 x 5
    assert hypervolume(pts, (5.0, 6.0)) == pytest.approx(1 * 1 + 2 * 3 + 1 * 5)
    x = np.arange(10.0)
    assert spearman_estimate(x, x**3)[:1] == (pytest.approx(1.0),)
    rho, low, high = spearman_estimate(x, -x + np.random.default_rng(0).normal(0, 3, 10))
    assert low <= rho <= high and rho < 0


@pytest.fixture(scope="module")
def tiny_study(tmp_path_factory):
    """The tiny study run as the design-study page runs a study, ``make design-study`` (the grid on embedded
    Ray, the README's ``pps-design configs/design/tiny.yaml``, then its search), into a folder of its own."""
    out = tmp_path_factory.mktemp("design") / "out"
    done = subprocess.run(
        ["make", "-s", "design-study", f"STUDY={TINY}", f"DESIGN_OUT={out}"],
        cwd=REPO, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    return load_study(TINY), out


def test_a_study_writes_one_row_per_design_and_its_report(tiny_study):
    # that a kept row is read, not evaluated again: test_design_rows.py
    study, out = tiny_study
    rows = read_rows(out)
    assert len(rows) == study.n_designs == 6
    assert sum(not r["feasible"] for r in rows) == 1  # flush at gamma 90: no centre of compliance within reach
    summary = (out / "summary.md").read_text()
    assert "## The answer" in summary and "| track | gci_2 | rms_error_mm |" in summary
    assert "The paper's star shape (GPI), gamma 90, delta 60 deg" in summary


def test_make_design_study_runs_the_grid_then_the_search(tiny_study):
    _, out = tiny_study
    assert len(list((out / "search").rglob("*.json"))) >= 3  # the search's trials kept their rows
    report = (out / "search.md").read_text()
    assert "3 trials (tpe, seed 0)" in report


def _running_trial(raylet: int) -> bool:
    """Whether a Tune trial (an ``ImplicitFunc`` actor) runs under the node of ``raylet``."""
    return any(cmdline(pid).startswith(b"ray::ImplicitFunc") for pid in descendants(raylet))


def _two_design_study(tmp_path: Path) -> Path:
    """One part of the tiny study, two designs of one episode: one trial for each node of the cluster."""
    tiny = yaml.safe_load(TINY.read_text())
    track = {**tiny["parts"][0], "grid": {"gamma_deg": [45, 60], "delta_deg": [60], "b_over_a": [1.0]}}
    path = tmp_path / "two.yaml"
    path.write_text(yaml.safe_dump({"episodes": 1, "seed": tiny["seed"], "parts": [track]}))
    return path


def test_a_study_that_loses_a_node_finishes_on_the_head_with_every_design_once(tmp_path):
    study_file = _two_design_study(tmp_path)
    study = load_study(study_file)
    ray = shutil.which("ray", path=str(Path(sys.executable).parent))
    port = free_port()
    address = f"127.0.0.1:{port}"
    common = ["--num-cpus", "1", "--disable-usage-stats"]
    env = {**os.environ, "RAY_ADDRESS": "", "RAY_AUTH_TOKEN": secrets.token_hex(32)}
    env.pop("RAY_AUTH_TOKEN_PATH", None)
    out = tmp_path / "out"
    try:
        subprocess.run(
            [ray, "start", "--head", "--node-ip-address", "127.0.0.1", "--port", address.split(":")[1],
             "--include-dashboard", "false", *common],
            check=True, capture_output=True, env=env, timeout=120,
        )  # fmt: skip
        head = raylets(port)
        subprocess.run(
            [ray, "start", "--address", address, "--node-ip-address", "127.0.0.1", *common],
            check=True, capture_output=True, env=env, timeout=120,
        )  # fmt: skip
        (second,) = raylets(port) - head
        study_run = subprocess.Popen(
            [str(Path(sys.executable).parent / "pps-design"), str(study_file), "--out", str(out), "--address", address],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
        )  # fmt: skip
        deadline = time.monotonic() + 300
        while not _running_trial(second) and time.monotonic() < deadline:  # a trial runs on the second node
            time.sleep(0.1)
        assert _running_trial(second), "no trial reached the second node"
        kept = {p: p.stat().st_mtime_ns for p in (out / "designs").rglob("*.json")}  # rows written before the loss
        kill(list(reversed(descendants(second))))  # the second machine is lost: its raylet and its workers
        output, _ = study_run.communicate(timeout=600)
        assert study_run.returncode == 0, output[-3000:]
    finally:
        stop_cluster(port)
    rows = read_rows(out)
    assert len(rows) == study.n_designs  # no design lost, none twice (a design's row is its one file)
    for part in study.parts:
        for point in part.points():
            assert json.loads(design_file(out, part.name, point).read_text())["row"]["part"] == part.name
    part = study.parts[0]  # the values an evaluation without Ray gives
    assert rows == [
        evaluate_design(study, part, point).row
        for point in sorted(part.points(), key=lambda p: design_file(out, part.name, p))
    ]
    assert {p: p.stat().st_mtime_ns for p in kept} == kept  # a retried trial read them, none was written again


def test_an_index_flat_along_a_ridge_has_every_design_of_the_ridge_as_its_optimum():
    from pps_agents.design.report import _ties

    rows = [
        {"feasible": True, "gci_2": 0.408, "delta_deg": 5.0},
        {"feasible": True, "gci_2": 0.408 * (1 + 1e-12), "delta_deg": 60.0},
        {"feasible": True, "gci_2": 0.40, "delta_deg": 30.0},
        {"feasible": False, "gci_2": 0.408, "delta_deg": 90.0},
    ]
    assert [r["delta_deg"] for r in _ties(rows, rows[0], "gci_2")] == [5.0, 60.0]
