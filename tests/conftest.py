import numpy as np
import pytest

#: the longest tests (a minute or so each, by ``--durations``), started first so that the two pytest-xdist
#: workers of ``make test`` end together; an order only, every test runs whether it is named here or not
LONGEST_FIRST = (
    "tests/agents/design/test_design.py::test_a_study_writes_one_row_per_design_and_its_report",
    "tests/agents/sweep/test_sweep.py::test_embedded_sweep_retries_a_failed_trial_reports_resumes_and_summarises",
    "tests/agents/sweep/test_sweep.py::test_sweep_on_a_two_node_cluster_on_loopback",
    "tests/docs/test_code_blocks.py::test_every_block_of_the_page_runs_as_written[README.md]",
    "tests/docs/test_code_blocks.py::test_every_block_of_the_page_runs_as_written[docs/evaluation.md]",
    "tests/agents/design/test_design.py::test_a_study_that_loses_a_node_finishes_on_the_head_with_every_design_once",
    "tests/docs/test_code_blocks.py::test_every_block_of_the_page_runs_as_written[docs/sweeps.md]",
    "tests/docs/test_code_blocks.py::test_every_block_of_the_page_runs_as_written[docs/training.md]",
    "tests/test_install.py::",
    "tests/docs/test_code_blocks.py::test_every_block_of_the_page_runs_as_written[docs/getting-started.md]",
)


#: the tests that start Ray: under pytest-xdist they run one after another in one worker, never beside each other
#: (each starts trials of its own on both cores, whose vector envs' workers spin while they wait)
RAY_TESTS = ("tests/agents/sweep/", "tests/agents/design/")
#: the docs pages whose blocks run pps-sweep or pps-design (tests/docs/test_code_blocks.py)
RAY_PAGES = ("[docs/sweeps.md]", "[docs/design-study.md]")


def _rank(item: pytest.Item) -> int:
    return next((i for i, prefix in enumerate(LONGEST_FIRST) if item.nodeid.startswith(prefix)), len(LONGEST_FIRST))


def _group(item: pytest.Item) -> str | None:
    path = item.nodeid.split("::")[0]
    if path.startswith(RAY_TESTS) or (path.endswith("test_code_blocks.py") and item.nodeid.endswith(RAY_PAGES)):
        return "ray"
    defs = getattr(item, "_fixtureinfo", None)
    if defs and any(d[-1].scope == "module" for d in defs.name2fixturedefs.values()):
        return path  # a module-scoped fixture is built once per worker: its tests in one worker build it once
    return None


def pytest_collection_modifyitems(config, items):
    """The longest tests first; the Ray tests in one pytest-xdist worker, and the tests that share a
    module-scoped fixture in one (``--dist loadgroup``). A group keeps its collection order and moves as one,
    at the rank of its longest test: a module-scoped fixture is torn down as soon as another module's test
    runs, so its tests stay together."""
    groups = {id(item): _group(item) or item.nodeid for item in items}
    rank: dict[str, int] = {}
    for item in items:
        rank[groups[id(item)]] = min(rank.get(groups[id(item)], len(LONGEST_FIRST)), _rank(item))
    items.sort(key=lambda item: rank[groups[id(item)]])  # stable: within a rank, the collection order
    for item in items:
        group = _group(item)
        if group:
            item.add_marker(pytest.mark.xdist_group(group))


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
