"""Shared fixtures of the check tests: the notebooks' model answers, read once.

The exercise list comes from ``checks.EXERCISES`` and the answers from the instructor
notebooks (``tools.mutation.load_models`` runs each notebook's answer cells and the set-up
they rely on), so no test module keeps a list of its own.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
for path in (ROOT, ROOT / "tests"):  # tools.mutation, and the slow oracles of tests/
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))

from tools.mutation import load_models  # noqa: E402


@pytest.fixture(scope="session")
def models() -> dict:
    """Each exercise's model answer, compiled from its notebook: ``name -> function``."""
    return {name: model.compile() for name, model in load_models().items()}


@pytest.fixture(scope="session")
def model_sources() -> dict:
    """Each exercise's model, as :class:`tools.mutation.Model` (source and namespace)."""
    return load_models()
