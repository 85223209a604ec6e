"""Plant one error at a time in pps_gym and pps_agents and show that the tests named for it fail on each.

    .venv/bin/python tests/plant_errors.py            # writes tests/plant_errors.txt, its last result

Each error is planted in a copy of the repository's files in a temporary folder, whose ``pps_gym`` and
``pps_agents`` (its ``agents/``) come first on the path of the tests run there, in process and in the
processes they start; the working tree is never touched. A line per error: the tests that failed, or ``NOT
CAUGHT``; the exit status is 1 when an error went uncaught, or when the unplanted copy fails a named test.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a script: tests.repo_copy from the repository
from tests.repo_copy import copy_repository  # noqa: E402

RESULT = ROOT / "tests" / "plant_errors.txt"


@dataclass(frozen=True)
class Planted:
    """An error: what is wrong, the file (repository path), the exact text there, its replacement, and the
    tests that must catch it (pytest node ids or files)."""

    what: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]


DESIGN = "tests/agents/design/test_design_rows.py"
MATHS = "tests/agents/design/test_report_maths.py"
RULES = "tests/envs/tasks/test_track_flush_rules.py"
ERRORS = (
    Planted("a design's metric interval is its mean", "agents/design/evaluate.py",
            "    if len(values) < 2 or np.ptp(values) == 0:", "    if True:", (DESIGN,)),
    Planted("a kept design row is evaluated again", "agents/design/driver.py",
            "    if path.exists():", "    if False:", (DESIGN,)),
    Planted("b/a scales the base, which does not enter the Jacobian", "agents/design/evaluate.py",
            'Design(base / point["b_over_a"], base,', 'Design(base, base * point["b_over_a"],', (DESIGN,)),
    Planted("the compliance is taken above the MP", "agents/design/evaluate.py",
            "tip = pose[:3] - np.array([0.0, 0.0, length])", "tip = pose[:3] + np.array([0.0, 0.0, length])",
            (DESIGN,)),
    Planted("the indices ignore the study's characteristic length", "agents/design/evaluate.py",
            "row.update(_indices(d, study.characteristic_length, prefix))", "row.update(_indices(d, 0.125, prefix))",
            (DESIGN,)),
    Planted("Insert's positioning error reported in metres", "agents/design/evaluate.py",
            '("positioning_error", "positioning_error_mm", 1e3)', '("positioning_error", "positioning_error_mm", 1.0)',
            (DESIGN,)),
    Planted("the search's reference point at the worst point, not beyond it", "agents/design/report.py",
            "reference = (float(both[:, 0].max() * 1.1), float(both[:, 1].max() * 1.1))",
            "reference = (float(both[:, 0].max()), float(both[:, 1].max()))", (MATHS,)),
    Planted("the best design's spread picks the worst one", "agents/design/report.py",
            "sign = 1.0 if _lower_is_better(metric) else -1.0", "sign = -1.0 if _lower_is_better(metric) else 1.0",
            (MATHS,)),
    Planted("a tie in the first objective keeps the worse second", "agents/design/report.py",
            "np.lexsort((pts[:, 1], pts[:, 0]))", "np.lexsort((-pts[:, 1], pts[:, 0]))", (MATHS,)),
    Planted("a point beyond the reference adds area", "agents/design/report.py",
            "front = front[(front[:, 0] < reference[0]) & (front[:, 1] < reference[1])]", "front = front", (MATHS,)),
    Planted("Spearman's interval collapses onto its median", "agents/design/report.py",
            "low, high = np.percentile(draws, [2.5, 97.5])", "low, high = np.percentile(draws, [50, 50])",
            (MATHS,)),
    Planted("pps-eval's mean and peak contact force columns swapped", "agents/evaluation/report.py",
            "{np.mean(col['mean_contact_force']):.1f} / {np.mean(col['peak_force']):.1f}",
            "{np.mean(col['peak_force']):.1f} / {np.mean(col['mean_contact_force']):.1f}",
            ("tests/agents/evaluation/test_report.py",)),
    Planted("the success interval at 90 %", "agents/evaluation/report.py",
            "def wilson_interval(successes: int, n: int, z: float = 1.96)",
            "def wilson_interval(successes: int, n: int, z: float = 1.645)",
            ("tests/agents/evaluation/test_report.py",)),
    Planted("a trained policy acts on raw observations", "agents/ppo/trained.py",
            "            return np.asarray(norm.normalize_obs(obs), dtype=np.float32)", "            return obs",
            ("tests/agents/test_pretrained.py::test_pps_eval_of_the_shipped_policy_succeeds_on_seeded_episodes",)),
    Planted("Flush succeeds one step after hold_steps", "pps_gym/envs/tasks/flush.py",
            "success = self.seated_steps >= w.hold_steps", "success = self.seated_steps > w.hold_steps", (RULES,)),
    Planted("Flush's seated count is not reset when the pad unseats", "pps_gym/envs/tasks/flush.py",
            "self.seated_steps = self.seated_steps + 1 if seated else 0",
            "self.seated_steps = self.seated_steps + 1 if seated else self.seated_steps", (RULES,)),
    Planted("Flush's damage is no failure", "pps_gym/envs/tasks/flush.py",
            "failure = (not health.ok) or self.force > self.damage_force", "failure = not health.ok", (RULES,)),
    Planted("a lost tool never ends a Track episode", "pps_gym/envs/tasks/track.py",
            "failure = (not health.ok) or lost", "failure = not health.ok", (RULES,)),
    Planted("a dataset's chunks come back in reverse", "agents/collect.py",
            "for part in pool.map(_collect_block, jobs):", "for part in pool.map(_collect_block, jobs[::-1]):",
            ("tests/agents/test_collect.py::test_chunks_over_workers_keep_the_seeds_in_order_and_the_log_gets_one_line",)),
    Planted("a staged run's eval log adds up the stages' counts", "agents/ppo/recipe_record.py",
            'offset = int(entry.get("env_steps") or offset)', 'offset += int(entry.get("env_steps") or 0)',
            ("tests/agents/ppo/test_recipe.py::test_a_three_stage_eval_log_counts_each_stage_from_the_env_steps_before_it",)),
    Planted("a config key's range is not checked", "agents/schema.py",
            "    return spec.high is None or value <= spec.high", "    return True",
            ("tests/agents/ppo/test_train.py::test_config_rejects_bad_keys_and_values",
             "tests/agents/ppo/test_config.py::test_errors_name_the_file_the_key_and_the_allowed_values")),
    Planted("a class named in policy_kwargs reaches SB3 as its name", "agents/ppo/train.py",
            "kwargs = resolve_kwargs(cfg.policy_kwargs, policy_class(cfg.policy)) or None",
            "kwargs = dict(cfg.policy_kwargs) or None",
            ("tests/agents/ppo/test_train.py::test_an_activation_named_in_the_config_builds_the_policy_with_it",)),
    Planted("a PPO argument the config sets is not checked against PPO's signature", "agents/schema.py",
            "        if hint is not inspect.Parameter.empty and not fits(value, hint):", "        if False:",
            ("tests/agents/ppo/test_train.py::test_config_rejects_bad_keys_and_values",)),
    Planted("a contact task without damage_force is registered", "agents/tasks.py",
            "        if self.DAMAGE_ARGUMENT not in env.kwarg_names():", "        if False:",
            ("tests/agents/test_tasks.py::test_a_contact_report_refuses_at_registration_a_task_that_lacks_what_it_reads",)),
    Planted("an unknown --env-set key reaches the env", "agents/evaluation/rollouts.py",
            "    unknown = [key for key in env_kwargs if key not in settings]", "    unknown = []",
            ("tests/agents/test_tasks.py::test_pps_eval_names_a_kwarg_the_task_does_not_take_and_lists_those_it_takes",)),
    Planted("the main guard is never seen", "pps_gym/workers.py",
            '    return names == ["__name__"] and values == ["__main__"]', "    return False",
            ("tests/test_workers.py::test_the_guard_is_found_either_way_round_and_nested",)),
    Planted("an optional package is found under every extra", "pps_gym/extras.py",
            'r.marker and r.marker.evaluate({"extra": extra})', "r.marker",
            ("tests/test_extras.py::test_each_optional_package_is_found_under_its_extra",)),
    Planted("the example press task reads the sensor's force as the tool's", "docs/examples/press_policies.py",
            'return float(-(rotation @ LAYOUT.read(obs, "force"))[2])',
            'return float((rotation @ LAYOUT.read(obs, "force"))[2])',
            ("tests/test_example_task.py::test_the_press_task_reads_the_pads_force_and_the_sensor_reads_its_reaction",)),
)  # fmt: skip


def _copy(root: Path) -> Path:
    """The repository's tracked files under ``root``, and a folder whose ``pps_agents`` is the copy's ``agents``."""
    repo = copy_repository(root / "repo")
    (root / "packages").mkdir()
    (root / "packages" / "pps_agents").symlink_to(repo / "agents")
    return repo


def _run(repo: Path, tests: tuple[str, ...]) -> tuple[int, list[str]]:
    path = os.pathsep.join([str(repo.parent / "packages"), str(repo), os.environ.get("PYTHONPATH", "")])
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", "-o", "addopts=", *tests],
        capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=path), cwd=repo, timeout=900,
    )  # fmt: skip
    return proc.returncode, re.findall(r"^FAILED \S+::(\w+)", proc.stdout, flags=re.M)


def main() -> int:
    lines, uncaught = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        repo = _copy(Path(tmp))
        named = tuple(dict.fromkeys(t for e in ERRORS for t in e.tests))
        code, failed = _run(repo, named)
        if code != 0:
            print(f"the unplanted copy fails: {failed or code}")
            return 1
        lines.append(f"unplanted: the {len(named)} named tests pass")
        for error in ERRORS:
            file = repo / error.path
            pristine = file.read_text()
            if pristine.count(error.old) != 1:
                raise SystemExit(f"{error.path}: expected {error.old!r} once; the planted errors are out of date")
            file.write_text(pristine.replace(error.old, error.new))
            try:
                code, failed = _run(repo, error.tests)
            finally:
                file.write_text(pristine)
            uncaught += code == 0
            lines.append(
                f"{error.what} ({error.path}): " + (f"caught by {', '.join(failed)}" if code else "NOT CAUGHT")
            )
            print(lines[-1], flush=True)
    lines.append(f"{len(ERRORS) - uncaught} of {len(ERRORS)} planted errors caught")
    RESULT.write_text("\n".join(lines) + "\n")
    print(lines[-1])
    return 1 if uncaught else 0


if __name__ == "__main__":
    sys.exit(main())
