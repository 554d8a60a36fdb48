"""The explorers' base class: controls, a status line, one figure sent as a JPEG image (drawn
by the :class:`~course_lib.widgets._compositor.Compositor`), and pointer events on that image
mapped to data coordinates by the figure's own transforms."""

from __future__ import annotations

import contextlib
import html
import math
import numbers
import time
from collections.abc import Iterator, Sequence

import ipywidgets as W
import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .. import scenarios
from .._constants import TWO_PI
from .._validate import choice, flag, instance, number
from ._compositor import IMAGE_FORMAT, Compositor

#: Figure resolution of the explorers (dots per inch); lower renders faster.
DPI = 80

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
    """An angle (radians) as a slider's start value: degrees, 0 to 360."""
    return float(np.degrees(x) % 360.0)


def _degrees(q: np.ndarray) -> np.ndarray:
    """Configurations (radians, any shape) as the C-space plots show them: each angle in
    degrees, from 0 to 360.

    >>> _degrees(np.array([-np.pi / 2, 5 * np.pi])).round(6).tolist()
    [270.0, 180.0]
    """
    return np.degrees(np.mod(np.asarray(q, dtype=float), TWO_PI))


def _pose(q: np.ndarray) -> str:
    """A configuration (radians) in words: its angles in degrees, 0 to 360.

    >>> _pose(np.array([np.pi, -np.pi / 4]))
    '(180, 315) deg'
    """
    d = _degrees(q)
    return f"({d[0]:.0f}, {d[1]:.0f}) deg"


def _slider(
    description: str,
    value: float,
    lo: float,
    hi: float,
    step: float,
    *,
    continuous: bool = True,
    fmt: str = ".0f",
    whole: bool = False,
) -> W.FloatSlider | W.IntSlider:
    """Every explorer's slider: the common label and control widths, ``value`` clipped to
    ``[lo, hi]`` (a value that is not finite starts at ``lo``).

    ``whole=True`` makes an ``IntSlider`` (give it ``fmt="d"``, ipywidgets' readout of
    whole numbers), otherwise a ``FloatSlider``; ``fmt`` is the readout format.

    >>> s = _slider("k", 30, 1, 20, 1, continuous=False, fmt="d", whole=True)
    >>> type(s).__name__, s.value, s.readout_format, s.continuous_update
    ('IntSlider', 20, 'd', False)
    >>> _slider("x", float("nan"), 0.5, 10.0, 0.5, fmt=".1f").value
    0.5
    """
    # continuous: a dragged slider updates while it moves. The front end sends a new value
    # only once the kernel has answered the last one (it merges the values in between), so
    # the latest value wins, nothing queues up, and the value at release is always drawn.
    # continuous=False (a slow update): a new value only when the slider is let go.
    value = float(value) if math.isfinite(value) else lo
    value = float(np.clip(value, lo, hi))
    kind = W.IntSlider if whole else W.FloatSlider
    return kind(
        value=int(value) if whole else value,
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


def _dropdown(
    description: str,
    options: Sequence[object] = (),
    value: object = None,
    *,
    width: str | None = _CONTROL_WIDTH,
) -> W.Dropdown:
    """A menu with the explorers' label width, as wide as a slider (``width=None``: as
    wide as the page makes it).

    >>> m = _dropdown("resolution (deg)", [("4", 4.0), ("2", 2.0)], 2.0)
    >>> m.value, m.layout.width
    (2.0, '25em')
    """
    return W.Dropdown(
        options=options,
        value=value,
        description=description,
        style={"description_width": _LABEL_WIDTH},
        layout=W.Layout(width=width),
    )


def _checkbox(description: str, value: bool) -> W.Checkbox:
    return W.Checkbox(value=bool(value), description=description, indent=False)


def _new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _scenario(scenario: object) -> scenarios.Scenario:
    """An explorer's ``scenario`` argument: a Scenario, or None for the course's default."""
    if scenario is None:
        return scenarios.DEFAULT
    return instance("scenario", scenario, scenarios.Scenario, "a Scenario or None")


def _sentence(exc: BaseException) -> str:
    """The first sentence of an exception message, ending in a full stop."""
    text = str(exc).strip() or type(exc).__name__
    text = text[0].upper() + text[1:]
    return text if text.endswith((".", "!", "?")) else text + "."


def pixel_to_data(
    fig: Figure, px: float, py: float, axes: Sequence[Axes] | None = None
) -> tuple[Axes, float, float] | None:
    """The axes under a pixel of the figure's image and the data point there.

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

    Raises
    ------
    TypeError
        For a ``fig`` that is not a Figure, an ``axes`` entry that is not an Axes, or a
        pixel coordinate that is not a number (None, a string, a bool).
    ValueError
        For a pixel coordinate that is NaN or infinite.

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
    >>> pixel_to_data(fig, float("nan"), 0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: px must be a finite number (pixels from the image's left edge), got nan
    """
    instance("fig", fig, Figure)
    px = number("px", px, unit="pixels from the image's left edge")
    py = number("py", py, unit="pixels from the image's top edge")
    if axes is not None:
        axes = [instance(f"axes[{k}]", a, Axes) for k, a in enumerate(axes)]
    return _hit(fig, px, py, axes)


def _hit(
    fig: Figure, px: float, py: float, axes: Sequence[Axes] | None = None
) -> tuple[Axes, float, float] | None:
    """:func:`pixel_to_data` without its checks: the page's events, NaN there outside."""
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


def _event_pixel(event: dict, size: tuple[int, int]) -> tuple[float, float] | None:
    """The image pixel of a page event on an explorer's figure of ``size`` (width, height)
    pixels, or None when the event has no usable position.

    ipyevents scales the pointer by the image's natural size, which the browser reports as
    0 x 0 while it decodes a new frame (and a drag brings a frame every few tens of ms): a
    press, move or release then arrives as the pixel (0, 0), the figure's corner. For such an
    event the pixel is taken from the pointer's place in the image's box instead, scaled by
    the size of the frames the explorer sends (its image has no padding or border).
    """
    try:
        px, py = float(event["dataX"]), float(event["dataY"])
    except (KeyError, TypeError, ValueError):
        return None
    if px == 0 and py == 0:
        try:
            rx, ry = float(event["relativeX"]), float(event["relativeY"])
            bw, bh = float(event["boundingRectWidth"]), float(event["boundingRectHeight"])
        except (KeyError, TypeError, ValueError):
            return px, py
        if bw > 0 and bh > 0 and math.isfinite(rx) and math.isfinite(ry):
            return rx * size[0] / bw, ry * size[1] / bh
    return px, py


def data_to_pixel(ax: Axes, x: float, y: float) -> tuple[float, float]:
    """The image pixel (from the top-left) of the data point ``(x, y)`` of ``ax``: the
    inverse of :func:`pixel_to_data`.

    Examples
    --------
    >>> fig = Figure(figsize=(2, 2), dpi=100)
    >>> ax = fig.add_axes((0, 0, 1, 1), xlim=(0, 10), ylim=(0, 10))
    >>> [round(v, 6) for v in data_to_pixel(ax, 10, 0)]
    [200.0, 200.0]
    >>> data_to_pixel(ax, None, 0)
    Traceback (most recent call last):
    ...
    TypeError: x must be a finite number, got NoneType None
    """
    instance("ax", ax, Axes)
    x, y = number("x", x), number("y", y)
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
    compositor : Compositor
        Draws ``fig`` from its cached frame, layers and animated artists, and encodes it;
        :meth:`animate`, :meth:`layer`, :meth:`invalidate` and :meth:`draw` are its steps.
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
        self.compositor = Compositor(fig)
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

    def value(self, name: str) -> object:
        """The current value of control ``name``.

        A name that is not a string is a ``TypeError``, a string that names no control of
        this explorer a ``ValueError``; both say the controls there are.

        Examples
        --------
        >>> from course_lib.widgets import arm_explorer
        >>> arm_explorer().value("beta_deg") >= 0
        True
        """
        c = self.controls.get(name) if isinstance(name, str) else None
        if c is None:
            choice("name", name, self.controls)  # the error, naming the controls
        return c.value

    def set_values(self, **values: object) -> None:
        """Set controls by name, updating once.

        A slider's value is clipped to its range, as the slider itself does; a value with
        no answer (NaN, an unreachable target) is reported on the status line, as when it
        comes from a widget. This is a call from code, so a mistake in the call itself is
        an exception naming the control, raised before any control changes: an unknown
        name or a value of the wrong kind (not a number for a slider, a float for a whole
        number slider, not True or False for a checkbox) is a ``TypeError``, a choice
        that is not one of a toggle's or a dropdown's options a ``ValueError``.

        Examples
        --------
        >>> from course_lib.widgets import arm_explorer
        >>> w = arm_explorer()
        >>> w.set_values(alpha_deg=400.0, beta_deg=90.0)  # clipped, as by the slider
        >>> w.value("alpha_deg")
        360.0
        >>> w.set_values(l1="abc")
        Traceback (most recent call last):
        ...
        TypeError: l1 must be a number (the slider runs from 0 to 100), got str 'abc'
        """
        checked = {name: self._checked(name, v) for name, v in values.items()}
        with self.batch():
            for name, v in checked.items():
                self.controls[name].value = v

    def _checked(self, name: str, v: object) -> object:
        """``v`` as control ``name`` takes it, or the ``TypeError``/``ValueError``."""
        c = self.controls.get(name)
        if c is None:
            known = ", ".join(self.controls)
            raise TypeError(f"{name!r} is not a control of this explorer; its controls: {known}")
        if isinstance(c, (W.FloatSlider, W.IntSlider)):
            whole = isinstance(c, W.IntSlider)
            kinds = (numbers.Integral,) if whole else (numbers.Real,)
            if isinstance(v, (bool, np.bool_)) or not isinstance(v, kinds):
                what = "a whole number" if whole else "a number"
                raise TypeError(
                    f"{name} must be {what} (the slider runs from {c.min:g} to {c.max:g}), "
                    f"got {type(v).__name__} {v!r:.60}"
                )
            if whole:
                return int(min(max(int(v), c.min), c.max))
            return float(np.clip(float(v), c.min, c.max))  # NaN stays: the status line says
        if isinstance(c, W.Checkbox):
            return flag(name, v)
        if isinstance(c, (W.Dropdown, W.ToggleButtons)):
            options = [o[1] if isinstance(o, tuple) else o for o in c.options]
            numeric = all(isinstance(o, float) for o in options)
            if numeric and isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_)):
                v = float(v)  # 4 for a dropdown of 4.0, 2.0, ...
            return choice(name, v, options)
        return v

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
        pixel = _event_pixel(event, self.fig.canvas.get_width_height())
        if pixel is not None:
            self._press(kind, *pixel)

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
        """Handle a pointer event at image pixel ``(px, py)``: ``kind`` is ``"down"``,
        ``"move"`` (button held) or ``"up"``.

        This is a call from code, so a mistake in the call itself is an exception naming
        the argument, raised before anything changes: a ``kind`` that is not one of the
        three, or a coordinate that is not a finite number (``TypeError`` for a wrong
        type, ``ValueError`` for a wrong value). Handling the event never raises: a
        failure goes to the status line.

        Examples
        --------
        >>> from course_lib.widgets import arm_explorer
        >>> w = arm_explorer()
        >>> w.press("down", 1.0, 1.0)  # the figure's corner: outside every axes
        >>> w.press("click", 1.0, 1.0)
        Traceback (most recent call last):
        ...
        ValueError: kind must be one of "down", "move", "up", got 'click'
        """
        choice("kind", kind, ("down", "move", "up"))
        px = number("px", px, unit="pixels from the image's left edge")
        py = number("py", py, unit="pixels from the image's top edge")
        self._press(kind, px, py)

    def _press(self, kind: str, px: float, py: float) -> None:
        """:meth:`press` without its checks (the page's events; NaN there is outside)."""
        hit = _hit(self.fig, px, py)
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
        """A click at data point ``(x, y)`` of ``ax``, as from the page (for tests, scripts).

        ``ax`` must be one of this explorer's axes (``fig.axes``) and ``x``, ``y`` finite
        numbers: otherwise a ``TypeError`` or ``ValueError`` naming the argument.

        Examples
        --------
        >>> from course_lib.widgets import arm_explorer
        >>> w = arm_explorer()
        >>> w.click(w.ax, float("inf"), 40.0)  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: x must be a finite number, got inf
        """
        self._own_axes(ax)
        px, py = data_to_pixel(ax, x, y)
        self._pointer({"type": "mousedown", "dataX": px, "dataY": py})
        self._pointer({"type": "mouseup", "dataX": px, "dataY": py})

    def drag(self, ax: Axes, points: Sequence[tuple[float, float]]) -> None:
        """Press at the first data point of ``ax``, move through the others, release at the
        last one, as from the page."""
        self._own_axes(ax)
        pixels = [data_to_pixel(ax, x, y) for x, y in points]
        types = ["mousedown"] + ["mousemove"] * (len(pixels) - 1)
        for t, (px, py) in zip(types, pixels, strict=True):
            self._pointer({"type": t, "dataX": px, "dataY": py})
        px, py = pixels[-1]
        self._pointer({"type": "mouseup", "dataX": px, "dataY": py})

    def _own_axes(self, ax: object) -> Axes:
        """``ax`` when it is an Axes of this explorer's figure, else the error naming it."""
        instance("ax", ax, Axes)
        if ax not in self.fig.axes:
            raise ValueError("ax must be one of this explorer's axes (its fig.axes)")
        return ax

    # ------------------------------------------------------------ drawing
    # what is drawn, and when, is the compositor's (see ._compositor); these name its steps
    # where an explorer calls them
    def animate(self, *artists: Artist, under: bool = False) -> None:
        """Mark artists that change on (almost) every update (lines, markers): drawn over a
        cached picture of the rest, in the order given (``under=True``: before those marked
        earlier). See :meth:`Compositor.animate`."""
        self.compositor.animate(*artists, under=under)

    def layer(self, *artists: Artist) -> None:
        """Mark artists that change now and then (an image, contours, a surface): drawn again
        over the cached frame after :meth:`invalidate`. See :meth:`Compositor.layer`."""
        self.compositor.layer(*artists)

    def forget(self, *artists: Artist) -> None:
        """Stop tracking artists given to :meth:`animate` or :meth:`layer` (before removing
        them from the figure)."""
        self.compositor.forget(*artists)

    def invalidate(self, *, frame: bool = False) -> None:
        """Say that a layer changed (or, with ``frame=True``, anything else: axis limits,
        ticks, titles): the next render draws the layers (or everything) again.

        ``frame`` must be True or False (a string such as ``"no"`` is a ``TypeError``)."""
        self.compositor.invalidate(frame=flag("frame", frame))

    def draw(self) -> None:
        """Redraw the figure on its Agg canvas, from the compositor's caches where they are
        still valid: frame, then layers, then the animated artists."""
        self.compositor.draw()

    def lay_out(self) -> None:
        """Lay the figure out now (constrained layout), then fix the positions.

        For explorers whose tick labels change later: called once they show their widest
        values. See :meth:`Compositor.lay_out`.
        """
        self.compositor.lay_out()

    def png(self) -> bytes:
        """The figure as it is now, as PNG bytes (after :meth:`draw`): lossless, for tests
        and for saving."""
        return self.compositor.png()

    def encoded(self) -> bytes:
        """The figure as it is now, encoded as the page gets it (:data:`IMAGE_FORMAT`)."""
        return self.compositor.encoded()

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
