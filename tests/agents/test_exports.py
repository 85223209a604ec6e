"""Every name ``pps_agents`` exports lazily is there, and is the object of the module that defines it."""

import importlib

import pps_agents
import pytest


@pytest.mark.parametrize("name", pps_agents.__all__)
def test_each_exported_name_is_the_defining_modules_object(name):
    module = importlib.import_module(pps_agents._EXPORTS[name])
    assert getattr(pps_agents, name) is getattr(module, name)
    assert name in module.__all__
