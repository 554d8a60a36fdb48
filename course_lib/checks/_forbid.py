"""Forbidden library calls: the spies of :func:`~course_lib.checks.harness.forbidding`, and
:func:`~course_lib.checks.harness.reference` that they let through (the private half of
:mod:`course_lib.checks.harness`, which exports them).
"""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from typing import Any

from .._validate import function
from ..kinematics import Arm

#: A forbidden entry point: ``(owner, attribute, how the message names it, whether the
#: library may still call it)``; the owner is a class, a module path (``"course_lib.cspace"``)
#: or None (a function of the student's notebook).
Target = tuple[Any, str, str, bool]

_EXEMPT = [0]  # > 0 while a reference of the course runs: spies let it through


def _module(path: str) -> Any:
    __import__(path)
    return sys.modules[path]


def _targets(names: Iterable[str | tuple[Any, str]]) -> tuple[Target, ...]:
    """``"Arm.forward"``, ``"course_lib.cspace:collides"``, a notebook's function name
    ``"wave_by_hand"`` (owner None), or an ``(object, attribute)`` pair -> owner, attribute,
    label, and whether the library may still call it (for a pair, as ``call`` documents)."""
    from ..geometry import Circle, Rectangle, Workspace
    from ..scenarios import Scenario

    classes = {
        "Arm": Arm,
        "Circle": Circle,
        "Rectangle": Rectangle,
        "Workspace": Workspace,
        "Scenario": Scenario,
    }
    out: list[Target] = []
    for name in names:
        if not isinstance(name, str):
            owner, attr = name
            label = f"{getattr(owner, '__name__', type(owner).__name__)}.{attr}"
            if isinstance(owner, type):
                out.append((owner, attr, label, True))
            else:  # a module: wherever it is held
                out.append((owner.__name__, attr, label, True))
        elif "." not in name and ":" not in name:  # a function of the student's notebook
            out.append((None, name, name, False))
        elif ":" in name:
            path, attr = name.split(":")
            out.append((path, attr, attr, False))
        else:
            cls, attr = name.split(".")
            out.append((classes[cls], attr, name, False))
    return tuple(out)


@contextmanager
def forbidding(
    names: Iterable[str | tuple[Any, str]], globals_: dict | None
) -> Iterator[list[str]]:
    """Replace the named entry points by spies; yield the list of those called.

    The one way a check forbids a library call (:func:`call` uses it). ``names`` are
    ``"Arm.forward"``, ``"course_lib.cspace:collides"``, a notebook's function name, or
    ``(object, attribute)`` pairs (which the library itself may still call). Module functions
    are replaced wherever ``course_lib`` (or the student's namespace ``globals_``) holds
    them, so ``from course_lib.cspace import collides`` is caught too. A spy records the call
    and then does the real work, so a student's ``try``/``except`` cannot hide it; calls made
    inside a course :func:`reference` are not counted. Everything is restored on exit.

    Examples
    --------
    >>> from course_lib.kinematics import Arm
    >>> with forbidding(["Arm.forward"], None) as used:
    ...     _ = Arm(1, 1).forward(0.0, 0.0)
    >>> used
    ['Arm.forward']
    """
    used: list[str] = []
    undo: list[tuple[Any, str, Any, bool]] = []  # (namespace, name, old value, is a dict)

    def spy(original: Callable[..., Any], label: str, library: bool) -> Callable[..., Any]:
        @functools.wraps(original)
        def spying(*args: Any, **kwargs: Any) -> Any:
            if not _EXEMPT[0] and label not in used:
                caller = sys._getframe(1).f_globals.get("__name__", "") if library else ""
                if not (caller == "course_lib" or caller.startswith("course_lib.")):
                    used.append(label)
            return original(*args, **kwargs)

        return spying

    try:
        for owner, attr, label, library in _targets(names):
            if owner is None:
                if globals_ is not None and callable(globals_.get(attr)):
                    undo.append((globals_, attr, globals_[attr], True))
                    globals_[attr] = spy(globals_[attr], label, library)
            elif isinstance(owner, str):
                try:
                    module = _module(owner)
                except ImportError:  # pragma: no cover - an optional module
                    continue
                original = getattr(module, attr, None)
                if original is None:
                    continue
                fake = spy(original, label, library)
                homes = [
                    vars(m) for n, m in list(sys.modules.items()) if n.startswith("course_lib")
                ]
                if globals_ is not None:
                    homes.append(globals_)
                for home in homes:
                    for key, value in list(home.items()):
                        if value is original:
                            undo.append((home, key, value, True))
                            home[key] = fake
            else:
                original = vars(owner)[attr]
                undo.append((owner, attr, original, False))
                setattr(owner, attr, spy(original, label, library))
        yield used
    finally:
        for home, key, value, is_dict in reversed(undo):
            if is_dict:
                home[key] = value
            else:
                setattr(home, key, value)


def reference(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Wrap a course reference so that the forbidden-call spies ignore what it calls.

    Examples
    --------
    >>> from course_lib.kinematics import Arm
    >>> with forbidding(["Arm.forward"], None) as used:
    ...     _ = reference(lambda: Arm(1, 1).forward(0.0, 0.0))()
    >>> used
    []
    """
    function("fn", fn, "a function (the course's reference)")

    @functools.wraps(fn)
    def exempt(*args: Any, **kwargs: Any) -> Any:
        _EXEMPT[0] += 1
        try:
            return fn(*args, **kwargs)
        finally:
            _EXEMPT[0] -= 1

    exempt.course_reference = True  # type: ignore[attr-defined]
    return exempt
