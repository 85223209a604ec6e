"""The training profiler's accounting: every phase measured, none negative, the per-worker split right."""

import pytest

from benchmarks.profile_train import _per_process, profile

SMALL = [
    "n_timesteps=1024",
    "eval_freq=512",
    "eval_episodes=2",
    "checkpoint_freq=1024",
    "pretrain=null",
    "n_envs=4",
    "hyperparameters.n_steps=128",
    "hyperparameters.batch_size=128",
    "hyperparameters.n_epochs=1",
    "policy_kwargs.net_arch=[32, 32]",
]


def test_per_process_sums_each_workers_envs_then_averages():
    deltas = [(1.0, 2.0, 10), (3.0, 4.0, 10), (5.0, 6.0, 10), (7.0, 8.0, 10)]
    assert _per_process(deltas, [[0, 1], [2, 3]]) == (8.0, 10.0)
    assert _per_process(deltas, [[0], [1], [2], [3]]) == (4.0, 5.0)
    assert _per_process(deltas, [[0, 1, 2, 3]]) == (16.0, 20.0)


@pytest.mark.parametrize("vec_env", ["pinned", "dummy"])
def test_profile_of_a_short_run(vec_env):
    prof = profile([*SMALL, f"vec_env={vec_env}"])
    assert prof.env_steps == 1024
    for name in ("startup", "physics", "env_overhead", "inference", "updates", "evaluation"):
        assert getattr(prof, name) > 0, name
    assert prof.vector_env >= 0 and prof.other >= 0
    # the workers' env time fits in the collection time it is part of
    assert prof.physics + prof.env_overhead + prof.inference <= prof.total - prof.startup - prof.updates
    assert prof.train_steps_per_s > 0
    table = prof.table()
    assert table.count("\n") == 10 and "| PPO updates |" in table


def test_the_command_line_writes_its_report_and_refuses_too_few_steps(tmp_path, capsys):
    from benchmarks.profile_train import main

    with pytest.raises(SystemExit):
        main(["--steps", "1"])
    assert "--steps must be at least 2" in capsys.readouterr().err
    small = [s for s in SMALL if not s.startswith(("n_timesteps", "eval_freq", "checkpoint_freq", "pretrain"))]
    out = tmp_path / "profile.txt"
    args = ["--steps", "512", "--demo-episodes", "0", "--out", str(out)]
    assert main([*args, *[a for s in [*small, "vec_env=dummy"] for a in ("--set", s)]]) == 0
    report = out.read_text()
    assert report.startswith("python -m benchmarks.profile_train --steps 512") and "env physics" in report
    assert report.strip() in capsys.readouterr().out
