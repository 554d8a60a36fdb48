"""What the check tests share (not a test module): the model answers read from the
notebooks, the stub, small assertions, and the wrong answers that several test modules hand
to the checks. Fixtures of the same are in conftest.py."""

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
from course_lib.cspace import collides  # noqa: E402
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


# ---------------------------------------------------------------------------------------
# Wrong answers that more than one test module hands to the checks
# ---------------------------------------------------------------------------------------


def rows(x, y):
    return np.stack([x, y], axis=-1)


def forward_with(arm, alpha, beta, *, sign=-1, base=True, l2x=None, l2y=None, conv=None):
    if conv:
        alpha, beta = conv(alpha), conv(beta)
    xb, yb = arm.base if base else (0.0, 0.0)
    l2x = arm.l2 if l2x is None else l2x
    l2y = arm.l2 if l2y is None else l2y
    ex, ey = xb + arm.l1 * np.cos(alpha), yb + arm.l1 * np.sin(alpha)
    ab = alpha + sign * beta
    return rows(ex, ey), rows(ex + l2x * np.cos(ab), ey + l2y * np.sin(ab))


def forward_plus(arm, alpha, beta):
    return forward_with(arm, alpha, beta, sign=1)


def ik_elbow_down(arm, x, y):
    dx, dy = x - arm.base[0], y - arm.base[1]
    c = (dx * dx + dy * dy - arm.l1**2 - arm.l2**2) / (2 * arm.l1 * arm.l2)
    beta = -math.acos(min(1.0, max(-1.0, c)))
    return math.atan2(dy, dx) + math.atan2(arm.l2 * math.sin(beta), arm.l1 + arm.l2 * c), beta


def links(arm, alpha, beta):
    elbow, tip = arm.forward(alpha, beta)
    return np.array(arm.base, dtype=float), elbow, tip


def arm_collides_link1(arm, workspace, alpha, beta):
    base, elbow, _ = links(arm, alpha, beta)
    return bool(workspace.segment_collides(base, elbow))


def arm_collides_link2(arm, workspace, alpha, beta):
    _, elbow, tip = links(arm, alpha, beta)
    return bool(workspace.segment_collides(elbow, tip))


def arm_collides_library(arm, workspace, alpha, beta):
    return bool(collides(arm, workspace, alpha, beta))


def grid_of(arm, workspace, resolution_deg, test, n_extra=0):
    n = round(360 / resolution_deg) + n_extra
    ang = np.radians(np.arange(n) * resolution_deg)
    return np.array([[test(arm, workspace, a, b) for b in ang] for a in ang])


def coarse_cspace_link2(arm, workspace, resolution_deg):
    return grid_of(arm, workspace, resolution_deg, arm_collides_link2)


def descent_step_raw(q, force, step):
    return q + step * force
