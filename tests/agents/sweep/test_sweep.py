"""pps-sweep on Ray Tune: the statistics by hand, sweep-file validation, an embedded sweep with a trial
that fails once, resume, and a two-node cluster on loopback."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
import yaml
from pps_agents.sweep.driver import (
    build_parser,
    check_kept_trials,
    continue_command,
    load_sweep,
    run_sweep,
    run_trial,
    trained_robot,
    trial_config,
    unfinished_trials,
)
from pps_agents.sweep.records import restore_records, save_records
from pps_agents.sweep.report import collect, write_summary
from pps_agents.tasks import task

from tests.docs.test_code_blocks import blocks
from tests.ray_cluster import free_port, stop_cluster

REPO = Path(__file__).resolve().parents[3]
TINY = REPO / "configs" / "sweeps" / "tiny.yaml"


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"seedz": [1]}, r"unknown keys \['seedz'\]"),
        ({"evaluation": {"episodes": 10, "seed": 2_000_000}}, r"overlap the demonstrations \(seed 0\) seeds"),
        ({"evaluation": {"episodes": 10, "seed": 900_000}}, "overlap the training evaluation seeds"),
        ({"baseline": "nope"}, r"baseline 'nope' is not one of the configurations \['default'\]"),
        ({"cpus_per_trial": 0}, r"cpus_per_trial must be an integer in \[1, 1024\]"),
        ({"base_config": "nope.yaml"}, r"base_config 'nope.yaml' is neither a file"),
        ({"grid": {"hyperparameters.learning_rate": [2.0]}}, r"learning_rate must be a number in \(0, 1\]"),
        ({"random": {"x": {"normal": [0, 1]}}}, "random.x must be one of"),
        ({"variants": {"a": {}, "b": {"env_kwargs.design": {"gamma": 1.2}}}}, "must train on one robot"),
    ],
)
def test_bad_sweep_files_name_the_key(tmp_path, change, match):
    data = {**yaml.safe_load(TINY.read_text()), **change}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ValueError, match=match):
        load_sweep(path)


def test_a_base_config_beside_the_sweep_file_is_found_from_anywhere(tmp_path, monkeypatch):
    study = tmp_path / "study"
    study.mkdir()
    shutil.copyfile(REPO / "configs" / "ppo_insert.yaml", study / "mine.yaml")
    (study / "sweep.yaml").write_text(yaml.safe_dump({**yaml.safe_load(TINY.read_text()), "base_config": "mine.yaml"}))
    monkeypatch.chdir(tmp_path)
    base = Path(load_sweep(Path("study") / "sweep.yaml").base_config)
    assert base.is_absolute() and base == (study / "mine.yaml").resolve()  # trials run elsewhere


def test_a_sweeps_robot_is_the_design_its_variants_train_on(tmp_path):
    data = {
        **yaml.safe_load(TINY.read_text()),
        "variants": {"tall": {"env_kwargs.design": {"gamma": 1.2}}},
        "baseline": None,
    }
    path = tmp_path / "tall.yaml"
    path.write_text(yaml.safe_dump(data))
    spec = load_sweep(path)
    assert trained_robot(trial_config(spec, spec.variants["tall"], {})) == {"design": {"gamma": 1.2}}
    assert trained_robot(trial_config(load_sweep(TINY), {}, {})) == {}  # the default robot


def _test_sweep(tmp_path: Path, n_timesteps: int = 2048) -> Path:
    """configs/sweeps/tiny.yaml cut for the tests: ``n_timesteps`` a trial (evaluations every 1024) and final
    evaluations of 2 episodes."""
    data = yaml.safe_load(TINY.read_text())
    data["n_timesteps"] = n_timesteps
    data["evaluation"] = {"episodes": 2, "seed": 3_000_000}
    tmp_path.mkdir(parents=True, exist_ok=True)
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def fail_once(config, spec, out):
    """The trial function, except that seed 1's first attempt raises (as a crashed trial would)."""
    marker = Path(out) / f"failed_once_s{config['seed']}"
    if config["seed"] == 1 and not marker.exists():
        marker.write_text("x")
        raise RuntimeError("injected failure")
    run_trial(config, spec, out)


def test_embedded_sweep_retries_a_failed_trial_reports_resumes_and_summarises(tmp_path, monkeypatch):
    spec = load_sweep(_test_sweep(tmp_path / "in"))
    out = tmp_path / "out"
    results = run_sweep(spec, out, trainable=fail_once)
    assert (out / "failed_once_s1").exists() and not results.errors
    finals = sorted(r.metrics["configuration"] + str(r.config["seed"]) for r in results)
    assert finals == ["default0", "default1"] and all(r.metrics["phase"] == "final" for r in results)
    for seed in (0, 1):  # ordinary pps-train runs, reporting at every evaluation
        run = out / "runs" / f"default_s{seed}"
        for name in ("config.yaml", "model.zip", "vecnormalize.pkl", "eval_log.csv", "final_eval.csv", "tb"):
            assert (run / name).exists(), name
        assert len((run / "eval_log.csv").read_text().splitlines()) >= 1 + 2  # evaluations every 1024 steps
        policies = {row.split(",")[0] for row in (run / "final_eval.csv").read_text().splitlines()[1:]}
        assert policies == {run.name}  # the record names the trial, not a path of this machine
    progress = [json.loads(line) for p in (out / "tune").glob("*/result.json") for line in p.open()]
    assert sum(p["phase"] == "training" for p in progress) >= 4 and sum(p["phase"] == "final" for p in progress) == 2
    assert (out / "scripted_eval.csv").read_text().count("\n") == 1 + len(task("PPS-Insert-v0").policies) * 2
    summary = write_summary(spec, out, "pps-sweep tiny").read_text()
    assert "`pps-sweep tiny`" in summary and "| default | 0 1 |" in summary and "switch (scripted)" in summary
    assert (out / "learning_curves.png").exists() and (out / "summary.csv").exists()
    with pytest.raises(ValueError, match="holds a sweep already"):
        run_sweep(spec, out)
    stamps = {p: p.stat().st_mtime_ns for p in (out / "runs").rglob("*.csv")}
    assert run_sweep(spec, out, resume=True, trainable=fail_once) == []  # every trial finished: none reruns
    assert {p: p.stat().st_mtime_ns for p in (out / "runs").rglob("*.csv")} == stamps

    kept, elsewhere = tmp_path / "kept", tmp_path / "elsewhere"  # a sweep carried to another machine
    assert save_records(out, kept) == ["default_s0", "default_s1"]
    assert not list(kept.rglob("*.zip")) and (kept / "summary.md").exists()
    assert restore_records(kept, elsewhere) == ["default_s0", "default_s1"]
    check_kept_trials(spec, elsewhere)
    changed = replace(spec, variants={"default": {**spec.variants["default"], "hyperparameters.learning_rate": 5e-4}})
    lr = trial_config(spec, spec.variants["default"], {}).stages[0].config.hyperparameters["learning_rate"]
    with pytest.raises(ValueError, match=rf"hyperparameters.learning_rate=0.0005 here, {lr!r} there"):
        check_kept_trials(changed, elsewhere)  # another config's records are not reported as this one's
    with monkeypatch.context() as m:  # every trial was finished: nothing runs, Ray does not start
        m.setattr("pps_agents.sweep.driver.ray_session", None)
        assert run_sweep(spec, elsewhere) == [] and run_sweep(spec, elsewhere, resume=True) == []
    assert not list((elsewhere / "runs").rglob("model.zip"))  # the kept trials trained nothing
    kept_success = sorted(t.success for t in collect(elsewhere))
    assert kept_success == sorted(r.metrics["final_success"] for r in results)


def fails_or_stops_before_final(config, spec, out):
    """Seed 0's trial crashes on every attempt; seed 1's ends after a training report without its final one,
    as an interrupted trial does."""
    from ray import tune

    if config["seed"] == 0:
        raise RuntimeError("injected failure")
    tune.report({"phase": "training", "timesteps": 0})


def test_a_sweep_with_unfinished_trials_does_not_evaluate_the_scripted_policies(tmp_path):
    spec = replace(load_sweep(_test_sweep(tmp_path / "in")), max_failures=0)
    out = tmp_path / "out"
    results = run_sweep(spec, out, trainable=fails_or_stops_before_final)
    assert len(unfinished_trials(results)) == 2  # the failed and the unfinished one
    assert not (out / "scripted_eval.csv").exists()


def test_sweep_on_a_two_node_cluster_on_loopback(tmp_path):
    """The docs' cluster block (docs/sweeps.md) as written, on loopback: a token, a head and a second node of one
    CPU each, and a 2-trial sweep with ``--address``, whose trials report from different nodes."""
    (block,) = [code for _, code, _ in blocks("docs/sweeps.md") if "ray start --head" in code]
    port = free_port()
    address = f"127.0.0.1:{port}"
    one_cpu = "--node-ip-address 127.0.0.1 --num-cpus 1 --disable-usage-stats"
    for old, new in (
        ("ray start --head --port 6379", f"ray start --head --port {address.split(':')[1]} --include-dashboard false"),
        ("HEAD_IP:6379", address),
        ("configs/sweeps/seeds.yaml", str(_test_sweep(tmp_path, n_timesteps=1024))),  # one evaluation a trial
        ("/shared/sweep_seeds", str(tmp_path / "out")),
    ):
        assert old in block
        block = block.replace(old, new)
    block = block.replace(f"--address {address}  ", f"--address {address} {one_cpu} ", 1)
    block = block.replace(" --include-dashboard false", f" --include-dashboard false {one_cpu}", 1)
    bin_dir = str(Path(sys.executable).parent)
    env = {**os.environ, "RAY_ADDRESS": "", "HOME": str(tmp_path), "PATH": f"{bin_dir}:{os.environ['PATH']}"}
    env.pop("RAY_AUTH_TOKEN", None)  # the block's `ray get-auth-token --generate` makes the cluster's token
    env.pop("RAY_AUTH_TOKEN_PATH", None)
    try:
        done = subprocess.run(["bash", "-e", "-c", block], capture_output=True, text=True, env=env, timeout=600)
        assert done.returncode == 0, block + done.stdout[-3000:] + done.stderr[-3000:]
        finals = [
            json.loads(line)
            for p in (tmp_path / "out" / "tune").glob("*/result.json")
            for line in p.open()
            if '"phase": "final"' in line
        ]
        assert sorted(f["config"]["seed"] for f in finals) == [0, 1]
        assert len({f["node"] for f in finals}) == 2  # one CPU per node: the trials ran on both nodes
        assert (tmp_path / "out" / "summary.md").exists()
    finally:
        stop_cluster(port)  # `ray stop` would end every Ray instance on the machine, another test's too


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        ([], "pps-sweep s.yaml --out out/s --resume"),
        (["--records", "kept"], "pps-sweep s.yaml --out out/s --records kept --resume"),
        (["--address", "h:6379", "--resume"], "pps-sweep s.yaml --out out/s --address h:6379 --resume"),
    ],
)
def test_the_command_to_continue_a_sweep_keeps_its_records_and_cluster(extra, expected):
    args = build_parser().parse_args(["s.yaml", "--out", "out/s", *extra])
    assert continue_command(args) == expected


def test_spec_round_trips_for_the_trials():
    from dataclasses import asdict

    from pps_agents.sweep.driver import _spec_from_dict

    spec = load_sweep(TINY)
    assert _spec_from_dict(asdict(spec)) == spec
    assert replace(spec, baseline=None).labels() == ["default"]


@pytest.mark.parametrize("name", sorted(p.name for p in (REPO / "configs" / "sweeps").glob("*.yaml")))
def test_every_shipped_sweep_file_loads(name):
    from pps_agents.sweep.driver import check_seeds_disjoint, load_sweep

    spec = load_sweep(REPO / "configs" / "sweeps" / name)
    check_seeds_disjoint(spec)
