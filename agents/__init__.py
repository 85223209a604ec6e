"""pps_agents: training, evaluation, sweeps and scripted shape policies for the pps_gym tasks.

The package is layered, each layer importing only those below it: ``resources``, ``stats``, ``runs`` (the
one module that knows a run folder's layout) and ``datasets`` (Minari datasets read back); ``tasks`` (what
the agents know of each task); ``scripted`` (one module per task); ``ppo`` (training); ``evaluation``;
``collect`` (pps-collect), ``tuning`` (what the Ray Tune drivers share), ``sweep``, ``design``
(pps-design) and ``zoo``. The user-facing API is exported here, imported on first use so that
``import pps_agents`` stays light::

    import pps_agents
    recipe = pps_agents.load_recipe("configs/ppo_insert_recipe.yaml")
    pps_agents.train_recipe(recipe, run_dir, seed)   # pps-train
    rows = pps_agents.evaluate(env_id, ["pretrained", "stiff"], episodes=50)   # pps-eval
    print(pps_agents.summary(rows, env_id))
    policy = pps_agents.load_policy("pretrained", env)
"""

from __future__ import annotations

from typing import Any

from pps_gym.extras import require

__all__ = [
    "FlushScriptedPolicy",
    "InsertScriptedPolicy",
    "PolicySpec",
    "TrackScriptedPolicy",
    "evaluate",
    "load_policy",
    "load_recipe",
    "load_train_config",
    "summary",
    "train",
    "train_recipe",
]

#: public name -> the module that defines it
_EXPORTS = {
    "FlushScriptedPolicy": "pps_agents.scripted",
    "InsertScriptedPolicy": "pps_agents.scripted",
    "TrackScriptedPolicy": "pps_agents.scripted",
    "PolicySpec": "pps_agents.runs",
    "evaluate": "pps_agents.evaluation.rollouts",
    "load_policy": "pps_agents.evaluation.policies",
    "load_recipe": "pps_agents.ppo.recipe",
    "load_train_config": "pps_agents.ppo.config",
    "summary": "pps_agents.evaluation.report",
    "train": "pps_agents.ppo.train",
    "train_recipe": "pps_agents.ppo.recipe",
}


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'pps_agents' has no attribute {name!r}")
    return getattr(require(_EXPORTS[name], f"pps_agents.{name}"), name)


def __dir__() -> list[str]:
    return sorted(__all__)
