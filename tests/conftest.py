import numpy as np
import pytest

#: tests that start Ray, or stop every Ray process on the machine (a cluster's `ray stop`): under pytest-xdist
#: they run one after another in one worker, never beside each other
RAY_TESTS = ("tests/agents/sweep/", "tests/agents/design/")
#: the docs pages whose blocks run pps-sweep or pps-design (tests/docs/test_code_blocks.py)
RAY_PAGES = ("[README.md]", "[docs/sweeps.md]", "[docs/design-study.md]")


def pytest_collection_modifyitems(config, items):
    for item in items:
        path = item.nodeid.split("::")[0]
        if path.startswith(RAY_TESTS) or (path.endswith("test_code_blocks.py") and item.nodeid.endswith(RAY_PAGES)):
            item.add_marker(pytest.mark.xdist_group("ray"))


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
