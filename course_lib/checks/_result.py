"""The verdict of a check and the two exceptions of its body (the private half of
:mod:`course_lib.checks.harness`, which exports them: a check author imports them from there).

:class:`CheckResult` is what a check returns and how a notebook shows it; :class:`CheckFailed`
is what a check that did not pass raises under a grader; a body raises :class:`Fail` with its
sentence, and :func:`~course_lib.checks.harness.call` raises :class:`Todo` on the stub.
"""

from __future__ import annotations

import html
import re
from dataclasses import dataclass
from typing import Any

from .._validate import instance

_LABELS = {"passed": "Correct", "failed": "Not right yet", "todo": "Not attempted yet"}
_STYLE = {  # border, background, symbol
    "passed": ("#2e7d32", "#e8f5e9", "&#10004;"),
    "failed": ("#c62828", "#ffebee", "&#10008;"),
    "todo": ("#6d6d6d", "#f3f3f3", "&#9998;"),
}


class CheckFailed(AssertionError):
    """Raised by a check that did not pass, in strict mode or by ``assert_passed``.

    IPython shows only the message (no traceback into ``course_lib``).
    """

    def __init__(self, result: CheckResult) -> None:
        super().__init__(str(result))
        self.result = result

    def _render_traceback_(self) -> list[str]:  # IPython's hook for a custom traceback
        return [f"CheckFailed: {self.result}"]


def _text(name: str, value: Any, *, empty: bool = False) -> str:
    """``value`` if it is a ``str`` (non-empty unless ``empty``), else an error naming
    ``name``: the check author's words (a name, a message, an input), never a student's."""
    instance(name, value, str, "a str")
    if not value and not empty:
        raise ValueError(f"{name} must be a non-empty str, got ''")
    return value


@dataclass(frozen=True)
class CheckResult:
    """The verdict of one check.

    Attributes
    ----------
    name : str
        The exercise, e.g. ``"forward"``.
    state : {"passed", "failed", "todo"}
        ``"todo"``: the student's function still raises ``NotImplementedError``.
    message : str
        The explanation, one or two sentences.
    output : str
        What the student's code printed or warned during the check ("" if nothing).

    Examples
    --------
    >>> r = CheckResult("forward", "failed", "for alpha = 30° ... expected (1, 2).")
    >>> r.passed, r.state
    (False, 'failed')
    >>> print(r)
    [forward] Not right yet: for alpha = 30° ... expected (1, 2).
    """

    name: str
    state: str
    message: str
    output: str = ""

    def __post_init__(self) -> None:
        _text("name", self.name)
        _text("message", self.message)
        _text("output", self.output, empty=True)
        if self.state not in _LABELS:
            raise ValueError(f"state must be one of {sorted(_LABELS)}, got {self.state!r}")

    @property
    def passed(self) -> bool:
        """True when the answer is right."""
        return self.state == "passed"

    @property
    def label(self) -> str:
        """``"Correct"``, ``"Not right yet"`` or ``"Not attempted yet"``."""
        return _LABELS[self.state]

    def __str__(self) -> str:
        text = f"[{self.name}] {self.label}: {self.message}"
        return text + ("\n" + self.output if self.output else "")

    __repr__ = __str__

    def _repr_html_(self) -> str:
        border, background, symbol = _STYLE[self.state]
        text = html.escape(self.message, quote=False)
        text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
        output = ""
        if self.output:
            output = (
                '<pre class="course-check-output" style="margin: 0.3em 0 0 0; '
                f'white-space: pre-wrap;">{html.escape(self.output, quote=False)}</pre>'
            )
        return (
            f'<div class="course-check course-check-{self.state}" style="border-left: 4px solid '
            f'{border}; background: {background}; padding: 0.4em 0.8em; margin: 0.3em 0;">'
            f"<strong>{symbol} {self.label}</strong> (<code>{html.escape(self.name)}</code>): "
            f"{text}{output}</div>"
        )

    def _ipython_display_(self) -> None:
        # Shown as display_data: a check cell then has no execute_result, which nbgrader
        # would try to read as a score ("cannot be converted to a float").
        from IPython.display import display

        display({"text/plain": str(self), "text/html": self._repr_html_()}, raw=True)

    def assert_passed(self) -> CheckResult:
        """Raise :class:`CheckFailed` unless the check passed; return ``self`` otherwise.

        Examples
        --------
        >>> CheckResult("forward", "passed", "Correct.").assert_passed().passed
        True
        """
        if not self.passed:
            raise CheckFailed(self)
        return self


class Todo(Exception):
    """Raised (by :func:`call`) when the student's function is still the stub."""


class Fail(Exception):
    """Raise with one sentence, the hint included, when the student's answer is wrong."""


# The harness shows these classes as its own (``__module__``): the doctest finder then finds
# the class's examples there, but not its methods' (defined here): those are listed here.
__test__ = {"CheckResult.assert_passed": CheckResult.assert_passed}
