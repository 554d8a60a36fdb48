"""Shared fixtures of the check tests: the notebooks' model answers, read once.

The exercise list comes from ``checks.EXERCISES`` and the answers from the instructor
notebooks (``helpers``, through ``tools.mutation.load_models``, which runs each notebook's
answer cells and the set-up they rely on), so no test module keeps a list of its own.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import helpers  # noqa: E402


@pytest.fixture(scope="session")
def models() -> dict:
    """Each exercise's model answer, compiled from its notebook: ``name -> function``."""
    return helpers.MODELS


@pytest.fixture(scope="session")
def model_sources() -> dict:
    """Each exercise's model, as :class:`tools.mutation.Model` (source and namespace)."""
    return helpers.LOADED
