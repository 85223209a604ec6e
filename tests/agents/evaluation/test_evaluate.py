"""pps-eval: changed conditions (--env-set), the progress bar, chunked jobs and rl-zoo3 folders."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pps_agents.evaluation.cli import main
from pps_agents.evaluation.report import conditions
from pps_agents.evaluation.rollouts import evaluate, read_episodes, write_episodes

from pps_gym.envs.config_io import env_overrides


def test_env_overrides_parse_kwargs_and_section_fields():
    kwargs = env_overrides(["clearance=3e-4", "randomisation.friction=[0.4,0.6]", "randomisation.hole_tilt=0.05"])
    assert kwargs == {"clearance": 3e-4, "randomisation": {"friction": [0.4, 0.6], "hole_tilt": 0.05}}
    assert conditions(kwargs) == (
        "conditions changed from the defaults: clearance=0.0003, randomisation.friction=[0.4, 0.6], "
        "randomisation.hole_tilt=0.05"
    )
    assert conditions({}) == "default conditions"
    robot = env_overrides(["design.gamma=1.2", "design.b=0.13", "tool_length=0.1"])  # another robot
    assert robot == {"design": {"gamma": 1.2, "b": 0.13}, "tool_length": 0.1}


@pytest.mark.parametrize(
    ("item", "match"),
    [
        ("clearance", "KEY=VALUE"),
        ("clarance=1e-4", "unknown key 'clarance'; allowed: .*'clearance'"),
        ("render_mode=human", "unknown key 'render_mode'"),
        ("shape_action=target", "unknown key 'shape_action'"),  # a trained policy keeps its own
        ("clearance.x=1", "'clearance' has no fields"),
    ],
)
def test_env_overrides_name_the_bad_key(item, match):
    with pytest.raises(ValueError, match=match):
        env_overrides([item])


def test_bad_env_set_values_stop_pps_eval_with_the_parameter_and_range(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["stiff", "--episodes", "1", "--out", str(tmp_path), "--env-set", "clearance=1"])
    err = capsys.readouterr().err
    assert "clearance must be in [0.0001, 0.002], got 1.0" in err
    with pytest.raises(SystemExit):
        main(["stiff", "--episodes", "1", "--out", str(tmp_path), "--env-set", "randomisation.friction=[0.4]"])
    assert "friction must be a (min, max) pair" in capsys.readouterr().err
    assert not (tmp_path / "summary.md").exists()


def test_env_set_changes_the_episodes_and_the_summary_names_the_conditions(tmp_path, capsys):
    argv = ["stiff", "--episodes", "2", "--workers", "1", "--seed", "777000", "--out", str(tmp_path)]
    assert main([*argv, "--env-set", "clearance=3e-4", "--env-set", "randomisation.friction=[0.6,0.6]"]) == 0
    err = capsys.readouterr().err
    assert "pps-eval" in err and "2/2" in err  # the progress bar
    summary = (tmp_path / "summary.md").read_text()
    assert "clearance=0.0003, randomisation.friction=[0.6, 0.6]" in summary
    assert "seeds 777000-777001" in summary
    changed = evaluate("PPS-Insert-v0", ["stiff"], 2, 777000, workers=1, env_kwargs={"clearance": 3e-4})
    default = evaluate("PPS-Insert-v0", ["stiff"], 2, 777000, workers=1)
    assert [r["peak_force"] for r in changed] != [r["peak_force"] for r in default]


def test_chunked_jobs_in_workers_give_the_episodes_of_one_process(monkeypatch):
    import pps_agents.evaluation.rollouts as evaluation

    monkeypatch.setattr(evaluation, "CHUNK", 4)  # 6 episodes: chunks of 4 and 2, four jobs over two workers
    one = evaluate("PPS-Insert-v0", ["switch", "compliant"], 6, 778000, workers=1, keep_traces=0)
    two = evaluate("PPS-Insert-v0", ["switch", "compliant"], 6, 778000, workers=2, keep_traces=0)
    assert [(r["policy"], r["seed"]) for r in one] == [
        (p, s) for p in ("switch", "compliant") for s in range(778000, 778006)
    ]
    np.testing.assert_equal(one, two)  # NaN (no insertion time) counts as equal


def test_each_episode_says_how_it_ended_and_the_summary_counts_the_failures():
    from pps_agents.evaluation.report import summary
    from pps_agents.evaluation.rollouts import OUTCOMES, _outcome

    ok = {"is_success": False, "physics_ok": True, "peak_contact_force": 12.0}
    assert _outcome({**ok, "is_success": True}, True, 50.0) == "success"
    assert _outcome({**ok, "physics_ok": False, "peak_contact_force": 80.0}, True, 50.0) == "physics"
    assert _outcome({**ok, "peak_contact_force": 50.5}, True, 50.0) == "damage"
    assert _outcome(ok, True, 50.0) == "stuck"
    assert _outcome({**ok, "peak_contact_force": 0.0}, False, 50.0) == "no_contact"
    # friction 0.9 makes stiff fail often (README's robustness grid: 7 % success)
    rows = evaluate(
        "PPS-Insert-v0", ["stiff"], 4, 779000, workers=1, env_kwargs={"randomisation": {"friction": [0.9, 0.9]}}
    )
    assert all(r["outcome"] in OUTCOMES and (r["outcome"] == "success") == r["success"] for r in rows)
    failed = {o: sum(r["outcome"] == o for r in rows) for o in OUTCOMES[1:]}
    assert sum(failed.values()) >= 1
    expected = ", ".join(f"{o} {n}" for o, n in failed.items() if n)
    assert f"| {expected} |" in summary(rows, "PPS-Insert-v0")


def test_read_episodes_types_again_what_write_episodes_wrote(tmp_path):
    rows = [
        {"policy": "runs/a", "seed": 7, "success": True, "outcome": "success", "peak_force": 6.5, "trace": [1]},
        {"policy": "stiff", "seed": 8, "success": False, "outcome": "stuck", "peak_force": math.nan, "trace": []},
    ]
    write_episodes(rows, tmp_path / "episodes.csv")
    back = read_episodes(tmp_path / "episodes.csv")
    assert [r["policy"] for r in back] == ["runs/a", "stiff"] and [r["outcome"] for r in back] == ["success", "stuck"]
    assert [r["success"] for r in back] == [True, False] and all(isinstance(r["success"], bool) for r in back)
    assert [r["seed"] for r in back] == [7.0, 8.0] and back[0]["peak_force"] == 6.5
    assert math.isnan(back[1]["peak_force"]) and "trace" not in back[0]
