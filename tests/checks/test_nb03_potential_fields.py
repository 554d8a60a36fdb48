"""Checks of notebook 03 (course_lib/checks/nb03_potential_fields.py): the model answer's wrong
neighbours of the catalogue, each failing with the hint that names its slip, the soundness
of the check's cases, and the slips of issue 20."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import (
    MODELS,
    assert_catalogue_covers,
    assert_fails_naming_its_slip,
    stub,
)

from course_lib import checks
from course_lib.checks import nb03_potential_fields as nb03
from course_lib.cspace import CSpace
from course_lib.potential import PotentialField


def attractive_away(q, goal, zeta):
    return zeta * (q - goal)


def attractive_half(q, goal, zeta):
    return -0.5 * zeta * (q - goal)


def attractive_no_zeta(q, goal, zeta):
    return goal - q


def attractive_potential(q, goal, zeta):  # the potential, not the force
    return 0.5 * zeta * float(np.sum((q - goal) ** 2))


def attractive_no_return(q, goal, zeta):
    -zeta * (q - goal)


def _rho(q, qk):
    return float(np.linalg.norm(q - qk))


def repulsive_potential_no_cutoff(q, qk, eta, rho0):
    return 0.5 * eta * (1 / _rho(q, qk) - 1 / rho0) ** 2


def repulsive_potential_no_half(q, qk, eta, rho0):
    return 2 * MODELS["repulsive_potential"](q, qk, eta, rho0)


def repulsive_potential_not_squared(q, qk, eta, rho0):
    rho = _rho(q, qk)
    return 0.5 * eta * (1 / rho - 1 / rho0) if rho < rho0 else 0.0


def repulsive_potential_rho_squared(q, qk, eta, rho0):
    rho = _rho(q, qk)
    return 0.5 * eta * (1 / rho**2 - 1 / rho0**2) ** 2 if rho < rho0 else 0.0


def repulsive_potential_no_return(q, qk, eta, rho0):
    MODELS["repulsive_potential"](q, qk, eta, rho0)


def _f_rep(q, qk, eta, rho0, *, half=1.0, towards=False, unit=True, cutoff=True):
    rho = _rho(q, qk)
    if cutoff and rho >= rho0:
        return np.zeros(2)
    d = (qk - q) if towards else (q - qk)
    return half * eta * (1 / rho - 1 / rho0) / rho**2 * (d / rho if unit else d)


def repulsive_force_notes(q, qk, eta, rho0):  # the stray 1/2 of the course notes
    return _f_rep(q, qk, eta, rho0, half=0.5)


def repulsive_force_towards(q, qk, eta, rho0):
    return _f_rep(q, qk, eta, rho0, towards=True)


def repulsive_force_unnormalised(q, qk, eta, rho0):
    return _f_rep(q, qk, eta, rho0, unit=False)


def repulsive_force_no_cutoff(q, qk, eta, rho0):
    return _f_rep(q, qk, eta, rho0, cutoff=False)


def repulsive_force_no_return(q, qk, eta, rho0):
    _f_rep(q, qk, eta, rho0)


FD_FORCE = """
def repulsive_force(q, qk, eta, rho0):
    h = 1e-6 * max(float(np.linalg.norm(q - qk)), 1e-3)
    e = np.eye(2) * h
    u = repulsive_potential  # the student's own, by name
    return -np.array([(u(q + d, qk, eta, rho0) - u(q - d, qk, eta, rho0)) / (2 * h) for d in e])
"""

# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "attractive_force": [
        (attractive_away, "away from the goal"),
        (attractive_half, "Drop the 1/2"),
        (attractive_no_zeta, "Multiply by zeta"),
        (attractive_potential, "force vector"),
        (attractive_no_return, "forget `return`"),
    ],
    "repulsive_potential": [
        (repulsive_potential_no_cutoff, "Beyond rho0"),
        (repulsive_potential_no_half, "factor 1/2"),
        (repulsive_potential_not_squared, "Square the bracket"),
        (repulsive_potential_rho_squared, "not its square"),
        (repulsive_potential_no_return, "forget `return`"),
    ],
    "repulsive_force": [
        (repulsive_force_notes, "stray factor 1/2"),
        (repulsive_force_towards, "towards the obstacle"),
        (repulsive_force_unnormalised, "unit vector"),
        (repulsive_force_no_cutoff, "Beyond rho0"),
        (repulsive_force_no_return, "forget `return`"),
    ],
}
CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    assert_catalogue_covers("03_potential_fields", WRONG)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    assert_fails_naming_its_slip(name, *WRONG[name][k])


def test_repulsive_reference_is_the_library_force_and_minus_the_gradient():
    occ = np.zeros((36, 36), dtype=bool)
    occ[18, 18] = True
    cs = CSpace.from_occupancy(occ)
    qk = cs.q_of(18, 18)
    field = PotentialField(cs, goal=(0.5, 0.5), zeta=0.0, eta=0.7, rho0=0.6)
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = qk + rng.uniform(-0.5, 0.5, size=2)
        assert np.allclose(nb03._f_rep(q, qk, 0.7, 0.6), field.force(q), rtol=1e-9, atol=1e-12)
        assert math.isclose(nb03._u_rep(q, qk, 0.7, 0.6), float(field.potential(q)), rel_tol=1e-9)


def test_a_finite_difference_force_is_graded_with_the_course_potential():
    ns = {"np": np, "repulsive_potential": stub}
    exec(FD_FORCE, ns)
    r = checks.check_repulsive_force(ns["repulsive_force"])
    assert r.passed and "your repulsive_potential is not written yet" in r.message, str(r)
    assert ns["repulsive_potential"] is stub
