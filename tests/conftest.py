"""Shared fixtures: the repository root and the default configuration."""

from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture()
def config() -> dict:
    """A fresh copy of config/config.yaml (tests may modify it)."""
    with open(REPO / "config" / "config.yaml") as fh:
        return yaml.safe_load(fh)
