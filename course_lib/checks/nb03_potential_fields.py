"""Checks of notebook 03, potential fields."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._constants import TWO_PI
from .common import _apart, _frozen, _graded_alone, _inputs_kept, as_number, check, run
from .harness import (
    Fail,
    as_point,
    call,
    close,
    need_function,
    num,
    vec,
)


def _u_rep(q: NDArray, qk: NDArray, eta: float, rho0: float) -> float:
    rho = float(np.hypot(*(q - qk)))
    return 0.5 * eta * (1.0 / rho - 1.0 / rho0) ** 2 if rho < rho0 else 0.0


def _f_rep(q: NDArray, qk: NDArray, eta: float, rho0: float) -> NDArray:
    d = q - qk
    rho = float(np.hypot(*d))
    if rho >= rho0:
        return np.zeros(2)
    return eta * (1.0 / rho - 1.0 / rho0) / rho**2 * d / rho


def _repulsive_where(q: NDArray, qk: NDArray, rho: float, eta: float, rho0: float) -> str:
    return f"for q = {vec(q)}, qk = {vec(qk)} (rho = {num(rho)}), eta = {eta:g}, rho0 = {rho0:g}"


def _minus_numeric_gradient(u: Callable[[NDArray], float], q: NDArray, h: float) -> NDArray:
    e = np.eye(2) * h
    return -np.array([(u(q + e[k]) - u(q - e[k])) / (2 * h) for k in range(2)])


def _attractive_cases() -> list[tuple[NDArray, NDArray, float]]:
    cases = [(np.array([1.0, 1.0]), np.array([0.0, 0.0]), 1.0)]
    rng = np.random.default_rng(301)
    for _ in range(20):
        q, goal = rng.uniform(0, TWO_PI, size=(2, 2)).round(4)
        cases.append((q, goal, round(float(rng.uniform(0.1, 5)), 3)))
    return cases


@check("attractive_force")
@_inputs_kept
def check_attractive_force(attractive_force: Callable[..., Any]) -> str:
    """Check ``attractive_force(q, goal, zeta) -> array (2,)``: ``-zeta * (q - goal)``.

    That is minus the gradient of ``0.5 * zeta * |q - goal|^2``; ``q``, ``goal`` are arrays
    of shape (2,), radians.

    Parameters
    ----------
    attractive_force : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def attractive_force(q, goal, zeta):
    ...     return zeta * (q - goal)
    >>> r = check_attractive_force(attractive_force)
    >>> r.state, "away from the goal" in r.message
    ('failed', True)
    """
    need_function(attractive_force, "attractive_force")
    cases = _attractive_cases()
    for q, goal, zeta in cases:
        where = f"for q = {vec(q)}, goal = {vec(goal)}, zeta = {zeta:g}"
        value = call(attractive_force, "attractive_force", where, _frozen(q), _frozen(goal), zeta)
        got = as_point(value, "attractive_force", where, "a force vector of shape (2,)")
        expected = -zeta * (q - goal)
        if close(got, expected):
            continue
        hint = ""
        if close(got, -expected):
            hint = " Your force points away from the goal: the force is minus the gradient."
        elif close(got, 0.5 * expected):
            hint = " Drop the 1/2: the gradient of 0.5 * zeta * |q - goal|^2 is zeta * (q - goal)."
        elif close(got, expected / zeta):
            hint = " Multiply by zeta."
        raise Fail(
            f"{where} your attractive_force returned {vec(got)}; expected -zeta * (q - goal) "
            f"= {vec(expected)}." + hint
        )
    return f"your attractive_force is -zeta * (q - goal) at all {len(cases)} test points."


def _repulsive_cases() -> list[tuple[NDArray, NDArray, float, float]]:
    cases = [
        (np.array([1.0, 1.0]), np.array([1.0, 1.25]), 1.0, 1.0),  # rho = 0.25: inside
        (np.array([1.0, 1.0]), np.array([1.0, 3.0]), 1.0, 1.0),  # rho = 2: beyond rho0
    ]
    rng = np.random.default_rng(302)
    for k in range(24):
        rho0 = round(float(rng.uniform(0.2, 1.0)), 3)
        eta = round(float(rng.uniform(0.01, 2.0)), 3)
        rho = rho0 * (rng.uniform(0.1, 0.9) if k % 3 else rng.uniform(1.1, 3.0))
        t = rng.uniform(0, TWO_PI)
        qk = rng.uniform(0, TWO_PI, size=2).round(4)
        q = qk + rho * np.array([math.cos(t), math.sin(t)])
        cases.append((q, qk, eta, rho0))
    return cases


@check("repulsive_potential")
@_inputs_kept
def check_repulsive_potential(repulsive_potential: Callable[..., Any]) -> str:
    """Check ``repulsive_potential(q, qk, eta, rho0) -> float`` of one obstacle point.

    ``0.5 * eta * (1/rho - 1/rho0)^2`` for ``rho = |q - qk| < rho0``, else 0.

    Parameters
    ----------
    repulsive_potential : callable
        The student's function; ``q``, ``qk`` are arrays of shape (2,).

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def repulsive_potential(q, qk, eta, rho0):
    ...     rho = np.linalg.norm(q - qk)
    ...     return 0.5 * eta * (1 / rho - 1 / rho0) ** 2  # no cut-off
    >>> r = check_repulsive_potential(repulsive_potential)
    >>> r.state, "Beyond rho0" in r.message
    ('failed', True)
    """
    need_function(repulsive_potential, "repulsive_potential")
    cases = _repulsive_cases()
    for q, qk, eta, rho0 in cases:
        rho = float(np.hypot(*(q - qk)))
        where = _repulsive_where(q, qk, rho, eta, rho0)
        value = call(
            repulsive_potential, "repulsive_potential", where, _frozen(q), _frozen(qk), eta, rho0
        )
        got = as_number(value, "repulsive_potential", where)
        expected = _u_rep(q, qk, eta, rho0)
        if close(got, expected):
            continue
        hint = ""
        inner = 0.5 * eta * (1 / rho - 1 / rho0) ** 2
        if rho >= rho0:
            hint = " Beyond rho0 the point does not repel: the potential is 0 there."
        elif close(got, 2 * expected):
            hint = " You left out the factor 1/2."
        elif close(got, 0.5 * eta * (1 / rho - 1 / rho0)):
            hint = " Square the bracket (1/rho - 1/rho0)."
        elif close(got, 0.5 * eta * (1 / rho**2 - 1 / rho0**2) ** 2):
            hint = " rho is the distance |q - qk| itself, not its square."
        said, want = _apart(got, expected)
        raise Fail(
            f"{where} your repulsive_potential returned {said}; expected {want}"
            + (" (rho < rho0, so 0.5 * eta * (1/rho - 1/rho0)^2)." if inner and rho < rho0 else ".")
            + hint
        )
    return (
        f"your repulsive_potential is right at all {len(cases)} test points, inside and "
        "beyond rho0."
    )


@check("repulsive_force")
@_inputs_kept
def check_repulsive_force(repulsive_force: Callable[..., Any]) -> str:
    """Check ``repulsive_force(q, qk, eta, rho0) -> array (2,)``, minus the gradient.

    The force must equal minus the central-difference gradient of
    ``0.5 * eta * (1/rho - 1/rho0)^2`` and the exact formula
    ``eta * (1/rho - 1/rho0) * (1/rho^2) * (q - qk) / rho`` for ``rho < rho0`` (0 beyond),
    which has no factor 1/2 (the notes' force formula does, by mistake).

    Parameters
    ----------
    repulsive_force : callable
        The student's function; ``q``, ``qk`` are arrays of shape (2,). Where it calls
        ``repulsive_potential`` (a finite-difference answer), the course's is lent in place
        of the student's own.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def repulsive_force(q, qk, eta, rho0):
    ...     rho = np.linalg.norm(q - qk)
    ...     if rho >= rho0:
    ...         return np.zeros(2)
    ...     return 0.5 * eta * (1 / rho - 1 / rho0) / rho**2 * (q - qk) / rho  # as in the notes
    >>> r = check_repulsive_force(repulsive_force)
    >>> r.state, "1/2" in r.message
    ('failed', True)
    """
    need_function(repulsive_force, "repulsive_force")
    return _graded_alone(
        repulsive_force,
        lambda: _repulsive_force(repulsive_force),
        {"repulsive_potential": check_repulsive_potential},
    )


def _reference_potential(q: NDArray, qk: NDArray, eta: float, rho0: float) -> float:
    return _u_rep(np.asarray(q, dtype=float), np.asarray(qk, dtype=float), eta, rho0)


def _repulsive_force(repulsive_force: Callable[..., Any]) -> str:
    cases = _repulsive_cases()
    for q, qk, eta, rho0 in cases:
        d = q - qk
        rho = float(np.hypot(*d))
        where = _repulsive_where(q, qk, rho, eta, rho0)
        value = run(
            repulsive_force,
            "repulsive_force",
            where,
            _frozen(q),
            _frozen(qk),
            eta,
            rho0,
            helpers={"repulsive_potential": _reference_potential},
        )
        got = as_point(value, "repulsive_force", where, "a force vector of shape (2,)")
        expected = _f_rep(q, qk, eta, rho0)
        numeric = _minus_numeric_gradient(
            functools.partial(_u_rep, qk=qk, eta=eta, rho0=rho0), q, 1e-6 * rho
        )
        scale = float(np.hypot(*expected))
        by_fd = bool(np.allclose(got, numeric, rtol=1e-4, atol=1e-6 * max(scale, 1e-3)))
        if close(got, expected) and by_fd:
            continue
        hint = ""
        if rho >= rho0:
            hint = " Beyond rho0 the point does not repel: the force is 0 there."
        elif close(got, 0.5 * expected):
            hint = (
                " Yours is exactly half: that is the stray factor 1/2 in the notes' force "
                "formula. Differentiate the potential yourself: the 2 that comes down from "
                "the square cancels the potential's own 1/2."
            )
        elif close(got, -expected):
            hint = " Yours points towards the obstacle point; it must push away, along q - qk."
        elif close(got, expected * rho):
            hint = " grad rho = (q - qk) / rho is a unit vector: divide q - qk by rho."
        raise Fail(
            f"{where} your repulsive_force returned {vec(got)}; minus the gradient of the "
            f"potential is {vec(expected)}." + hint
        )
    return (
        f"your repulsive_force equals minus the gradient of the potential (formula and finite "
        f"differences) at all {len(cases)} test points."
    )
