"""The env-step profiler's accounting: every part timed, the nested parts inside their callers, none above the step."""

from benchmarks.profile_env import PARTS, run


def test_profile_of_a_few_steps(capsys):
    out = run(n_steps=60, warmup=5)
    top = [label for label, *_ in PARTS if not label.startswith(" ")]
    assert all(out[label] > 0.0 for label, *_ in PARTS)
    assert sum(out[label] for label in top) <= out["total"]
    assert out["  forward kinematics"] + out["  tool compliance"] <= out["robot: sensing"]
    assert out["  guard"] + out["  commanded tool points"] <= out["task: scoring"]
    assert "wrappers and glue" in capsys.readouterr().out
