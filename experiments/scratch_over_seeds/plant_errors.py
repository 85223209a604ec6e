"""Plant one error at a time in ``pps_agents.stats`` and show that ``tests/agents/test_stats.py`` fails on each.

    python experiments/scratch_over_seeds/plant_errors.py

Each error is applied to a copy of the ``pps_agents`` package in a temporary folder put first on the
``PYTHONPATH`` (the editable install's finder comes after it), so the working tree, and any training run that
imports it meanwhile, are never touched. Prints one line per error: the tests that failed, or ``NOT CAUGHT``;
the exit status is 1 when an error went uncaught or the unplanted copy fails.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
STATS = Path("pps_agents") / "stats.py"
TESTS = ROOT / "tests" / "agents" / "test_stats.py"

#: (what is wrong, the exact text in agents/stats.py, its replacement)
ERRORS = (
    (
        "IQM trims a tenth, not a quarter",
        "stats.trim_mean(scores, 0.25, axis=axis)",
        "stats.trim_mean(scores, 0.1, axis=axis)",
    ),
    ("intervals at 50 %, not 95 %", "CONFIDENCE = 0.95", "CONFIDENCE = 0.5"),
    ("intervals at 99.9 %, not 95 %", "CONFIDENCE = 0.95", "CONFIDENCE = 0.999"),
    ("a tie counts as a loss", "+ 0.5 * (a == b).mean(axis=(-2, -1))", "+ 0.0 * (a == b).mean(axis=(-2, -1))"),
    ("a tie counts as a win", "+ 0.5 * (a == b).mean(axis=(-2, -1))", "+ 1.0 * (a == b).mean(axis=(-2, -1))"),
    (
        "pooled runs resampled across tasks",
        "resampled = np.concatenate([t[rng.integers(0, len(t), (REPS, len(t)))] for t in tasks], axis=1)",
        "resampled = pooled[rng.integers(0, len(pooled), (REPS, len(pooled)))]",
    ),
    ("fewer than 4 runs not called the mean", "if runs >= MIN_RUNS_TO_TRIM:", "if True:"),
)


def _run_tests(package_parent: Path) -> tuple[int, list[str]]:
    env = dict(os.environ, PYTHONPATH=f"{package_parent}{os.pathsep}{os.environ.get('PYTHONPATH', '')}")
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-o", "addopts=", str(TESTS)],
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
    )
    failed = re.findall(r"^FAILED \S+::(\w+)", proc.stdout, flags=re.M)
    return proc.returncode, failed


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "pps_agents"
        shutil.copytree(ROOT / "agents", copy, ignore=shutil.ignore_patterns("__pycache__"))
        pristine = (copy.parent / STATS).read_text()
        code, failed = _run_tests(copy.parent)
        if code != 0:
            print(f"the unplanted copy fails: {failed or code}")
            return 1
        print("unplanted: all tests pass")
        uncaught = 0
        for what, old, new in ERRORS:
            if pristine.count(old) != 1:
                raise SystemExit(f"{STATS}: expected the text {old!r} once; the planted errors are out of date")
            (copy.parent / STATS).write_text(pristine.replace(old, new))
            code, failed = _run_tests(copy.parent)
            caught = code != 0
            uncaught += not caught
            print(f"{what}: " + (f"caught by {', '.join(failed)}" if caught else "NOT CAUGHT"))
        (copy.parent / STATS).write_text(pristine)
    return 1 if uncaught else 0


if __name__ == "__main__":
    sys.exit(main())
