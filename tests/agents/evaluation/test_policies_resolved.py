"""A policy is named once and looked up once: ``evaluate`` resolves each spec before any worker starts, and
the run folder's config is read once per spec."""

from pps_agents import runs
from pps_agents.evaluation import policies
from pps_agents.evaluation.policies import ResolvedPolicy, resolve_policy
from pps_agents.evaluation.rollouts import evaluate
from pps_agents.tasks import task


def test_a_spec_is_parsed_and_its_run_config_read_once_per_evaluation(monkeypatch):
    reads, parses = [], []
    read_config, parse = runs.run_config, runs.PolicySpec.parse.__func__
    monkeypatch.setattr(runs, "run_config", lambda run: reads.append(run) or read_config(run))
    monkeypatch.setattr(
        runs.PolicySpec, "parse", classmethod(lambda cls, text: parses.append(text) or parse(cls, text))
    )
    rows = evaluate("PPS-Insert-v0", ["pretrained", "stiff"], 2, 500000, workers=1)
    assert [r["policy"] for r in rows] == ["pretrained", "pretrained", "stiff", "stiff"]
    assert parses == ["pretrained", "stiff"] and len(reads) == 1  # the shipped run's config.yaml, once


def test_a_resolved_policy_carries_what_its_run_was_trained_with():
    scripted = task("PPS-Insert-v0").policies
    shipped = resolve_policy("pretrained", scripted)
    assert shipped.run is not None and shipped.env_kwargs == runs.trained_env_kwargs("pretrained")
    assert shipped.residual is None and shipped.label == "pretrained"
    assert resolve_policy(shipped, scripted) is shipped  # already resolved: passed on as it is
    stiff = resolve_policy("stiff", scripted)
    assert stiff == ResolvedPolicy(runs.PolicySpec.parse("stiff")) and policies.policy_env_kwargs(stiff, {}) == {}
