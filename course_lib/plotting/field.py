"""Drawing a potential field over the configuration space: contours or a 3-D surface."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import colors
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from numpy.typing import ArrayLike, NDArray

from .._validate import finite_or_inf_array, number
from ..cspace import CSpace
from ._style import (
    ALPHA_LABEL,
    BETA_LABEL,
    _cmap,
    _flags,
    _need,
    _new_axes,
    _on_grid,
    _style_cspace_axes,
)

__all__ = ["clip_potential", "draw_field"]


def _potential(potential: ArrayLike) -> NDArray[np.float64]:
    """``potential`` as a float array: numbers, ``+inf`` allowed (obstacle cells), no NaN."""
    rule = "potential values: finite numbers, or +inf on obstacle cells"
    z = finite_or_inf_array("potential", potential, rule)
    if z.size == 0:
        raise ValueError(f"potential must be {rule}, not empty (shape {z.shape})")
    return z


def clip_potential(
    potential: ArrayLike, clip: float | None = None, *, percentile: float = 90
) -> tuple[NDArray[np.float64], float]:
    """The potential with ``inf`` and huge values cut to a ceiling, for plotting.

    Near an obstacle the repulsive term grows without bound and occupied cells are ``inf``;
    drawn as they are, they flatten everything else. Values above the ceiling (and every
    non-finite value) are replaced by it.

    Parameters
    ----------
    potential : array_like
        Potential values (any shape).
    clip : float, optional
        The ceiling. By default the ``percentile``-th percentile of the finite values.
    percentile : float
        Used when ``clip`` is None.

    Returns
    -------
    clipped : ndarray
        Same shape, all finite and ``<= ceiling``.
    ceiling : float

    Examples
    --------
    >>> z, top = clip_potential([0.0, 1.0, 2.0, 1e9, np.inf], clip=5.0)
    >>> z.tolist(), top
    ([0.0, 1.0, 2.0, 5.0, 5.0], 5.0)
    """
    z = _potential(potential)
    clip = None if clip is None else number("clip", clip)
    percentile = number("percentile", percentile, low=0.0, high=100.0)
    finite = np.isfinite(z)
    if clip is None:
        ceiling = float(np.percentile(z[finite], percentile)) if finite.any() else 1.0
    else:
        ceiling = float(clip)
    lo = float(z[finite].min()) if finite.any() else 0.0
    if ceiling <= lo:
        ceiling = lo + 1.0
    out = np.where(finite, np.minimum(z, ceiling), ceiling)
    return out, ceiling


def draw_field(
    potential: ArrayLike,
    cspace: CSpace,
    *,
    kind: str = "contour",
    ax: Axes | None = None,
    clip: float | None = None,
    levels: int | Sequence[float] = 20,
    stride: int | None = None,
    colorbar: bool = True,
    cmap: str = "viridis",
    filled: bool = False,
    **style,
) -> list[Artist]:
    """Draw a potential over ``(alpha, beta)`` as contours or as a 3-D surface.

    Parameters
    ----------
    potential : array_like, shape (N, N)
        ``potential[i, j]`` at ``(alphas[i], betas[j])`` (as from ``PotentialField.grid()``);
        occupied cells may be ``inf``.
    cspace : CSpace
        The grid the potential was sampled on (for the angles).
    kind : {"contour", "surface"}
        Contour lines (with a colour bar) or a 3-D surface.
    ax : matplotlib Axes, optional
        Where to draw. For ``"surface"`` it must be a 3-D axes
        (``fig.add_subplot(projection="3d")``); one is made when omitted.
    clip : float, optional
        Ceiling for the plotted values; ``inf`` and anything above become the ceiling, so
        obstacles show as a flat plateau. Default: the 90th percentile of the finite values
        (see :func:`clip_potential`).
    levels : int or sequence of float
        Contour levels (``"contour"`` only).
    stride : int, optional
        Use every ``stride``-th sample in each direction. By default all samples for
        contours and, for the surface, a stride that leaves at most 64 x 64 samples (fast to
        render).
    colorbar : bool
        Add a colour bar labelled "potential" (``"contour"`` only).
    cmap : str
        Colour map.
    filled : bool
        Filled contours instead of lines.
    **style
        Passed to ``contour`` / ``contourf`` / ``plot_surface``.

    Returns
    -------
    list of Artist
        The ``ContourSet`` or the surface, then the colour bar's Axes when one was added.

    Examples
    --------
    >>> from course_lib import CSpace
    >>> cs = CSpace.from_occupancy(np.zeros((36, 36), dtype=bool))
    >>> a, b = np.meshgrid(cs.alphas, cs.betas, indexing="ij")
    >>> bowl = 0.5 * ((a - np.pi) ** 2 + (b - np.pi) ** 2)
    >>> fig = plt.figure()
    >>> artists = draw_field(bowl, cs, ax=fig.add_subplot(1, 2, 1))
    >>> surf = draw_field(bowl, cs, kind="surface", ax=fig.add_subplot(1, 2, 2, projection="3d"))
    >>> surf[0].axes.get_zlabel()
    'potential'
    >>> plt.close(fig)
    """
    if kind not in ("contour", "surface"):
        raise ValueError(f'kind must be "contour" or "surface", got {kind!r}')
    _need("cspace", cspace, CSpace)
    z = _potential(potential)
    _flags(colorbar=colorbar, filled=filled)
    _cmap("cmap", cmap)
    _on_grid("potential", z.shape, cspace)
    z, ceiling = clip_potential(z, clip)
    n = z.shape[0]
    if stride is None:
        s = max(1, int(np.ceil(n / 64))) if kind == "surface" else 1
    else:
        s = int(stride)
        if s < 1:
            raise ValueError(f"stride must be >= 1, got {stride!r}")
    idx = np.r_[0:n:s]
    a_deg = np.degrees(cspace.alphas[idx])
    b_deg = np.degrees(cspace.betas[idx])
    z = z[np.ix_(idx, idx)]
    norm = colors.Normalize(vmin=float(z.min()), vmax=ceiling)
    drawn: list[Artist] = []
    if kind == "surface":
        ax = _new_axes(ax, projection="3d")
        if getattr(ax, "name", "") != "3d":
            raise ValueError('kind="surface" needs a 3-D axes: add_subplot(projection="3d")')
        aa, bb = np.meshgrid(a_deg, b_deg, indexing="ij")
        kw = {"linewidth": 0, "antialiased": False, "rstride": 1, "cstride": 1}
        kw.update(style)
        surf = ax.plot_surface(aa, bb, z, cmap=cmap, norm=norm, **kw)
        ax.set_xlim(0, 360)
        ax.set_ylim(0, 360)
        ax.set_zlim(norm.vmin, ceiling)
        ax.set_xticks([0, 90, 180, 270, 360])
        ax.set_yticks([0, 90, 180, 270, 360])
        ax.set_xlabel(ALPHA_LABEL)
        ax.set_ylabel(BETA_LABEL)
        ax.set_zlabel("potential")
        drawn.append(surf)
        return drawn
    ax = _new_axes(ax)
    if isinstance(levels, (int, np.integer)):
        levels = np.linspace(norm.vmin, ceiling, int(levels))
    draw = ax.contourf if filled else ax.contour
    cs = draw(a_deg, b_deg, z.T, levels=levels, cmap=cmap, norm=norm, **style)
    _style_cspace_axes(ax, cspace)
    ax.set_aspect("equal")
    drawn.append(cs)
    if colorbar:
        sm = plt.cm.ScalarMappable(norm=norm, cmap=cs.cmap)
        cbar = ax.figure.colorbar(sm, ax=ax, label="potential", shrink=0.9)
        drawn.append(cbar.ax)
    return drawn
