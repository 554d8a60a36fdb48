"""The course's named set-ups: one workspace, several arms, start and goal points, gains.

All of them share :data:`WORKSPACE`: the walls ``[0, 100] x [0, 100]``, the arm's base at
:data:`BASE` ``= (50, 10)`` (off the origin, as in the course notes) and one disc obstacle
of radius 8 at ``(40, 60)``, close to the tip's straight line from the start points to the
goal points. Gains and step are shared too: ``zeta = 1``, ``eta = 0.01``,
``rho0 = 0.3`` rad (17.2 deg), ``step = 1`` deg (in radians), on a 2 deg C-space
(180 x 180 samples, quick enough for notebooks and CI); ``aggregate = "max"``.

Measured at those defaults (descent steps; wave-front grid steps with ``wrap=False``):

* ``PATH_1``: ``l1 = l2 = 35``, start ``(20, 70)`` elbow up, goal ``(60, 40)`` elbow up.
  Descent reaches the goal in 122 steps, bending round the disc's image; wave-front 46.
* ``PATH_2``: ``l1 = l2 = 40``, start ``(30, 80)`` up, goal ``(60, 40)`` up. Reached in 125
  steps; wave-front 45.
* ``PATH_3``: ``l1 = l2 = 40``, start ``(30, 80)`` up, goal ``(50, 40)`` up. Reached in 110
  steps; wave-front 44.
* ``LOCAL_MINIMUM``: ``PATH_2`` with the goal elbow *down*. Descent stops with
  ``"local_minimum"`` after 55 steps at ``(141.5, 67.6)`` deg, 3.66 rad from the goal;
  the wave-front reaches it in 112 steps (108 with ``wrap=True``).

``DEFAULT`` is ``PATH_1``, the set-up the notebooks start from. ``LOCAL_MINIMUM`` is
``PATH_2`` with the goal taken elbow-down: the same tip positions, but now the arm must
swing its elbow across, and the straight descent runs into the obstacle's image in the
C-space and stalls there, while the wave-front goes round it (``wrap=False``; 108 steps
with ``wrap=True``).

The tests in ``tests/test_scenarios.py`` re-check these outcomes.

:meth:`Scenario.cspace` and :meth:`Scenario.field` cache what they build (16 C-spaces, 32
fields), within a total of bytes shared with the library's other caches: 512 MiB unless
changed with :func:`set_cache_budget` (``cache_budget()`` reads it); the least recently used
entries go first. Together with one computation at the memory budget (also 512 MiB) and a
notebook's own use, that fits a 2 GB kernel.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ._budget import byte_cached, cache_budget, set_cache_budget
from ._constants import AGGREGATES, ELBOWS
from ._validate import choice, instance, number, pair
from .cspace import CSpace, build_cspace, grid_size
from .descent import gradient_descent
from .geometry import Circle, Workspace
from .kinematics import Arm
from .potential import PotentialField, geometry_nbytes
from .result import PlanResult

__all__ = [
    "Scenario",
    "BASE",
    "WORKSPACE",
    "DEFAULT",
    "PATH_1",
    "PATH_2",
    "PATH_3",
    "LOCAL_MINIMUM",
    "ALL",
    "cache_budget",
    "set_cache_budget",
]

Elbow = Literal["up", "down"]


def _cspace_parts(cs: CSpace) -> dict[int, int]:
    """The memory a cached C-space keeps alive: its arrays and what every field over it
    shares (obstacle points, KD-tree, distances), for the cache budget."""
    own = cs.occupied.nbytes + cs.alphas.nbytes + cs.betas.nbytes
    return {id(cs): own + geometry_nbytes(cs)}


def _field_parts(field: PotentialField) -> dict[int, int]:
    """The memory a cached field keeps alive: its grid, once computed, and its C-space."""
    grid = field._cache.get("grid", ())
    return {id(field): sum(a.nbytes for a in grid), **_cspace_parts(field.cspace)}


# Both caches count their bytes against the cache budget of course_lib._budget (512 MiB by
# default, set_cache_budget), besides their number of entries.
@byte_cached(_cspace_parts, maxsize=16)
def _cspace(arm: Arm, workspace: Workspace, resolution_deg: float) -> CSpace:
    # build_cspace is deterministic and CSpace is read-only, so one copy serves everyone.
    return build_cspace(arm, workspace, resolution_deg)


@byte_cached(_field_parts, maxsize=32)
def _field(
    cspace: CSpace,
    goal: tuple[float, float],
    zeta: float,
    eta: float,
    rho0: float,
    aggregate: str,
) -> PotentialField:
    # keyed by the C-space object itself (identity); a field caches its grid().
    return PotentialField(cspace, goal, zeta, eta, rho0, aggregate=aggregate)


@dataclass(frozen=True)
class Scenario:
    """One set-up of the course: arm, workspace, task, gains and grid.

    Parameters
    ----------
    arm : Arm
    workspace : Workspace
    start, goal : (float, float)
        Tip positions in workspace units.
    start_elbow, goal_elbow : {"up", "down"}
        Which inverse-kinematics branch gives the start and goal configurations.
    zeta, eta : float
        Attractive and repulsive gains of the potential field, ``>= 0``.
    rho0 : float
        Radius of influence of an obstacle point, radians, ``> 0``.
    step : float
        Gradient-descent step, radians, ``> 0``.
    resolution_deg : float
        C-space grid spacing in degrees.
    aggregate : {"max", "sum"}
        How the field combines the repulsive terms (default ``"max"``).

    Examples
    --------
    >>> from course_lib.scenarios import PATH_1
    >>> np.degrees(PATH_1.start_q()).round(1).tolist()
    [133.2, 33.2]
    >>> PATH_1.cspace().occupied.shape
    (180, 180)
    >>> PATH_1.descend().status
    'reached'
    >>> PATH_1.with_(goal_elbow="down").goal_elbow
    'down'
    """

    arm: Arm
    workspace: Workspace
    start: tuple[float, float]
    goal: tuple[float, float]
    start_elbow: Elbow = "up"
    goal_elbow: Elbow = "up"
    zeta: float = 1.0
    eta: float = 0.01
    rho0: float = 0.3
    step: float = math.radians(1.0)
    resolution_deg: float = 2.0
    aggregate: Literal["max", "sum"] = "max"

    def __post_init__(self) -> None:
        instance("arm", self.arm, Arm)
        instance("workspace", self.workspace, Workspace)
        point = "a workspace point (x, y) of finite numbers"
        object.__setattr__(self, "start", pair("start", self.start, point))
        object.__setattr__(self, "goal", pair("goal", self.goal, point))
        for name in ("start_elbow", "goal_elbow"):
            choice(name, getattr(self, name), ELBOWS)
        for name, positive in (("zeta", False), ("eta", False), ("rho0", True), ("step", True)):
            value = number(name, getattr(self, name), low=0, strict=positive)
            object.__setattr__(self, name, value)
        grid_size(self.resolution_deg)  # raises for a bad resolution
        object.__setattr__(self, "resolution_deg", float(self.resolution_deg))
        choice("aggregate", self.aggregate, AGGREGATES)

    def start_q(self) -> NDArray[np.float64]:
        """The start configuration ``(alpha, beta)``, radians, shape ``(2,)``.

        Raises :class:`~course_lib.kinematics.UnreachableError` if the arm cannot reach it.
        """
        return np.array(self.arm.inverse(*self.start, elbow=self.start_elbow), dtype=float)

    def goal_q(self) -> NDArray[np.float64]:
        """The goal configuration ``(alpha, beta)``, radians, shape ``(2,)``."""
        return np.array(self.arm.inverse(*self.goal, elbow=self.goal_elbow), dtype=float)

    def cspace(self) -> CSpace:
        """The C-space of ``arm`` in ``workspace`` at ``resolution_deg`` (cached, shared)."""
        return _cspace(self.arm, self.workspace, self.resolution_deg)

    def field(self, cspace: CSpace | None = None) -> PotentialField:
        """The potential field towards :meth:`goal_q` with this scenario's gains.

        Parameters
        ----------
        cspace : CSpace, optional
            Default :meth:`cspace`. Fields are cached per C-space object, so repeated calls
            return the same field and its :meth:`PotentialField.grid` is computed once.
            A C-space given here must be this scenario's: the same arm, workspace and grid.

        Raises
        ------
        TypeError
            For a ``cspace`` that is not a :class:`CSpace`.
        ValueError
            For a C-space of another arm, workspace or resolution.

        Examples
        --------
        >>> from course_lib.scenarios import PATH_1, PATH_2
        >>> PATH_1.field().rho0
        0.3
        >>> PATH_1.field(PATH_2.cspace())  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: cspace is not this scenario's C-space: its arm is Arm(l1=40.0, ...
        """
        cs = self.cspace() if cspace is None else self._own(cspace)
        g = self.goal_q()
        return _field(
            cs, (float(g[0]), float(g[1])), self.zeta, self.eta, self.rho0, self.aggregate
        )

    def _own(self, cspace: Any) -> CSpace:
        """``cspace`` if it is this scenario's C-space (arm, workspace, grid), else raise."""
        instance("cspace", cspace, CSpace)
        n = grid_size(self.resolution_deg)
        for what, theirs, ours in (
            ("arm", cspace.arm, self.arm),
            ("workspace", cspace.workspace, self.workspace),
            ("grid", f"{cspace.n} x {cspace.n}", f"{n} x {n}"),
        ):
            if theirs != ours:
                raise ValueError(
                    f"cspace is not this scenario's C-space: its {what} is {theirs!r}, this "
                    f"scenario's is {ours!r}; use scenario.cspace() (or scenario.with_(...) "
                    "for another set-up)"
                )
        return cspace

    def descend(self, cspace: CSpace | None = None, **kwargs: Any) -> PlanResult:
        """:func:`~course_lib.descent.gradient_descent` from :meth:`start_q` with ``step``.

        Keyword arguments (``max_iters``, ``tol``, ...) go to ``gradient_descent``.
        """
        return gradient_descent(self.field(cspace), self.start_q(), self.step, **kwargs)

    def with_(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (:func:`dataclasses.replace`).

        Examples
        --------
        >>> from course_lib.scenarios import DEFAULT
        >>> DEFAULT.with_(resolution_deg=5).cspace().occupied.shape
        (72, 72)
        """
        return dataclasses.replace(self, **changes)


#: The arm's base, workspace units; shared by every set-up.
BASE: tuple[float, float] = (50.0, 10.0)

#: The one workspace of the course: walls [0, 100]^2 and a disc of radius 8 at (40, 60).
WORKSPACE = Workspace(bounds=(0.0, 100.0, 0.0, 100.0), obstacles=(Circle((40.0, 60.0), 8.0),))

PATH_1 = Scenario(Arm(35, 35, base=BASE), WORKSPACE, start=(20, 70), goal=(60, 40))
PATH_2 = Scenario(Arm(40, 40, base=BASE), WORKSPACE, start=(30, 80), goal=(60, 40))
PATH_3 = Scenario(Arm(40, 40, base=BASE), WORKSPACE, start=(30, 80), goal=(50, 40))
LOCAL_MINIMUM = PATH_2.with_(goal_elbow="down")
DEFAULT = PATH_1

#: Every named set-up by name.
ALL: dict[str, Scenario] = {
    "DEFAULT": DEFAULT,
    "PATH_1": PATH_1,
    "PATH_2": PATH_2,
    "PATH_3": PATH_3,
    "LOCAL_MINIMUM": LOCAL_MINIMUM,
}
