"""The critic's warm-up: only the value function learns in the updates before its env steps."""

import torch
from pps_agents.ppo.config import DEFAULT_CONFIG, apply_overrides, load_train_config
from pps_agents.ppo.train import learn, prepare

RESIDUAL_CONFIG = DEFAULT_CONFIG.parent / "ppo_insert_residual.yaml"
SMALL = [
    "n_envs=2",
    "vec_env=dummy",
    "eval_freq=100000",
    "eval_episodes=1",
    "checkpoint_freq=512",
    "hyperparameters.n_steps=128",
    "hyperparameters.batch_size=128",
    "hyperparameters.n_epochs=2",
    "policy_kwargs.net_arch=[16, 16]",
]


def _parameters(model):
    policy = model.policy
    actor = [*policy.mlp_extractor.policy_net.parameters(), *policy.action_net.parameters(), policy.log_std]
    critic = [*policy.mlp_extractor.value_net.parameters(), *policy.value_net.parameters()]
    return [p.detach().clone() for p in actor], [p.detach().clone() for p in critic]


def _changed(before, after):
    return any(not torch.equal(a, b) for a, b in zip(before, after, strict=True))


def test_the_actor_is_frozen_for_the_warmup_and_learns_after_it(tmp_path):
    cfg = apply_overrides(load_train_config(RESIDUAL_CONFIG), [*SMALL, "n_timesteps=512"])
    cfg = apply_overrides(cfg, ["critic_warmup=768"])  # the updates at 256 and 512 env steps are the critic's
    prepared = prepare(cfg, tmp_path / "warm", 0)
    actor0, critic0 = _parameters(prepared.model)
    learn(prepared, progress_bar=False)
    actor1, critic1 = _parameters(prepared.model)
    assert not _changed(actor0, actor1) and _changed(critic0, critic1)

    longer = apply_overrides(cfg, ["n_timesteps=1024"])  # the updates at 768 and 1024 steps move the actor too
    resumed = prepare(longer, tmp_path / "warm", 0, resume=True)
    learn(resumed, progress_bar=False)
    actor2, _ = _parameters(resumed.model)
    assert _changed(actor1, actor2)
    assert all(p.requires_grad for p in resumed.model.policy.parameters())


def test_the_eval_log_shape_means_are_per_episode_means_split_at_the_first_contact():
    import math

    from pps_agents.ppo.callbacks import _EpisodeShapes

    shapes = _EpisodeShapes()
    rad = math.radians
    # env 0: two free steps at 60 and 40 deg, then contact at 10 and 2 deg; env 1, interleaved: never touches
    shapes.add(0, {"delta": rad(60), "peak_contact_force": 0.0}, False)
    shapes.add(1, {"delta": rad(30), "peak_contact_force": 0.0}, False)
    shapes.add(0, {"delta": rad(40), "peak_contact_force": 0.2}, False)
    shapes.add(1, {"delta": rad(50), "peak_contact_force": 0.0}, True)
    shapes.add(0, {"delta": rad(10), "peak_contact_force": 3.0}, False)
    shapes.add(0, {"delta": rad(2), "peak_contact_force": 3.0}, True)
    free, contact = shapes.means()
    assert math.isclose(free, (50.0 + 40.0) / 2) and math.isclose(contact, 6.0)
    assert [math.isnan(v) for v in _EpisodeShapes().means()] == [True, True]
