"""The asymmetric actor-critic: the actor never reads the critic's entries, a symmetric policy grows into one,
and pps-train / pps-eval run it end to end."""

import numpy as np
import pytest
import torch as th
import yaml
from gymnasium import spaces
from pps_agents.evaluation.rollouts import evaluate
from pps_agents.ppo.asymmetric import AsymmetricActorCriticPolicy, grow_critic_inputs, grow_observation_statistics
from pps_agents.ppo.config import DEFAULT_CONFIG, apply_overrides, load_train_config
from pps_agents.ppo.train import learn, prepare, train
from pps_agents.runs import trained_env_kwargs
from stable_baselines3 import PPO
from stable_baselines3.common.policies import ActorCriticPolicy

from pps_gym.envs.tasks.insert import CRITIC_OBS_LAYOUT, OBS_LAYOUT

from .test_train import SMALL

ACTOR, FULL = OBS_LAYOUT.size, CRITIC_OBS_LAYOUT.size
ASYMMETRIC = ["policy=AsymmetricMlpPolicy", "env_kwargs.critic_observation=true"]


def _policy(size: int = FULL, actor: int = ACTOR) -> AsymmetricActorCriticPolicy:
    box = spaces.Box(-1.0, 1.0, (size,), np.float32)
    action = spaces.Box(-1.0, 1.0, (4,), np.float32)
    return AsymmetricActorCriticPolicy(box, action, lambda _: 1e-3, net_arch=[16, 16], actor_inputs=actor)


def test_the_actor_ignores_the_critic_entries_and_the_critic_reads_them():
    th.manual_seed(0)
    policy = _policy()
    with th.no_grad():
        policy.mlp_extractor.value_net[0].weight.normal_()
    obs = th.zeros((1, FULL))
    changed = obs.clone()
    changed[0, ACTOR:] = 5.0
    with th.no_grad():
        actions = [policy.get_distribution(x).distribution.mean for x in (obs, changed)]
        values = [policy.predict_values(x) for x in (obs, changed)]
        forward = [policy(x, deterministic=True)[0] for x in (obs, changed)]
    assert th.equal(actions[0], actions[1]) and th.equal(forward[0], forward[1])
    assert not th.equal(values[0], values[1])
    assert policy.mlp_extractor.policy_net[0].in_features == ACTOR
    assert policy.mlp_extractor.value_net[0].in_features == FULL


@pytest.mark.parametrize("actor", [0, FULL, 2.5, True])
def test_actor_inputs_out_of_range_is_named(actor):
    with pytest.raises(ValueError, match=rf"actor_inputs must be an integer in \[1, {FULL - 1}\]"):
        _policy(actor=actor)


def test_a_symmetric_policy_grows_into_one_that_acts_and_values_alike():
    th.manual_seed(1)
    box, action = spaces.Box(-1.0, 1.0, (ACTOR,), np.float32), spaces.Box(-1.0, 1.0, (4,), np.float32)
    symmetric = ActorCriticPolicy(box, action, lambda _: 1e-3, net_arch=[16, 16])
    obs = th.randn((3, ACTOR))
    loss = symmetric.evaluate_actions(obs, th.zeros((3, 4)))[0].sum()  # an Adam step: moments to carry over
    symmetric.optimizer.zero_grad()
    loss.backward()
    symmetric.optimizer.step()
    grown = _policy(actor=ACTOR)
    grow_critic_inputs(grown, symmetric.state_dict(), symmetric.optimizer.state_dict())
    full = th.cat([obs, th.randn((3, FULL - ACTOR))], dim=1)
    with th.no_grad():
        assert th.allclose(grown.predict_values(full), symmetric.predict_values(obs))
        mean = grown.get_distribution(full).distribution.mean
        assert th.allclose(mean, symmetric.get_distribution(obs).distribution.mean)
    weight = grown.mlp_extractor.value_net[0].weight
    index = [p is weight for p in grown.parameters()].index(True)
    moments = grown.optimizer.state_dict()["state"][index]["exp_avg"]
    assert moments.shape == weight.shape and th.all(moments[:, ACTOR:] == 0)
    with pytest.raises(
        ValueError, match=r"policy_net.0.weight has shape \(16, 33\), the asymmetric policy needs \(16, 34\)"
    ):
        grow_critic_inputs(_policy(size=FULL + 1, actor=ACTOR + 1), symmetric.state_dict(), None)


def test_observation_statistics_grow_from_the_layout_bounds():
    mean, var = grow_observation_statistics(np.ones(2), np.full(2, 4.0), np.array([0.0, -2.0]), np.array([8.0, 2.0]))
    np.testing.assert_allclose(mean, [1, 1, 4, 0])
    np.testing.assert_allclose(var, [4, 4, 4, 1])
    with pytest.raises(ValueError, match="high > low"):
        grow_observation_statistics(np.ones(1), np.ones(1), np.ones(1), np.ones(1))


@pytest.mark.parametrize(
    "overrides",
    [["policy=AsymmetricMlpPolicy"], ["env_kwargs.critic_observation=true"], ["policy=CnnPolicy"]],
)
def test_the_policy_and_the_critic_entries_go_together(overrides):
    cfg = load_train_config(DEFAULT_CONFIG)
    with pytest.raises(ValueError, match="policy"):
        apply_overrides(cfg, [*overrides, "pretrain=null"])


def test_an_asymmetric_fine_tune_of_a_symmetric_run_trains_and_evaluates(tmp_path):
    import pickle

    base = apply_overrides(load_train_config(DEFAULT_CONFIG), [*SMALL, "n_timesteps=512", "pretrain=null"])
    source = tmp_path / "source"
    train(base, source, 3, progress_bar=False)
    tuned_cfg = apply_overrides(base, [*ASYMMETRIC, f"init_from={source}", "n_timesteps=1024", "critic_warmup=512"])
    prepared = prepare(tuned_cfg, tmp_path / "tuned", 4)
    symmetric = PPO.load(str(source / "model.zip"), device="cpu")
    obs = th.randn((2, FULL))
    with th.no_grad():
        mean = prepared.model.policy.get_distribution(obs).distribution.mean
        assert th.allclose(mean, symmetric.policy.get_distribution(obs[:, :ACTOR]).distribution.mean)
    with (source / "vecnormalize.pkl").open("rb") as f:
        stats = pickle.load(f).obs_rms
    np.testing.assert_array_equal(prepared.venv.obs_rms.mean[:ACTOR], stats.mean)
    assert prepared.venv.obs_rms.mean.shape == (FULL,) and prepared.venv.obs_rms.count == stats.count
    learn(prepared, progress_bar=False)
    run = tmp_path / "tuned"
    assert trained_env_kwargs(str(run)) == {"critic_observation": True}
    assert yaml.safe_load((run / "init_from.yaml").read_text())["source_env_steps"] == 512
    rows = evaluate("PPS-Insert-v0", [str(run)], episodes=2, seed=123, workers=1)
    assert len(rows) == 2 and all(np.isfinite(r["peak_force"]) for r in rows)


def test_an_asymmetric_run_from_scratch_is_deterministic(tmp_path):
    cfg = apply_overrides(
        load_train_config(DEFAULT_CONFIG), [*SMALL, *ASYMMETRIC, "n_envs=1", "n_timesteps=256", "pretrain=null"]
    )
    params = []
    for name in ("a", "b"):
        train(cfg, tmp_path / name, 5, progress_bar=False)
        params.append(PPO.load(str(tmp_path / name / "model.zip"), device="cpu").policy.state_dict())
    assert all(th.equal(params[0][k], params[1][k]) for k in params[0])
    assert params[0]["mlp_extractor.value_net.0.weight"].shape[1] == FULL
    assert params[0]["mlp_extractor.policy_net.0.weight"].shape[1] == ACTOR
