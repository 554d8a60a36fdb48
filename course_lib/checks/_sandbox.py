"""Running a student's function under guard: a time budget, output capture, swapped names.

The private half of :mod:`course_lib.checks.harness` (which is what checks use): a watchdog
that stops the student's call when the check's budget is spent or on Kernel > Interrupt, in a
way a bare ``except:`` cannot swallow; a capture of prints, stderr, file descriptors 1 and 2
and warnings; and temporary replacements in the student's globals and library attributes.
"""

from __future__ import annotations

import ctypes
import io
import linecache
import os
import re
import signal
import sys
import tempfile
import threading
import time
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from ._wording import clean


class _Stop(BaseException):  # BaseException: a student's `except Exception` can't eat it
    pass


class _OutOfTime(_Stop):
    pass


class _Interrupted(_Stop):
    pass


class _Forbidden(_Stop):
    pass


class _State:
    """One check's bookkeeping: its deadline, the student's call in progress, what it returned."""

    def __init__(self, budget: float) -> None:
        self.budget = budget
        self.deadline = time.monotonic() + budget
        self.lock = threading.Lock()
        self.active = False  # inside the student's function
        self.stopping: type[_Stop] | None = None  # raise this on every line from now on
        # the stop that was under way when the student's call ended: whatever exception then
        # left the call (a stop, or what the student's handlers made of it) is the stop's
        self.stopped: type[_Stop] | None = None
        self.call_frame: Any = None
        self.returned: list[tuple[str, str, Any]] = []
        self.forbidden_used: str | None = None


_local = threading.local()


def _state(default_budget: float) -> _State:
    state = getattr(_local, "state", None)
    return state if state is not None else _State(default_budget)


# Once a stop is under way, every line of the student's frames raises it, so that a bare
# ``except:`` that swallows one stop meets the next on its very next line, however the
# handlers are nested. Two ways to do that:
#
# - Python 3.12 and later: a ``sys.monitoring`` LINE callback. A callback that raises keeps
#   its events on.
# - Older Pythons: a ``sys.settrace`` line tracer. CPython switches tracing off for the thread
#   when a tracer raises and drops that frame's tracer; the tracer object's ``__del__``, which
#   runs just then, switches it back on (see :class:`_LineTracer`).
_MONITORING: Any = getattr(sys, "monitoring", None)
_lines_lock = threading.Lock()
_lines_users = 0  # watchdogs that have every line raising right now (all threads)
_lines_tool: int | None = None  # our sys.monitoring tool id, once claimed

#: Code files whose frames a stop never raises in: the harness itself cleans up there (this
#: module, ``harness.py`` and the modules beside it that hold its machinery).
_SAFE_FILES = {
    os.path.join(os.path.dirname(__file__), name)
    for name in (
        "_sandbox.py",
        "harness.py",
        "_forbid.py",
        "_result.py",
        "_running.py",
        "_values.py",
        "_wording.py",
    )
} | {threading.__file__}


def _stopping() -> type[_Stop] | None:
    """The stop to raise in this thread now, if its student's call is being stopped."""
    state = getattr(_local, "state", None)
    return state.stopping if state is not None and state.active else None


def _on_line(code: Any, line: int) -> Any:
    """The LINE callback: raise the stop in the thread whose student's call is being stopped."""
    stop = _stopping()
    if stop is None or code.co_filename in _SAFE_FILES:
        return None
    raise stop


def _claim_tool() -> int | None:
    """A free ``sys.monitoring`` tool id with :func:`_on_line` registered, or None."""
    global _lines_tool
    if _lines_tool is None and _MONITORING is not None:
        for tool in (4, 3):  # 0, 1, 2 and 5 are the debugger's, coverage's, profiler's, ...
            try:
                _MONITORING.use_tool_id(tool, "course_lib checks")
            except ValueError:  # someone else's
                continue
            _MONITORING.register_callback(tool, _MONITORING.events.LINE, _on_line)
            _lines_tool = tool
            break
    return _lines_tool


def _monitoring_ready() -> bool:
    """Whether :func:`_lines_raise` can use ``sys.monitoring`` (there, and a tool id free)."""
    with _lines_lock:
        return _claim_tool() is not None


def _lines_raise(on: bool) -> bool:
    """Make every line of every stopping student's call raise (``on``), or stop that; False
    when ``sys.monitoring`` is not there to do it."""
    global _lines_users
    with _lines_lock:
        tool = _claim_tool()
        if tool is None:
            return False
        _lines_users += 1 if on else -1
        if _lines_users == (1 if on else 0):
            _MONITORING.set_events(tool, _MONITORING.events.LINE if on else 0)
        return True


def _student_frames(frame: Any, call_frame: Any) -> list[Any] | None:
    """The frames from ``frame`` up to (not including) ``call_frame``, the harness's frame that
    called the student's function; None when ``frame`` is not inside that call."""
    chain = []
    while frame is not None and frame is not call_frame:
        chain.append(frame)
        frame = frame.f_back
    return chain if frame is not None else None


class _LineTracer:
    """The local tracer of one student's frame while a stop is under way (Python < 3.12).

    On a line it raises the stop. CPython then switches tracing off and drops this object,
    whose only reference is the frame's ``f_trace``; :meth:`__del__` runs at that moment, still
    in the student's thread, and puts tracing back on the student's frames, so the next line
    raises again.
    """

    def __call__(self, frame: Any, event: str, arg: Any) -> Any:
        stop = _stopping()
        if stop is None or frame.f_code.co_filename in _SAFE_FILES:
            return None
        if event == "line":
            del self  # the traceback keeps this frame: it must not keep the tracer alive
            raise stop
        return self

    def __del__(self) -> None:
        try:
            if _stopping() is not None:
                chain = _student_frames(sys._getframe(1), _local.state.call_frame)
                if chain is not None:
                    _trace_lines(chain, switch_on=True)
        except Exception:  # noqa: S110 - at interpreter exit: nothing to put back
            pass


def _trace_lines(chain: list[Any], *, switch_on: bool) -> None:
    """Give each of the student's frames in ``chain`` a :class:`_LineTracer`; ``switch_on``
    (only in the student's own thread) switches this thread's tracing on as well."""
    for f in chain:
        if f.f_code.co_filename not in _SAFE_FILES and not isinstance(f.f_trace, _LineTracer):
            f.f_trace = _LineTracer()
    if switch_on:
        sys.settrace(_new_frame_tracer)


def _new_frame_tracer(frame: Any, event: str, arg: Any) -> Any:
    """The global tracer: a frame the student's call starts while stopping gets a line tracer."""
    if _stopping() is None or frame.f_code.co_filename in _SAFE_FILES:
        return None
    return _LineTracer()


#: Seconds between repeated stops once the budget is spent (each breaks one enclosing handler).
_REPEAT = 0.02


class _Watchdog:
    """Stop the student's call at the check's deadline or on Kernel > Interrupt.

    In the main thread (with ``SIGALRM``) a signal raises the stop and then repeats every
    :data:`_REPEAT` seconds; elsewhere a watchdog thread raises it in the student's thread
    (``PyThreadState_SetAsyncExc``) and repeats it. From the first stop on, every line of the
    student's frames raises it too (``sys.monitoring`` or :class:`_LineTracer`). A
    ``try``/``except`` that swallows one stop meets the next on its next line, so the student's
    code unwinds however its handlers are nested. No handler here asks for another signal:
    one that did could run inside itself, without end.
    """

    def __init__(self, state: _State, seconds: float) -> None:
        self.state = state
        self.seconds = max(seconds, 1e-3)
        self.main = threading.current_thread() is threading.main_thread()
        self.alarm = (
            self.main
            and hasattr(signal, "setitimer")
            and signal.getitimer(signal.ITIMER_REAL)[0] == 0  # someone else's timer: leave it
        )
        self.done = threading.Event()
        self.watcher: threading.Thread | None = None
        self.previous: dict[int, Any] = {}
        self.trace = sys.gettrace()
        self.thread_id = threading.get_ident()
        self.injected = False
        self.lines = False  # every line raising through sys.monitoring, switched on by us

    def _fire(self, kind: type[_Stop], frame: Any) -> None:
        state = self.state
        if not state.active:
            if kind is _OutOfTime:
                state.deadline = min(state.deadline, time.monotonic())
            return
        if state.stopping is None:
            state.stopping = kind
            if self.alarm:  # keep stopping until the student's code has unwound
                signal.setitimer(signal.ITIMER_REAL, _REPEAT, _REPEAT)
        self._every_line(frame)
        if frame is not None and frame.f_code.co_filename in _SAFE_FILES:
            return  # not in the harness's own frames: the student's next line raises it
        raise state.stopping

    def _every_line(self, frame: Any) -> bool:
        """From now on every line of the student's frames raises the stop (called once the
        stop is under way, from a signal handler or the watchdog thread, with the student's
        thread's current ``frame``). True when ``frame`` is inside the student's call."""
        chain = _student_frames(frame, self.state.call_frame)
        if chain is None:
            return False
        if not self.lines:
            self.lines = _lines_raise(True)
        if not self.lines:  # no sys.monitoring: the line tracer
            _trace_lines(chain, switch_on=threading.get_ident() == self.thread_id)
        return True

    def _on_alarm(self, signum: int, frame: Any) -> None:
        self._fire(_OutOfTime, frame)

    def _on_interrupt(self, signum: int, frame: Any) -> None:
        self._fire(_Interrupted, frame)

    def _watch(self) -> None:  # the watchdog thread: no signals here
        state = self.state
        if self.done.wait(self.seconds):
            return
        while True:
            with state.lock:
                if not state.active:
                    return
                if state.stopping is None:
                    state.stopping = _OutOfTime
                if self._every_line(sys._current_frames().get(self.thread_id)):
                    self.injected = _async_raise(self.thread_id, state.stopping) or self.injected
            if self.done.wait(_REPEAT):
                return

    def arm(self, call_frame: Any) -> None:
        state = self.state
        state.call_frame = call_frame
        if self.main:
            self.previous[signal.SIGINT] = signal.signal(signal.SIGINT, self._on_interrupt)
        if self.alarm:
            self.previous[signal.SIGALRM] = signal.signal(signal.SIGALRM, self._on_alarm)
            signal.setitimer(signal.ITIMER_REAL, self.seconds)
        else:
            if not _monitoring_ready():  # the line tracer, which needs tracing on here
                sys.settrace(_new_frame_tracer)  # so that frames can be made to stop later
            self.watcher = threading.Thread(target=self._watch, daemon=True)
            self.watcher.start()
        state.active = True

    def disarm(self) -> None:
        state = self.state
        try:
            with state.lock:
                state.active = False
                if state.stopping is not None:  # a second disarm must not forget it
                    state.stopped = state.stopping
                state.stopping = None
            if self.injected:  # a stop sent but not yet delivered arrives here, not later
                for _ in range(1000):
                    pass
        except _Stop:
            pass
        self.done.set()
        if self.lines:
            self.lines = False
            _lines_raise(False)
        sys.settrace(self.trace)
        if self.alarm:
            signal.setitimer(signal.ITIMER_REAL, 0)
        for signum, handler in self.previous.items():
            signal.signal(signum, handler)
        self.previous.clear()


@contextmanager
def time_limit(seconds: float, stop: type[BaseException]) -> Iterator[None]:
    """Raise ``stop`` in the block once it has run ``seconds`` (``SIGALRM``: main thread only).

    The plain alarm of the course's tools and tests (the mutation tool's oracle runs, the
    bad-input walk), where the code run is the course's own or a mutant of it. A student's
    code is stopped by :class:`_Watchdog` instead, which a bare ``except:`` cannot outlast.
    The previous ``SIGALRM`` handler is put back and the timer cleared on exit.

    Examples
    --------
    >>> class Late(Exception):
    ...     pass
    >>> try:
    ...     with time_limit(0.05, Late):
    ...         while True:
    ...             pass
    ... except Late:
    ...     print("stopped")
    stopped
    """

    def ring(signum: int, frame: Any) -> None:
        raise stop

    old = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _async_raise(thread_id: int, exc: type[BaseException]) -> bool:
    """Raise ``exc`` in another thread at its next bytecode (never called with NULL: in
    CPython 3.11 clearing leaves the interpreter's pending flag set for good)."""
    try:
        set_async = ctypes.pythonapi.PyThreadState_SetAsyncExc
    except AttributeError:  # pragma: no cover - not CPython: the line tracer alone
        return False
    return set_async(ctypes.c_ulong(thread_id), ctypes.py_object(exc)) == 1


class _Capture:
    """Collect prints, writes to sys.stderr and to file descriptors 1 and 2, and warnings."""

    def __init__(self) -> None:
        self.text = io.StringIO()
        self.saved_fds: list[tuple[int, int]] = []
        self.file: Any = None

    def start(self) -> None:
        self.streams = sys.stdout, sys.stderr
        for stream in (*self.streams, sys.__stdout__, sys.__stderr__):
            _flush(stream)
        self.warnings = warnings.catch_warnings(record=True)
        self.log = self.warnings.__enter__()
        warnings.simplefilter("always")
        try:
            self.file = tempfile.TemporaryFile(mode="w+b")
            for fd in (1, 2):
                self.saved_fds.append((fd, os.dup(fd)))
                os.dup2(self.file.fileno(), fd)
        except OSError:  # no such descriptors (pythonw, some services): Python level only
            self.restore_fds()
        sys.stdout = sys.stderr = self.text

    def restore_fds(self) -> None:
        for stream in (sys.__stdout__, sys.__stderr__):
            _flush(stream)
        for fd, saved in self.saved_fds:
            os.dup2(saved, fd)
            os.close(saved)
        self.saved_fds.clear()

    def stop(self) -> str:
        sys.stdout, sys.stderr = self.streams
        self.restore_fds()
        self.warnings.__exit__(None, None, None)
        printed = self.text.getvalue()
        if self.file is not None:
            self.file.seek(0)
            printed += self.file.read().decode(errors="replace")
            self.file.close()
        lines = []
        for w in self.log:
            line = f"{w.category.__name__}: {clean(str(w.message), 300)}"
            if line not in lines:
                lines.append(line)
        return _describe_output(printed, lines)


def _flush(stream: Any) -> None:
    try:
        stream.flush()
    except Exception:  # closed or odd streams: nothing to flush
        pass


def _describe_output(printed: str, warned: list[str], limit: int = 20) -> str:
    parts = []
    if printed.strip():
        shown = printed.rstrip("\n").splitlines()
        if len(shown) > limit:
            shown = shown[:limit] + [f"... ({len(shown) - limit} more lines)"]
        parts.append("Your code printed (shown here, not in the cell's error stream):")
        parts.extend(line[:300] for line in shown)
    if warned:
        if len(warned) > limit:
            warned = warned[:limit] + [f"... ({len(warned) - limit} more warnings)"]
        parts.append("Your code warned (a warning does not cost marks, but read it):")
        parts.extend(warned)
    return "\n".join(parts)


class _Swap:
    """Temporarily replace names in the student's globals and attributes of library objects."""

    def __init__(self) -> None:
        self.undo: list[tuple[Any, str, Any, bool]] = []

    def set(self, owner: Any, name: str, value: Any, *, mapping: bool = False) -> None:
        if mapping:
            had = name in owner
            self.undo.append((owner, name, owner.get(name), had))
            owner[name] = value
        else:
            self.undo.append((owner, name, owner.__dict__.get(name), name in owner.__dict__))
            setattr(owner, name, value)

    def restore(self) -> None:
        for owner, name, old, had in reversed(self.undo):
            if isinstance(owner, dict):
                if had:
                    owner[name] = old
                else:
                    owner.pop(name, None)
            elif had:
                setattr(owner, name, old)
            else:
                delattr(owner, name)
        self.undo.clear()


def _student_value(error: BaseException, state: _State) -> tuple[str, str, Any] | None:
    """The student's returned value that ``error`` (raised in the check's code) came from."""
    if not state.returned:
        return None
    values = state.returned
    if isinstance(error, AttributeError):
        obj = getattr(error, "obj", None)
        for record in reversed(values):
            if record[2] is obj or (obj is None and record[2] is None and "NoneType" in str(error)):
                return record
    last = values[-1]
    if last[2] is None and "NoneType" in str(error):
        return last
    tb = error.__traceback__
    while tb is not None:
        frame = tb.tb_frame
        module = frame.f_globals.get("__name__", "")
        ours = module == "course_lib" or module.startswith("course_lib.")
        if ours:  # the failing line of the check's own code: does it use a returned value?
            line = linecache.getline(frame.f_code.co_filename, tb.tb_lineno)
            names = set(re.findall(r"[A-Za-z_]\w*", line))
            candidates = [v for k, v in frame.f_locals.items() if k in names]
        else:  # numpy or the standard library, handed a returned value
            candidates = list(frame.f_locals.values())
        for record in reversed(values):
            if record[2] is not None and any(c is record[2] for c in candidates):
                return record
        tb = tb.tb_next
    return None
