"""The explorers' compositor: one Agg figure drawn from cached pictures, and its encoding.

A full ``canvas.draw()`` of an explorer's figure (axes, ticks, labels, a colour bar) takes
tens of milliseconds; most changes move a line or swap an image. :class:`Compositor` keeps
three tiers and redraws only from the first one that changed:

1. the **frame**: everything not marked, drawn by ``canvas.draw()`` once (and again after
   ``invalidate(frame=True)``: new limits, ticks, titles); the layout is then fixed;
2. the **layers** (:meth:`Compositor.layer`: an image, contours, a surface), drawn over the
   frame after :meth:`Compositor.invalidate`; an opaque nearest-neighbour image is painted
   straight into the canvas through a pixel map matplotlib itself drew (same pixels);
3. the **animated** artists (:meth:`Compositor.animate`: lines, markers), drawn over the
   cached layers on every :meth:`Compositor.draw`.

The picture travels to the page as JPEG (:data:`IMAGE_FORMAT`); :meth:`Compositor.png`
gives the same pixels losslessly, for tests and for saving.
"""

from __future__ import annotations

import io

import numpy as np
import PIL.Image
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backend_bases import RendererBase
from matplotlib.figure import Figure
from matplotlib.image import AxesImage
from matplotlib.layout_engine import PlaceHolderLayoutEngine

from ._memo import memo

__all__ = ["IMAGE_FORMAT", "JPEG_QUALITY", "Compositor"]

#: How the figure travels to the page: JPEG at this quality without chroma subsampling
#: encodes in about a tenth of the time of a PNG of the same figure (PNG's adaptive row
#: filters are the slow part) at about the same size, and keeps thin coloured lines sharp.
IMAGE_FORMAT = "jpeg"
JPEG_QUALITY = 92

# at most this many pixel maps are kept (one per image, extent and axes position)
_MAX_IMAGE_MAPS = 8


class Compositor:
    """Draws ``fig`` on its Agg canvas from a cached frame, cached layers and animated
    artists, and encodes the result.

    Parameters
    ----------
    fig : Figure
        A figure with an Agg canvas (``FigureCanvasAgg(fig)``); drawn in place, never
        replaced.

    Attributes
    ----------
    fig : Figure
    dynamic : list of Artist
        The animated artists, in drawing order.
    layers : list of Artist
        The layer artists, in drawing order.

    Examples
    --------
    >>> from matplotlib.backends.backend_agg import FigureCanvasAgg
    >>> fig = Figure(figsize=(2, 2), dpi=50)
    >>> canvas = FigureCanvasAgg(fig)
    >>> ax = fig.add_subplot()
    >>> (line,) = ax.plot([0, 1], [0, 1])
    >>> c = Compositor(fig)
    >>> c.animate(line)
    >>> c.draw()
    >>> line.set_ydata([1, 0])  # only the line moved: drawn over the cached picture
    >>> c.draw()
    >>> c.png()[:4]
    b'\\x89PNG'
    """

    def __init__(self, fig: Figure) -> None:
        self.fig = fig
        self.dynamic: list[Artist] = []
        self.layers: list[Artist] = []
        self._frame = None
        self._layer_cache = None
        self._image_maps: dict[tuple, tuple | None] = {}

    # ------------------------------------------------------------ what is drawn when
    def animate(self, *artists: Artist, under: bool = False) -> None:
        """Mark artists that change on (almost) every update (lines, markers): they are
        drawn over a cached picture of the rest, so a change that moves only them is cheap.
        They are drawn in the order given, after those marked before (``under=True``:
        before them)."""
        for a in artists:
            a.set_animated(True)
        if under:
            self.dynamic[:0] = artists
        else:
            self.dynamic.extend(artists)

    def layer(self, *artists: Artist) -> None:
        """Mark artists that change now and then (an image, contours, a surface, a colour
        bar's axes): after :meth:`invalidate` they are drawn again over the cached frame
        (axes, ticks, labels), the slow part of a full draw."""
        for a in artists:
            _set_animated(a)
            self.layers.append(a)

    def forget(self, *artists: Artist) -> None:
        """Stop tracking artists given to :meth:`animate` or :meth:`layer` (before removing
        them from the figure)."""
        for a in artists:
            for group in (self.dynamic, self.layers):
                if a in group:
                    group.remove(a)

    def invalidate(self, *, frame: bool = False) -> None:
        """Say that a layer changed (or, with ``frame=True``, anything else: axis limits,
        ticks, titles): the next :meth:`draw` draws the layers (or everything) again."""
        self._layer_cache = None
        if frame:
            self._frame = None

    def lay_out(self) -> None:
        """Lay the figure out now (constrained layout), then fix the positions.

        Called before the first update by explorers whose tick labels change later: they
        first set their widest plausible values (a colour bar's range, say), so the layout
        leaves room for them, and no later change runs a layout pass."""
        engine = self.fig.get_layout_engine()
        if engine is not None and not isinstance(engine, PlaceHolderLayoutEngine):
            self.fig.canvas.draw()
            self.fig.set_layout_engine("none")
        self.invalidate(frame=True)

    # ------------------------------------------------------------ drawing
    def draw(self) -> None:
        """Redraw the figure on its Agg canvas, from the caches where they are still valid:
        frame (everything not animated), then layers, then the animated artists."""
        canvas = self.fig.canvas
        if self._frame is None:
            canvas.draw()  # everything but the layers and the animated artists
            engine = self.fig.get_layout_engine()
            if engine is not None and not isinstance(engine, PlaceHolderLayoutEngine):
                # lay out once, then keep the positions: a layout pass per change is slow
                self.fig.set_layout_engine("none")
            self._frame = canvas.copy_from_bbox(self.fig.bbox)
            self._layer_cache = None
            self._image_maps.clear()
        # one renderer for every artist (fig.draw_artist asks the canvas for it each time,
        # which checks the figure's size: about 35 us a call)
        renderer = canvas.get_renderer()
        if self._layer_cache is None:
            canvas.restore_region(self._frame)
            if self.layers:
                axes = []
                for a in self.layers:
                    if not (isinstance(a, AxesImage) and a.get_visible() and self.paint(a)):
                        _draw_layer(renderer, a)
                    ax = getattr(a, "axes", None)
                    if not isinstance(a, Axes) and ax is not None and ax not in axes:
                        axes.append(ax)
                for ax in axes:  # the frame's spines go over an image that reaches them
                    if ax.name == "3d":
                        continue
                    for spine in ax.spines.values():
                        spine.draw(renderer)
            self._layer_cache = canvas.copy_from_bbox(self.fig.bbox)
        else:
            canvas.restore_region(self._layer_cache)
        for a in self.dynamic:
            if a.get_visible():
                a.draw(renderer)

    def paint(self, image: AxesImage) -> bool:
        """Draw an opaque RGBA image layer with nearest-neighbour sampling straight into the
        canvas: each pixel takes its cell's colour through a map that matplotlib itself made
        (see :meth:`pixel_map`), so the pixels are matplotlib's, without its resampling
        and colour handling on every change. False, drawing nothing, for any other image."""
        data = image.get_array()
        if np.ma.isMaskedArray(data):  # matplotlib keeps even an RGBA array as one
            data = None if np.ma.getmask(data).any() else np.ma.getdata(data)
        if (
            image.get_interpolation() != "nearest"
            or image.get_alpha() is not None
            or not isinstance(data, np.ndarray)
            or data.dtype != np.uint8
            or data.ndim != 3
            or data.shape[2] != 4
            or not (data[..., 3] == 255).all()
        ):
            return False
        ax = image.axes
        key = (
            id(image), data.shape, tuple(image.get_extent()), image.origin,
            ax.bbox.bounds, ax.get_xlim(), ax.get_ylim(),
        )  # fmt: skip
        found = memo(self._image_maps, key, lambda: self.pixel_map(image, data), _MAX_IMAGE_MAPS)
        if found is None:
            return False
        (y0, y1, x0, x1), cells = found
        buf = np.asarray(self.fig.canvas.buffer_rgba())
        # one 4-byte word a pixel: a tenth of the time of gathering rows of four bytes
        words = np.ascontiguousarray(data).view(np.uint32).reshape(-1)
        buf.view(np.uint32)[y0:y1, x0:x1, 0] = words[cells]
        return True

    @property
    def image_maps(self) -> list[tuple | None]:
        """The pixel maps made so far for the current frame (None: left to matplotlib)."""
        return list(self._image_maps.values())

    def pixel_map(self, image: AxesImage, data: np.ndarray) -> tuple | None:
        """Which cell of ``data`` each canvas pixel shows: matplotlib draws, on a transparent
        canvas, a probe image in which every cell's colour is its own index, and the map is
        read back from the pixels. ``((y0, y1, x0, x1), cells)``, ``cells[r, c]`` the flat
        cell index of pixel ``(y0 + r, x0 + c)``; None unless the drawn pixels form one
        fully covered rectangle of valid indices (then :meth:`paint` leaves the image to
        matplotlib)."""
        rows, cols = data.shape[:2]
        if rows * cols >= 1 << 24:
            return None
        k = np.arange(rows * cols, dtype=np.uint32).reshape(rows, cols)
        probe = np.empty((rows, cols, 4), dtype=np.uint8)
        for channel in range(3):
            probe[..., channel] = (k >> (8 * channel)) & 255
        probe[..., 3] = 255
        buf = np.asarray(self.fig.canvas.buffer_rgba())
        saved = buf.copy()
        try:
            buf[...] = 0
            image.set_data(probe)
            self.fig.draw_artist(image)
            drawn = buf.copy()
        finally:
            image.set_data(data)
            buf[...] = saved
        ys, xs = np.nonzero(drawn[..., 3])
        if ys.size == 0:
            return None
        y0, y1, x0, x1 = int(ys.min()), int(ys.max()) + 1, int(xs.min()), int(xs.max()) + 1
        box = drawn[y0:y1, x0:x1].astype(np.intp)
        if not (box[..., 3] == 255).all():
            return None
        cells = box[..., 0] | (box[..., 1] << 8) | (box[..., 2] << 16)
        if cells.max() >= rows * cols:
            return None
        return (y0, y1, x0, x1), cells

    # ------------------------------------------------------------ encoding
    def rgb(self) -> PIL.Image.Image:
        """The canvas as an RGB image (its alpha dropped: the figure is opaque)."""
        canvas = self.fig.canvas
        return PIL.Image.frombuffer(
            "RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1
        ).convert("RGB")  # opaque figure: a smaller image, faster to encode and to send

    def png(self) -> bytes:
        """The canvas as it is now, as PNG bytes (after :meth:`draw`): lossless, for tests
        and for saving."""
        buf = io.BytesIO()
        self.rgb().save(buf, format="png", compress_level=1)
        return buf.getvalue()

    def encoded(self) -> bytes:
        """The canvas as it is now, encoded as the page gets it (:data:`IMAGE_FORMAT`)."""
        if IMAGE_FORMAT != "jpeg":
            return self.png()
        buf = io.BytesIO()
        # the canvas's own RGBA memory read as RGBX (alpha as padding, no copy): the
        # encoder takes RGB from it, the same bytes as from rgb() without converting
        canvas = self.fig.canvas
        image = PIL.Image.frombuffer(
            "RGBX", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBX", 0, 1
        )
        image.save(buf, format="jpeg", quality=JPEG_QUALITY, subsampling=0)
        return buf.getvalue()


def _parts(a: Artist) -> list[Artist]:
    """The artists that draw ``a``: itself, or for matplotlib 3.7's ``ContourSet`` (not an
    Artist there: no ``set_animated``, no ``draw``) its collections."""
    return [a] if isinstance(a, Artist) else list(a.collections)


def _set_animated(a: Artist) -> None:
    for part in _parts(a):
        part.set_animated(True)


def _remove(a: Artist) -> None:
    """Take ``a`` out of its figure (a ContourSet of any matplotlib version too)."""
    for part in _parts(a):
        part.remove()


def _draw_layer(renderer: RendererBase, a: Artist) -> None:
    for part in _parts(a):
        if hasattr(part, "do_3d_projection") and part.axes is not None:
            part.do_3d_projection()  # a 3-D collection needs the axes' projection first
        part.draw(renderer)
