"""A trained policy acting stochastically (``SPEC:stochastic``): a seeded sample of its own Gaussian."""

import gymnasium as gym
import numpy as np
import pytest
from pps_agents.evaluation.policies import load_policy, start_episode
from pps_agents.evaluation.rollouts import evaluate
from pps_agents.ppo.trained import TrainedPolicy
from pps_agents.runs import PolicySpec, find_run

import pps_gym  # noqa: F401


@pytest.fixture(scope="module")
def env():
    env = gym.make("PPS-Insert-v0")
    yield env
    env.close()


def _actions(policy, env, seed: int, steps: int = 5) -> np.ndarray:
    obs, _ = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    actions = []
    for _ in range(steps):
        actions.append(policy(obs))
        obs, *_ = env.step(actions[-1])
    return np.array(actions)


def test_the_suffix_names_a_trained_policy_only():
    assert PolicySpec.parse("pretrained:stochastic") == PolicySpec("pretrained:stochastic", "pretrained", None, True)
    assert PolicySpec.parse("runs/x") == PolicySpec("runs/x", "runs/x", None, False)
    assert PolicySpec.parse("runs/x@300:stochastic") == PolicySpec("runs/x@300:stochastic", "runs/x", 300, True)
    with pytest.raises(ValueError, match="STEPS in RUN@STEPS must be an integer"):
        PolicySpec.parse("runs/x@latest")
    assert find_run("pretrained:stochastic") == find_run("pretrained")
    env = gym.make("PPS-Insert-v0")
    try:
        with pytest.raises(ValueError, match="'switch:stochastic': only a trained policy acts stochastically"):
            load_policy("switch:stochastic", env)
    finally:
        env.close()


def _state_with_both_kinds(env, policy: TrainedPolicy, std: np.ndarray, seed: int = 5):
    """The first state of a seeded episode, acted deterministically, where the policy's mean is beyond a bound
    in some dimension and far inside the action space in another; with its mean action."""
    obs, _ = env.reset(seed=seed)
    start_episode(policy, obs, seed)
    for _ in range(env.spec.max_episode_steps):
        mean = policy(obs)  # SB3's deterministic action, clipped
        if (np.abs(mean) == 1.0).any() and (np.abs(mean) + 3 * std < 1).any():
            return obs, mean
        obs, _, terminated, truncated, _ = env.step(mean)
        if terminated or truncated:
            break
    pytest.fail(f"no state of episode {seed} has the mean both at a bound and inside the action space")


def test_samples_follow_the_policys_gaussian_clipped_to_the_action_space(env):
    policy = TrainedPolicy(find_run("pretrained"), env, stochastic=True)
    std = policy.model.policy.log_std.exp().detach().numpy()
    obs, mean = _state_with_both_kinds(env, TrainedPolicy(find_run("pretrained"), env), std)
    samples = np.array([policy(obs) for _ in range(2000)])
    assert samples.shape == (2000, 4) and samples.dtype == np.float32
    assert np.all(np.abs(samples) <= 1.0)
    inside = np.abs(mean) + 3 * std < 1  # dimensions that the clipping hardly reaches (0.1 % of samples)
    bound = np.abs(mean) == 1.0  # dimensions whose mean is beyond a bound (clipped to it)
    np.testing.assert_allclose(samples.mean(axis=0)[inside], mean[inside], atol=4 * std.max() / np.sqrt(2000))
    np.testing.assert_allclose(samples.std(axis=0)[inside], std[inside], rtol=0.1)
    assert np.all(np.mean(samples[:, bound] == mean[bound], axis=0) > 0.5)  # most samples clipped to the bound


def test_episode_actions_depend_on_the_episode_seed_only(env):
    policy = load_policy("pretrained:stochastic", env.unwrapped)
    first = _actions(policy, env, 11)
    _actions(policy, env, 12)
    np.testing.assert_array_equal(_actions(policy, env, 11), first)  # not on the episodes before it
    assert not np.allclose(_actions(policy, env, 12)[0], first[0])
    deterministic = _actions(load_policy("pretrained", env.unwrapped), env, 11)
    assert not np.allclose(first, deterministic)


def test_pps_eval_rows_are_reproducible_across_workers():
    one = evaluate("PPS-Insert-v0", ["pretrained:stochastic"], episodes=2, seed=3999100, workers=1)
    two = evaluate("PPS-Insert-v0", ["pretrained:stochastic"], episodes=2, seed=3999100, workers=2)
    assert [r["policy"] for r in one] == ["pretrained:stochastic"] * 2
    assert [(r["seed"], r["peak_force"]) for r in one] == [(r["seed"], r["peak_force"]) for r in two]
