"""Files shipped inside the package (the YAML configs and the pretrained policy), found through
``importlib.resources`` so that they are there after a plain ``pip install .`` as in the repository."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

__all__ = ["package_path"]


def package_path(*parts: str) -> Path:
    """The path of ``parts`` inside this package, e.g. ``package_path("configs", "ppo_insert.yaml")``.

    ``configs/`` is the repository's ``configs/`` folder (``agents/configs`` links to it; the wheel
    copies it in); ``pretrained/`` holds the shipped policy.
    """
    resource = files(__package__ or "pps_agents").joinpath(*parts)
    if not isinstance(resource, Path):  # pip installs wheels unzipped; a zipped import has no real paths
        raise RuntimeError(f"{__package__} must be installed as files on disk to read {'/'.join(parts)}")
    return resource
