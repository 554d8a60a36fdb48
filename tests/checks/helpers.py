"""What the check tests share (not a test module): the model answers read from the
notebooks, the stub, and small assertions. Fixtures of the same are in conftest.py."""

from __future__ import annotations

import math
import re
import sys
from collections import deque
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = ROOT / "notebooks"
for path in (ROOT, ROOT / "tests"):  # tools.mutation, and the slow oracles of tests/
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))

from course_lib import checks, scenarios  # noqa: E402
from course_lib.wavefront import wavefront_path  # noqa: E402
from tools.mutation import load_models  # noqa: E402

#: Each exercise's model, as tools.mutation.Model (source and the namespace it runs in).
LOADED = load_models(NOTEBOOKS)
#: Each exercise's model answer cell, as its notebook has it.
SOURCES: dict[str, str] = {name: m.source for name, m in LOADED.items()}
#: Each exercise's model answer, run as the notebook runs it.
MODELS: dict[str, object] = {name: m.compile() for name, m in LOADED.items()}
#: Every exercise, in course order.
ALL = [n for ex in checks.EXERCISES.values() for n in ex]


def namespace() -> dict:
    """What the notebooks' import cells give an answer cell."""
    return {
        "math": math,
        "np": np,
        "deque": deque,
        "scenarios": scenarios,
        "wavefront_path": wavefront_path,
        "checks": checks,
    }


def stub(*args, **kwargs):
    # YOUR CODE HERE
    raise NotImplementedError()


def check_of(name):
    return getattr(checks, f"check_{name}")


def assert_message_is_plain(result) -> None:
    text = result.message
    assert "Traceback" not in text and 'File "' not in text
    assert not re.search(r"0x[0-9a-f]{6,}", text), text
    assert len(text) < 800, text


def assert_catalogue_covers(notebook: str, wrong: dict) -> None:
    """The notebook's catalogue has every exercise, each with five distinct wrong answers."""
    from course_lib.checks import EXERCISES

    assert sorted(wrong) == sorted(EXERCISES[notebook])
    for name, wrongs in wrong.items():
        assert len({fn for fn, _ in wrongs}) == len(wrongs) >= 5, name


def assert_fails_naming_its_slip(name: str, wrong, words: str) -> None:
    """``check_<name>`` refuses ``wrong`` with a plain hint that contains ``words``."""
    result = check_of(name)(wrong)
    assert result.state == "failed", f"{wrong.__name__}: {result}"
    assert words in result.message, f"{wrong.__name__}: {result.message}"
    assert "check itself failed" not in result.message, result.message
    assert "bug in course_lib" not in result.message, f"{wrong.__name__}: {result}"
    assert_message_is_plain(result)
