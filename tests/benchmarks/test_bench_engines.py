"""The engines' benchmark steps both engines through the same scripted episodes and reports their ratio."""

from benchmarks import bench_engines


def test_the_engines_run_the_same_episodes_and_the_ratio_is_theirs(capsys):
    figures = bench_engines.run(rounds=1, episodes=1)
    ratio = figures["mujoco_steps_per_s"] / figures["pybullet_steps_per_s"]
    assert figures["ratio"] == ratio and ratio > 0
    for engine in bench_engines.ENGINES:  # the bare physics is a part of the env step
        assert figures[f"{engine}_physics_per_s"] > figures[f"{engine}_steps_per_s"]
    assert "MuJoCo / PyBullet env steps/s" in capsys.readouterr().out
