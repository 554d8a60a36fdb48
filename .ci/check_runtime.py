"""CI: the lean runtime install imports every module from site-packages, without test tools."""

import importlib.util
import pathlib

import course_lib
import course_lib.checks
import course_lib.plotting
import course_lib.release
import course_lib.widgets  # noqa: F401

where = pathlib.Path(course_lib.__file__).parent
assert "site-packages" in where.parts, f"course_lib imported from {where}, not site-packages"
tools = ("pytest", "nbval", "hypothesis", "ruff", "playwright")
extra = [m for m in tools if importlib.util.find_spec(m) is not None]
assert not extra, f"test tools in the runtime install: {extra}"
print(f"runtime install: course_lib from {where}, no test tools")
