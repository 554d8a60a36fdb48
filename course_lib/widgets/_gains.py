"""The potential field's gain controls, shared by the field explorer (notebook 03) and the
descent explorer (notebook 04): the sliders of ``zeta``, ``eta`` and ``rho0`` made from a
scenario, and their values read back as :meth:`~course_lib.scenarios.Scenario.with_`
takes them."""

from __future__ import annotations

import ipywidgets as W
import numpy as np

from .. import scenarios
from ._base import Explorer, Problem, _slider

__all__ = ["gain_controls", "gain_slider", "gains"]


def gain_slider(name: str, value: float, *, fmt: str = ".3g") -> W.FloatSlider:
    """A slider for a gain-like value: from 0 to four times ``value`` (0 to 1 for a value
    of 0) in 200 steps, starting at ``value``.

    Examples
    --------
    >>> s = gain_slider("zeta", 0.5)
    >>> s.min, s.max, s.step, s.value
    (0.0, 2.0, 0.01, 0.5)
    """
    top = 4.0 * value if value > 0 else 1.0
    return _slider(name, value, 0.0, top, top / 200, fmt=fmt)


def gain_controls(scenario: scenarios.Scenario) -> dict[str, W.FloatSlider]:
    """The sliders ``zeta``, ``eta`` and ``rho0_deg`` (degrees), at the scenario's values.

    Examples
    --------
    >>> from course_lib import scenarios
    >>> c = gain_controls(scenarios.DEFAULT)
    >>> list(c), c["zeta"].value == scenarios.DEFAULT.zeta
    (['zeta', 'eta', 'rho0_deg'], True)
    """
    return {
        "zeta": gain_slider("zeta", scenario.zeta),
        "eta": gain_slider("eta", scenario.eta),
        "rho0_deg": gain_slider("rho0 (deg)", float(np.degrees(scenario.rho0)), fmt=".1f"),
    }


def gains(explorer: Explorer) -> dict[str, float]:
    """The gains the explorer's :func:`gain_controls` are set to, as ``Scenario.with_``
    takes them (``rho0`` in radians); a :class:`Problem` when ``rho0`` is not positive.

    Examples
    --------
    >>> from course_lib.widgets import field_explorer
    >>> w = field_explorer()
    >>> w.set_values(zeta=1.5, eta=0.02, rho0_deg=45.0)
    >>> g = gains(w)
    >>> g["zeta"], g["eta"], round(g["rho0"], 6)
    (1.5, 0.02, 0.785398)
    >>> w.set_values(rho0_deg=0.0)
    >>> gains(w)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    course_lib.widgets._base.Problem: rho0 must be positive: it is the distance within ...
    """
    rho0_deg = explorer.value("rho0_deg")
    if not rho0_deg > 0:
        raise Problem("rho0 must be positive: it is the distance within which obstacles repel.")
    return {
        "zeta": explorer.value("zeta"),
        "eta": explorer.value("eta"),
        "rho0": float(np.radians(rho0_deg)),
    }
