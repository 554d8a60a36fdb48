"""The explorers' base class: controls, a status line, one figure sent as a PNG image, and
pointer events on that image mapped to data coordinates by the figure's own transforms."""

from __future__ import annotations

import contextlib
import html
import io
import math
import time
from collections.abc import Iterator, Sequence

import ipywidgets as W
import numpy as np
import PIL.Image
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backend_bases import RendererBase
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.image import AxesImage
from matplotlib.layout_engine import PlaceHolderLayoutEngine

#: Figure resolution of the explorers (dots per inch); lower renders faster.
DPI = 80

#: How the figure travels to the page: JPEG at this quality without chroma subsampling
#: encodes in about a tenth of the time of a PNG of the same figure (PNG's adaptive row
#: filters are the slow part) at about the same size, and keeps thin coloured lines sharp.
IMAGE_FORMAT = "jpeg"
JPEG_QUALITY = 92

#: While a button is held, pointer moves reach the kernel at most once per this many ms.
MOVE_WAIT_MS = 40

#: A pointer move that waited this much longer than the drag's quickest one (ms) is stale:
#: it queued behind slower updates, and a later move (or the release) supersedes it.
STALE_MS = 30

_PROBLEM_STYLE = "color:#b00020"
_LABEL_WIDTH = "9em"
_CONTROL_WIDTH = "25em"


class Problem(ValueError):
    """A combination of control values that has no answer; its message is one sentence."""


def _deg(x: float) -> float:
    return float(np.degrees(x) % 360.0)


def _slider(
    description: str,
    value: float,
    lo: float,
    hi: float,
    step: float,
    *,
    continuous: bool = True,
    fmt: str = ".0f",
) -> W.FloatSlider:
    # continuous: a dragged slider updates while it moves. The front end sends a new value
    # only once the kernel has answered the last one (it merges the values in between), so
    # the latest value wins, nothing queues up, and the value at release is always drawn.
    value = float(value) if math.isfinite(value) else lo
    return W.FloatSlider(
        value=float(np.clip(value, lo, hi)),
        min=lo,
        max=hi,
        step=step,
        description=description,
        continuous_update=continuous,
        readout_format=fmt,
        style={"description_width": _LABEL_WIDTH},
        layout=W.Layout(width=_CONTROL_WIDTH),
    )


def _toggle(description: str, options: list[str], value: str) -> W.ToggleButtons:
    return W.ToggleButtons(
        options=options,
        value=value,
        description=description,
        style={"description_width": _LABEL_WIDTH, "button_width": "5em"},
    )


def _checkbox(description: str, value: bool) -> W.Checkbox:
    return W.Checkbox(value=bool(value), description=description, indent=False)


def _new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _sentence(exc: BaseException) -> str:
    """The first sentence of an exception message, ending in a full stop."""
    text = str(exc).strip() or type(exc).__name__
    text = text[0].upper() + text[1:]
    return text if text.endswith((".", "!", "?")) else text + "."


def pixel_to_data(
    fig: Figure, px: float, py: float, axes: Sequence[Axes] | None = None
) -> tuple[Axes, float, float] | None:
    """The axes under a pixel of the figure's PNG and the data point there.

    ``(px, py)`` counts pixels from the image's top-left corner, as a browser reports a
    position in an image (``dataX``, ``dataY``); matplotlib's display coordinates count
    from the bottom-left, so ``y`` is flipped by the canvas height. The data point comes
    from the axes' own ``transData``, so it follows limits, aspect and layout.

    Parameters
    ----------
    fig : Figure
        A figure drawn on an Agg canvas (its layout as last drawn).
    px, py : float
        The pixel, from the top-left corner.
    axes : sequence of Axes, optional
        Candidates, default every 2-D axes of ``fig``; the last one containing the pixel
        wins (the one drawn on top).

    Returns
    -------
    (Axes, float, float) or None
        The axes and the data coordinates, or None outside every candidate.

    Examples
    --------
    >>> fig = Figure(figsize=(2, 2), dpi=100)
    >>> ax = fig.add_axes((0, 0, 1, 1), xlim=(0, 10), ylim=(0, 10))
    >>> _, x, y = pixel_to_data(fig, 50, 50)  # 200 x 200 pixels: a quarter in from the top-left
    >>> round(x, 6), round(y, 6)
    (2.5, 7.5)
    >>> _, x, y = pixel_to_data(fig, 0, 0)  # the top-left corner
    >>> round(x, 6), round(y, 6)
    (0.0, 10.0)
    """
    if not (math.isfinite(px) and math.isfinite(py)):
        return None
    height = fig.bbox.height
    display = (float(px), height - float(py))
    candidates = [a for a in (fig.axes if axes is None else axes) if a.name != "3d"]
    for ax in reversed(candidates):
        if ax.bbox.contains(*display):
            x, y = ax.transData.inverted().transform(display)
            return ax, float(x), float(y)
    return None


def data_to_pixel(ax: Axes, x: float, y: float) -> tuple[float, float]:
    """The PNG pixel (from the top-left) of the data point ``(x, y)`` of ``ax``: the
    inverse of :func:`pixel_to_data`.

    Examples
    --------
    >>> fig = Figure(figsize=(2, 2), dpi=100)
    >>> ax = fig.add_axes((0, 0, 1, 1), xlim=(0, 10), ylim=(0, 10))
    >>> [round(v, 6) for v in data_to_pixel(ax, 10, 0)]
    [200.0, 200.0]
    """
    dx, dy = ax.transData.transform((x, y))
    return float(dx), float(ax.figure.bbox.height - dy)


class Explorer(W.VBox):
    """An explorer: controls, a status line and the figure as an image widget.

    Subclasses build their controls and figure, call ``super().__init__`` and then
    :meth:`update`, and implement ``_compute() -> str``: read the controls, update the
    artists, return the status sentence, or raise :class:`Problem` with one. Pointer events
    on the figure arrive at :meth:`on_pointer` in data coordinates.

    Attributes
    ----------
    controls : dict of str to widget
        The controls by name (``sliders`` is the same dict); setting a control's ``value``
        recomputes and redraws.
    status : ipywidgets.HTML
        One line: what the current values give, or why they give nothing.
    out : ipywidgets.Image
        The rendered figure (see :data:`IMAGE_FORMAT`); ``view`` is the same widget.
    fig : matplotlib.figure.Figure
        The explorer's one figure; updated in place, never replaced.
    message : str
        The status line as plain text.
    ok : bool
        False when the current values have no answer (the message says why).
    pointer : bool
        Whether pointer events on the figure reach the kernel (ipyevents is installed).
    """

    def __init__(
        self,
        controls: dict[str, W.Widget],
        fig: Figure,
        columns: Sequence[Sequence[str]] | None = None,
        dynamic: Sequence[Artist] = (),
        *,
        header: Sequence[W.Widget] = (),
    ) -> None:
        self.controls = dict(controls)
        self.sliders = self.controls
        self.fig = fig
        self.status = W.HTML(layout=W.Layout(min_height="1.6em"))
        self.out = W.Image(format=IMAGE_FORMAT)
        self.view = self.out
        self.message = ""
        self.ok = True
        self._dynamic: list[Artist] = []
        self._layers: list[Artist] = []
        self._frame = None
        self._layer_cache = None
        self._image_maps: dict[tuple, tuple | None] = {}
        self._hold = 0
        self._pending = False
        self._dragging = False
        self._min_delay: float | None = None
        self.animate(*dynamic)
        widgets = list(self.controls.values())
        if columns is None:
            columns = [list(self.controls)]
        placed = [name for col in columns for name in col]
        if sorted(placed) != sorted(self.controls):
            raise ValueError(f"columns {columns!r} must place each control once")
        boxes = [W.VBox([self.controls[name] for name in col]) for col in columns]
        super().__init__([*header, W.HBox(boxes), self.status, self.out])
        for w in widgets:
            w.observe(self._changed, names="value")
        self.pointer = self._listen()

    # ------------------------------------------------------------ controls
    def _changed(self, change: dict) -> None:
        if self._hold:
            self._pending = True
            return
        self.update()

    @contextlib.contextmanager
    def batch(self) -> Iterator[None]:
        """Set several controls with one update at the end (and one message to the page)::

        with w.batch():
            w.controls["x"].value = 10
            w.controls["y"].value = 20
        """
        self._hold += 1
        try:
            with contextlib.ExitStack() as stack:
                for c in self.controls.values():
                    stack.enter_context(c.hold_sync())
                yield
        finally:
            self._hold -= 1
            if not self._hold and self._pending:
                self._pending = False
                self.update()

    def value(self, name: str):
        """The current value of control ``name``."""
        return self.controls[name].value

    def set_values(self, **values) -> None:
        """Set controls by name (clipped to their range, as a slider does), updating once."""
        with self.batch():
            for name, v in values.items():
                c = self.controls[name]
                if isinstance(c, W.FloatSlider):
                    v = float(np.clip(v, c.min, c.max))
                c.value = v

    # ------------------------------------------------------------ pointer
    def _listen(self) -> bool:
        try:
            from ipyevents import Event
        except ImportError:  # sliders only
            return False
        press = Event(
            source=self.out,
            watched_events=["mousedown", "mouseup", "dragstart"],
            prevent_default_action=True,
        )
        move = Event(
            source=self.out,
            watched_events=["mousemove"],
            throttle_or_debounce="throttle",
            wait=MOVE_WAIT_MS,
        )
        press.on_dom_event(self._pointer)
        move.on_dom_event(self._pointer)
        self._events = (press, move)
        return True

    def _pointer(self, event: dict) -> None:
        """One browser event on the image (``type``, ``dataX``, ``dataY``)."""
        kind = {"mousedown": "down", "mousemove": "move", "mouseup": "up"}.get(event.get("type"))
        if kind is None:
            return
        if kind == "down":
            self._dragging = True
            self._min_delay = None
        elif not self._dragging:
            return
        if kind == "up":
            self._dragging = False
        if self._stale(event) and kind == "move":
            return  # latest wins: a newer move or the release is on its way
        try:
            px, py = float(event["dataX"]), float(event["dataY"])
        except (KeyError, TypeError, ValueError):
            return
        self.press(kind, px, py)

    def _stale(self, event: dict) -> bool:
        """Whether this event queued in the kernel behind others (from its page timestamp:
        its delay against the quickest one of this drag)."""
        try:
            stamp = float(event["timeStamp"])
        except (KeyError, TypeError, ValueError):
            return False
        delay = time.monotonic() * 1e3 - stamp
        if self._min_delay is None or delay < self._min_delay:
            self._min_delay = delay
        return delay - self._min_delay > STALE_MS

    def press(self, kind: str, px: float, py: float) -> None:
        """Handle a pointer event at PNG pixel ``(px, py)``: ``kind`` is ``"down"``,
        ``"move"`` (button held) or ``"up"``. Never raises: a failure goes to the status line.
        """
        hit = pixel_to_data(self.fig, px, py)
        try:
            if hit is None:
                self.on_pointer(kind, None, math.nan, math.nan)
            else:
                self.on_pointer(kind, *hit)
        except Exception as exc:  # never into the notebook
            self._show(f"Unexpected error ({type(exc).__name__}: {exc}).", False)
            self.render()

    def on_pointer(self, kind: str, ax: Axes | None, x: float, y: float) -> None:
        """Subclasses: react to a pointer event at data point ``(x, y)`` of ``ax`` (None
        outside every axes). ``kind`` is ``"down"``, ``"move"`` or ``"up"``."""

    def click(self, ax: Axes, x: float, y: float) -> None:
        """A click at data point ``(x, y)`` of ``ax``, as from the page (for tests, scripts)."""
        px, py = data_to_pixel(ax, x, y)
        self._pointer({"type": "mousedown", "dataX": px, "dataY": py})
        self._pointer({"type": "mouseup", "dataX": px, "dataY": py})

    def drag(self, ax: Axes, points: Sequence[tuple[float, float]]) -> None:
        """Press at the first data point of ``ax``, move through the others, release at the
        last one, as from the page."""
        pixels = [data_to_pixel(ax, x, y) for x, y in points]
        types = ["mousedown"] + ["mousemove"] * (len(pixels) - 1)
        for t, (px, py) in zip(types, pixels, strict=True):
            self._pointer({"type": t, "dataX": px, "dataY": py})
        px, py = pixels[-1]
        self._pointer({"type": "mouseup", "dataX": px, "dataY": py})

    # ------------------------------------------------------------ drawing
    def animate(self, *artists: Artist, under: bool = False) -> None:
        """Mark artists that change on (almost) every update (lines, markers): they are
        drawn over a cached picture of the rest, so a change that moves only them is cheap.
        They are drawn in the order given, after those marked before (``under=True``:
        before them)."""
        for a in artists:
            a.set_animated(True)
        if under:
            self._dynamic[:0] = artists
        else:
            self._dynamic.extend(artists)

    def layer(self, *artists: Artist) -> None:
        """Mark artists that change now and then (an image, contours, a surface, a colour
        bar's axes): after :meth:`invalidate` they are drawn again over the cached frame
        (axes, ticks, labels), the slow part of a full draw."""
        for a in artists:
            _set_animated(a)
            self._layers.append(a)

    def forget(self, *artists: Artist) -> None:
        """Stop tracking artists given to :meth:`animate` or :meth:`layer` (before removing
        them from the figure)."""
        for a in artists:
            for group in (self._dynamic, self._layers):
                if a in group:
                    group.remove(a)

    def invalidate(self, *, frame: bool = False) -> None:
        """Say that a layer changed (or, with ``frame=True``, anything else: axis limits,
        ticks, titles): the next render draws the layers (or everything) again."""
        self._layer_cache = None
        if frame:
            self._frame = None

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
            if self._layers:
                axes = []
                for a in self._layers:
                    if not (isinstance(a, AxesImage) and a.get_visible() and self._paint(a)):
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
        for a in self._dynamic:
            if a.get_visible():
                a.draw(renderer)

    def _paint(self, image: AxesImage) -> bool:
        """Draw an opaque RGBA image layer with nearest-neighbour sampling straight into the
        canvas: each pixel takes its cell's colour through a map that matplotlib itself made
        (see :meth:`_pixel_map`), so the pixels are matplotlib's, without its resampling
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
        if key not in self._image_maps:
            if len(self._image_maps) > 8:
                self._image_maps.clear()
            self._image_maps[key] = self._pixel_map(image, data)
        found = self._image_maps[key]
        if found is None:
            return False
        (y0, y1, x0, x1), cells = found
        buf = np.asarray(self.fig.canvas.buffer_rgba())
        # one 4-byte word a pixel: a tenth of the time of gathering rows of four bytes
        words = np.ascontiguousarray(data).view(np.uint32).reshape(-1)
        buf.view(np.uint32)[y0:y1, x0:x1, 0] = words[cells]
        return True

    def _pixel_map(self, image: AxesImage, data: np.ndarray) -> tuple | None:
        """Which cell of ``data`` each canvas pixel shows: matplotlib draws, on a transparent
        canvas, a probe image in which every cell's colour is its own index, and the map is
        read back from the pixels. ``((y0, y1, x0, x1), cells)``, ``cells[r, c]`` the flat
        cell index of pixel ``(y0 + r, x0 + c)``; None unless the drawn pixels form one
        fully covered rectangle of valid indices (then :meth:`_paint` leaves the image to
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

    def _rgb(self) -> PIL.Image.Image:
        canvas = self.fig.canvas
        return PIL.Image.frombuffer(
            "RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1
        ).convert("RGB")  # opaque figure: a smaller image, faster to encode and to send

    def png(self) -> bytes:
        """The figure as it is now, as PNG bytes (after :meth:`draw`): lossless, for tests
        and for saving."""
        buf = io.BytesIO()
        self._rgb().save(buf, format="png", compress_level=1)
        return buf.getvalue()

    def encoded(self) -> bytes:
        """The figure as it is now, encoded as the page gets it (:data:`IMAGE_FORMAT`)."""
        buf = io.BytesIO()
        if IMAGE_FORMAT == "jpeg":
            # the canvas's own RGBA memory read as RGBX (alpha as padding, no copy): the
            # encoder takes RGB from it, the same bytes as from _rgb() without converting
            canvas = self.fig.canvas
            image = PIL.Image.frombuffer(
                "RGBX", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBX", 0, 1
            )
            image.save(buf, format="jpeg", quality=JPEG_QUALITY, subsampling=0)
        else:
            self._rgb().save(buf, format="png", compress_level=1)
        return buf.getvalue()

    def render(self) -> None:
        """Draw the figure and send it (binary) to the image widget."""
        self.draw()
        self.out.value = self.encoded()

    # ------------------------------------------------------------ updating
    def _compute(self) -> str:  # pragma: no cover - every explorer overrides it
        raise NotImplementedError

    def _check_finite(self) -> None:
        for name, c in self.controls.items():
            v = c.value
            if isinstance(v, float) and not math.isfinite(v):
                label = getattr(c, "description", "") or name
                raise Problem(f"{label} is {v}, not a number: set it to a finite value.")

    def _show(self, text: str, ok: bool) -> None:
        self.ok = ok
        self.message = text
        body = html.escape(text)
        self.status.value = body if ok else f'<span style="{_PROBLEM_STYLE}">{body}</span>'

    def update(self) -> None:
        """Recompute from the current control values, update the artists and redraw."""
        try:
            self._check_finite()
            text = self._compute()
            ok = True
        except Problem as exc:
            text, ok = str(exc), False
        except ValueError as exc:
            text, ok = _sentence(exc), False
        except Exception as exc:  # a bug: say so on the status line, keep the widget alive
            text, ok = f"Unexpected error ({type(exc).__name__}: {exc}).", False
        self._show(text, ok)
        try:
            self.render()
        except Exception as exc:  # pragma: no cover - a drawing bug: keep the widget alive
            self._show(f"Unexpected error while drawing ({type(exc).__name__}: {exc}).", False)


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
