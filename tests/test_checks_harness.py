"""The check harness: strict by itself under a grader and only there, no value nbgrader reads
as a score, nothing a correct answer prints or warns reaching the cell's stderr, a time budget
per check that a bare ``except:`` cannot swallow (also in threads and on Kernel > Interrupt),
and the student's exits and wrong types reported as the student's."""

from __future__ import annotations

import inspect
import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings
from pathlib import Path

import nbformat
import numpy as np
import pytest
from nbformat.v4 import new_code_cell, new_notebook

from course_lib import checks
from course_lib.checks import CheckFailed, CheckResult, harness
from course_lib.checks.harness import Fail, as_number, call, check
from course_lib.kinematics import Arm

ROOT = Path(__file__).resolve().parents[1]
GRADER_VARIABLES = ("NBGRADER_EXECUTION", "NBGRADER_VALIDATING", checks.STRICT_ENV)


def forward(arm, alpha, beta):
    x = arm.base[0] + arm.l1 * math.cos(alpha) + arm.l2 * math.cos(alpha - beta)
    y = arm.base[1] + arm.l1 * math.sin(alpha) + arm.l2 * math.sin(alpha - beta)
    return x, y


def stub(*args):
    raise NotImplementedError()


#: A check written with the harness, as an instructor would (the course's own exercise
#: checks are tested in test_checks.py); also run inside a kernel below.
TIP_CHECK = """
from course_lib.checks.harness import Fail, as_point, call, check, close
from course_lib.kinematics import Arm


@check("tip")
def check_tip(forward):
    arm = Arm(2.0, 1.0, base=(1.0, 1.0))
    for a, b in [(0.0, 0.0), (0.5, 1.0), (2.0, -1.0)]:
        where = f"for alpha = {a}, beta = {b}"
        got = as_point(call(forward, "forward", where, arm, a, b), "forward", where)
        expected = arm.forward(a, b)[1]
        if not close(got, expected):
            raise Fail(f"{where} your forward returned {tuple(got)}; expected {tuple(expected)}.")
    return "your forward is right."
"""
_namespace: dict = {}
exec(TIP_CHECK, _namespace)
check_tip = _namespace["check_tip"]


def clean_env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in GRADER_VARIABLES}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env.update(extra)
    return env


def run_python(code: str, timeout: float = 60, **env: str) -> subprocess.CompletedProcess:
    """Run ``code`` in a fresh interpreter whose starting environment is ``env``."""
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        env=clean_env(**env),
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=ROOT,
    )


# --------------------------------------------------------------------------------------
# 1. Strict by itself under a grader, decided outside the student's reach
# --------------------------------------------------------------------------------------

STRICT_PROBE = """
    import os
    from course_lib import checks
    {before}
    def stub(arm, alpha, beta):
        raise NotImplementedError()
    try:
        checks.check_forward(stub)
        print("returned")
    except checks.CheckFailed:
        print("raised")
"""


@pytest.mark.parametrize(
    ("env", "expected"),
    [
        ({}, "returned"),
        ({"NBGRADER_EXECUTION": "autograde"}, "raised"),
        ({"NBGRADER_EXECUTION": "validate", "NBGRADER_VALIDATING": "1"}, "raised"),
        ({"NBGRADER_VALIDATING": "1"}, "raised"),
        ({checks.STRICT_ENV: "1"}, "raised"),
        ({checks.STRICT_ENV: "0", "NBGRADER_EXECUTION": "autograde"}, "returned"),
        ({"NBGRADER_EXECUTION": "generate_feedback"}, "returned"),
    ],
)
def test_strict_exactly_under_a_grader(env, expected):
    out = run_python(STRICT_PROBE.format(before=""), **env)
    assert out.stdout.strip() == expected, out.stderr
    assert out.stderr == ""


@pytest.mark.parametrize(
    ("env", "student", "expected"),
    [
        ({}, "os.environ['COURSE_CHECKS_STRICT'] = '1'", "returned"),
        ({}, "os.environ['NBGRADER_EXECUTION'] = 'autograde'", "returned"),
        ({"NBGRADER_EXECUTION": "autograde"}, "os.environ['COURSE_CHECKS_STRICT'] = '0'", "raised"),
        ({"NBGRADER_EXECUTION": "autograde"}, "del os.environ['NBGRADER_EXECUTION']", "raised"),
    ],
)
def test_student_code_cannot_switch_strict_mode(env, student, expected):
    out = run_python(STRICT_PROBE.format(before=student), **env)
    assert out.stdout.strip() == expected, out.stderr


def test_strict_is_decided_before_student_code_even_when_imported_late():
    # the student's cell sets the variable, and only then is course_lib imported
    code = "import os\nos.environ['COURSE_CHECKS_STRICT'] = '1'\n" + textwrap.dedent(
        STRICT_PROBE.format(before="")
    )
    out = run_python(code)
    assert out.stdout.strip() == "returned", out.stderr


def test_the_decision_rule():
    decide = harness._decide
    assert decide({}) is None
    assert decide({"NBGRADER_EXECUTION": "autograde"}) == "nbgrader autograde"
    assert decide({"NBGRADER_EXECUTION": " Validate "}) == "nbgrader validate"
    assert decide({"COURSE_CHECKS_STRICT": "yes"}) == "COURSE_CHECKS_STRICT=yes"
    assert decide({"COURSE_CHECKS_STRICT": "off", "NBGRADER_VALIDATING": "1"}) is None
    assert decide({"COURSE_CHECKS_STRICT": "", "NBGRADER_VALIDATING": "1"}) == "nbgrader validate"


def test_outside_a_grader_a_check_never_raises_even_on_a_check_bug():
    @check("broken")
    def check_broken(answer):
        return {}["missing"]  # a bug in the check, not in the answer

    assert not harness.strict()
    result = check_broken(lambda: None)
    assert result.state == "failed" and "bug in course_lib" in result.message


# --------------------------------------------------------------------------------------
# 2. No value nbgrader reads as a score; 3. no stderr from a correct answer (in a kernel)
# --------------------------------------------------------------------------------------

NOISY_FORWARD = """
import math, os, sys, warnings
import numpy as np

def forward(arm, alpha, beta):
    warnings.warn("this way is deprecated", DeprecationWarning)
    print("tip for", round(alpha, 3), file=sys.stderr)
    os.write(2, b"straight to fd 2\\n")
    np.row_stack if hasattr(np, "row_stack") else None
    x = arm.base[0] + arm.l1 * math.cos(alpha) + arm.l2 * math.cos(alpha - beta)
    y = arm.base[1] + arm.l1 * math.sin(alpha) + arm.l2 * math.sin(alpha - beta)
    return x, y

def stub(arm, alpha, beta):
    raise NotImplementedError()
"""


def run_notebook(cells: list[str], env: dict[str, str], tmp_path: Path) -> nbformat.NotebookNode:
    from nbclient import NotebookClient

    nb = new_notebook(cells=[new_code_cell(c) for c in cells])
    old = dict(os.environ)
    os.environ.clear()
    os.environ.update(clean_env(**env))
    try:
        NotebookClient(
            nb,
            kernel_name="python3",
            timeout=120,
            allow_errors=True,
            resources={"metadata": {"path": str(tmp_path)}},
        ).execute()
    finally:
        os.environ.clear()
        os.environ.update(old)
    return nb


def test_in_a_kernel_a_check_shows_display_data_and_nothing_on_stderr(tmp_path):
    nb = run_notebook(
        [
            TIP_CHECK,
            NOISY_FORWARD,
            "check_tip(forward)",
            "check_tip(stub)",
        ],
        {},
        tmp_path,
    )
    for cell in nb.cells:
        assert not [o for o in cell.outputs if o.output_type == "error"], cell.outputs
    for cell in nb.cells[2:]:
        kinds = [o.output_type for o in cell.outputs]
        assert kinds == ["display_data"], cell.outputs  # no execute_result, no stderr stream
        assert "text/html" in cell.outputs[0].data
    passed = nb.cells[2].outputs[0].data["text/plain"]
    assert passed.startswith("[tip] Correct")
    assert "DeprecationWarning: this way is deprecated" in passed
    assert "tip for" in passed and "straight to fd 2" in passed
    assert "course-check-output" in nb.cells[2].outputs[0].data["text/html"]
    assert "Not attempted yet" in nb.cells[3].outputs[0].data["text/plain"]


def test_under_nbgrader_autograde_a_kernel_fails_only_the_cells_that_do_not_pass(tmp_path):
    nb = run_notebook(
        [
            TIP_CHECK,
            NOISY_FORWARD,
            "import os\nos.environ['COURSE_CHECKS_STRICT'] = '0'",  # the student tries
            "check_tip(forward)",
            "check_tip(stub)",
        ],
        {"NBGRADER_EXECUTION": "autograde"},
        tmp_path,
    )
    good, bad = nb.cells[3], nb.cells[4]
    assert [o.output_type for o in good.outputs] == ["display_data"]
    (error,) = [o for o in bad.outputs if o.output_type == "error"]
    assert error.ename == "CheckFailed" and "Not attempted yet" in error.evalue
    assert not [o for o in bad.outputs if o.output_type == "stream"]


def test_the_result_still_has_its_attributes_and_a_display_hook():
    r = check_tip(forward)
    assert (r.passed, r.state, r.output) == (True, "passed", "")
    assert callable(r._ipython_display_)


# --------------------------------------------------------------------------------------
# 3. Prints, stderr, file-descriptor writes and warnings go into the verdict
# --------------------------------------------------------------------------------------


def test_output_of_the_students_code_is_captured_into_the_verdict(capfd):
    def noisy_forward(arm, alpha, beta):
        print("hello from stdout")
        print("hello from stderr", file=sys.stderr)
        os.write(2, b"raw fd 2\n")
        warnings.warn("old spelling", DeprecationWarning, stacklevel=1)
        warnings.warn("careful", UserWarning, stacklevel=1)
        return forward(arm, alpha, beta)

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning that escaped would now raise
        result = check_tip(noisy_forward)
    out, err = capfd.readouterr()
    assert (out, err) == ("", "")
    assert result.passed, result
    for text in ("hello from stdout", "hello from stderr", "raw fd 2"):
        assert text in result.output
    assert "DeprecationWarning: old spelling" in result.output
    assert "UserWarning: careful" in result.output
    assert result.output.count("old spelling") == 1  # once, not once per call
    assert "old spelling" in str(result) and "course-check-output" in result._repr_html_()
    assert sys.stdout is not None and sys.stderr is not None
    print("after")
    assert capfd.readouterr().out == "after\n"


def test_a_failing_noisy_answer_still_fails_with_its_output(capfd):
    def noisy_wrong(arm, alpha, beta):
        print("trying")
        return 0.0, 0.0

    result = check_tip(noisy_wrong)
    assert result.state == "failed" and "trying" in result.output
    assert capfd.readouterr() == ("", "")


def test_the_checks_own_warnings_do_not_reach_stderr(capfd):
    @check("odd")
    def check_odd(answer):
        call(answer, "odd", "when called")
        warnings.warn("internal", RuntimeWarning, stacklevel=1)
        return "fine."

    assert check_odd(lambda: 1).passed
    assert capfd.readouterr().err == ""


# --------------------------------------------------------------------------------------
# 4. A time budget per check that cannot be swallowed, in threads, and Kernel > Interrupt
# --------------------------------------------------------------------------------------


def test_the_time_budget_is_per_check_not_per_call():
    @check("slowish", time_limit=0.5)
    def check_slowish(answer):
        for i in range(40):  # 40 calls of 0.05 s: each is short, together 2 s
            call(answer, "slowish", f"for i = {i}", i)
        return "done."

    result = check_slowish(lambda i: time.sleep(0.05))
    assert result.state == "failed"
    assert "did not finish within 0.5 s" in result.message


def test_the_module_time_limit_is_read_when_the_check_runs(monkeypatch):
    monkeypatch.setattr(harness, "TIME_LIMIT", 0.3)

    def forever(arm, alpha, beta):
        while True:
            pass

    result = check_tip(forever)
    assert "did not finish within 0.3 s" in result.message


SWALLOWER = """
    import signal, sys, threading, time
    from course_lib.checks import _sandbox, harness
    {mechanism}

    def swallow(*args):  # bare excepts, nested: each swallows one stop
        while True:
            try:
                while True:
                    try:
                        while True:
                            time.sleep(0.001)
                    except:  # noqa: E722 - the student's bare except
                        pass
            except:  # noqa: E722
                pass

    @harness.check("swallow", time_limit={limit})
    def check_swallow(answer):
        harness.call(answer, "swallow", "when called")
        return "finished."

    def swallow_once(*args):  # one bare except in a loop
        while True:
            try:
                while True:
                    time.sleep(0.001)
            except:  # noqa: E722
                pass

    {run}
    print(result.state, "|", result.message)
    print(signal.getitimer(signal.ITIMER_REAL)[0], sys.gettrace())
"""


#: Every line of a stopped call raises through ``sys.monitoring`` (Python 3.12 and later) or,
#: without it, through the line tracer; both are tested wherever they can run.
MECHANISMS = [
    pytest.param("", id="default"),
    pytest.param("_sandbox._MONITORING = None", id="line-tracer"),
    # a debugger or profiler holds the tool ids the harness would take: the line tracer
    pytest.param(
        "[sys.monitoring.use_tool_id(t, 'someone else') for t in (3, 4)]", id="tool-ids-taken"
    ),
]


@pytest.fixture(params=MECHANISMS)
def swallower(request):
    """SWALLOWER, with the stopping mechanism of this parameter."""
    if "_MONITORING" not in request.param and getattr(sys, "monitoring", None) is None:
        pytest.skip("no sys.monitoring on this Python: the line tracer is the default")
    return SWALLOWER.replace("{mechanism}", request.param)


def test_a_bare_except_in_a_loop_cannot_swallow_the_time_limit(swallower):
    code = swallower.format(limit=0.5, run="result = check_swallow(swallow)")
    out = run_python(code, timeout=120)  # a harness that cannot stop it times out here
    lines = out.stdout.splitlines()
    assert lines[0].startswith("failed | Your swallow did not finish within 0.5 s"), out
    assert lines[1] == "0.0 None"  # the alarm disarmed, the tracer removed


@pytest.mark.parametrize("loop", ["swallow_once", "swallow"])
def test_a_check_outside_the_main_thread_has_its_time_limit_too(swallower, loop):
    run = textwrap.indent(
        textwrap.dedent(f"""
        box = []
        worker = threading.Thread(
            target=lambda: box.append(check_swallow({loop})), daemon=True
        )
        worker.start()
        worker.join(15)
        assert not worker.is_alive(), "the check in a thread never stopped"
        result = box[0]
        """),
        "    ",
    )
    out = run_python(swallower.format(limit=0.5, run=run.strip()), timeout=120)
    assert "failed | Your swallow did not finish within 0.5 s" in out.stdout, out


def test_a_plain_loop_in_a_thread_is_stopped():
    def forever(arm, alpha, beta):
        while True:
            pass

    box: list[CheckResult] = []
    worker = threading.Thread(
        target=lambda: box.append(check("loop", time_limit=0.3)(_call_once)(forever)),
        daemon=True,
    )
    worker.start()
    worker.join(10)
    assert not worker.is_alive()
    assert box[0].state == "failed" and "did not finish within 0.3 s" in box[0].message


def _call_once(answer):
    call(answer, "loop", "for the first arm", Arm(1, 1), 0.0, 0.0)
    return "finished."


def test_kernel_interrupt_stops_a_student_loop_with_a_bare_except(swallower):
    # The interrupt comes once the student's function runs, not after a fixed wait.
    run = """
    started = threading.Event()
    def marked(*args):
        started.set()
        return swallow(*args)
    def interrupt():
        started.wait(60)
        time.sleep(0.2)
        import os
        os.kill(os.getpid(), signal.SIGINT)
    threading.Thread(target=interrupt, daemon=True).start()
    result = check_swallow(marked)
    """
    code = swallower.format(limit=60, run=textwrap.dedent(run).strip().replace("\n", "\n    "))
    out = run_python(code, timeout=120)
    assert "failed | The check was stopped (Kernel > Interrupt)" in out.stdout, out
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_whatever_leaves_the_call_during_a_stop_is_reported_as_the_stop():
    # Seen in CI: the repeated stop of Kernel > Interrupt can end in a RecursionError that
    # leaves the student's call instead of the stop itself; the verdict must still say the
    # check was stopped, not "your swallow raised RecursionError".
    from course_lib.checks import _running, _sandbox, harness

    for stop, words in (
        (_sandbox._Interrupted, "Kernel > Interrupt"),
        (_sandbox._OutOfTime, "did not finish"),
    ):
        state = _sandbox._State(60.0)
        watchdog = _sandbox._Watchdog(state, 60.0)
        state.active, state.stopping = True, stop
        watchdog.disarm()  # the student's call has ended while the stop was under way
        watchdog.disarm()  # and again, as call() does when the first disarm was interrupted
        with pytest.raises(harness.Fail, match=words):
            _running._verdict_of(
                RecursionError("maximum recursion depth"), None, "swallow", "", state
            )
        # and the next call of the same check is judged on its own
        with pytest.raises(harness.Fail, match="raised ValueError"):
            _running._verdict_of(ValueError("x"), None, "swallow", "", state)


def test_after_a_check_the_process_state_is_restored():
    handlers = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGALRM)
    streams, trace = (sys.stdout, sys.stderr), sys.gettrace()

    def slow(arm, alpha, beta):
        given_up = time.monotonic() + 5  # so that a harness without the stop cannot hang
        while time.monotonic() < given_up:
            try:
                time.sleep(0.01)
            except BaseException:
                pass

    assert check("loop", time_limit=0.2)(_call_once)(slow).state == "failed"
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGALRM)) == handlers
    assert (sys.stdout, sys.stderr) == streams and sys.gettrace() is trace
    assert signal.getitimer(signal.ITIMER_REAL)[0] == 0
    assert check_tip(forward).passed  # and the next check runs normally


# --------------------------------------------------------------------------------------
# 4. Exits and wrong types are the student's
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("raise_it", "name"),
    [
        (lambda: sys.exit(), "SystemExit"),
        (lambda: sys.exit(3), "SystemExit"),
        (lambda: exit(), "SystemExit"),
        (lambda: (_ for _ in ()).throw(KeyboardInterrupt), "KeyboardInterrupt"),
        (lambda: (_ for _ in ()).throw(GeneratorExit), "GeneratorExit"),
    ],
)
def test_exits_from_student_code_are_reported_as_the_students(raise_it, name):
    def answer(arm, alpha, beta):
        raise_it()

    result = check_tip(answer)
    assert result.state == "failed"
    assert f"Your forward raised {name}" in result.message
    assert "bug in course_lib" not in result.message


def test_a_wrong_type_returned_is_the_students_slip_not_a_course_lib_bug():
    pytest.importorskip("course_lib.scenarios")

    def better_planner(scenario):
        return np.array(["descent", "wavefront"])

    result = checks.check_better_planner(better_planner)
    assert result.state == "failed"
    assert "bug in course_lib" not in result.message
    assert "better_planner returned" in result.message


@pytest.mark.parametrize(
    "value",
    [np.array([1.0, 2.0]), {"x": 1}, None, object()],
    ids=["array", "dict", "None", "object"],
)
def test_a_check_that_trips_over_a_returned_value_blames_the_value(value):
    @check("planner")
    def check_planner(planner):
        got = call(planner, "planner", "for PATH_1")
        if got.path.shape[1] != 2:  # AttributeError on anything but the expected result
            raise Fail("wrong shape.")
        return "fine."

    result = check_planner(lambda: value)
    assert result.state == "failed"
    assert "bug in course_lib" not in result.message
    assert "Your planner returned" in result.message and "for PATH_1" in result.message


def test_a_real_bug_in_a_check_is_still_called_one():
    @check("buggy")
    def check_buggy(answer):
        got = as_number(call(answer, "buggy", "for x = 1", 1.0), "buggy", "for x = 1")
        reference = np.zeros(2)
        return f"{got + reference[5]}"  # IndexError in the check's own reference

    result = check_buggy(lambda x: 2 * x)
    assert "bug in course_lib" in result.message


# --------------------------------------------------------------------------------------
# Graded on its own; forbidden library calls; the decorator's signature
# --------------------------------------------------------------------------------------


def test_helpers_stand_in_for_the_students_earlier_answers():
    namespace: dict = {}
    exec(  # the student's notebook: a stub helper and a correct function that uses it
        "def helper(x):\n    raise NotImplementedError()\n"
        "def answer(x):\n    return helper(x) + 1\n",
        namespace,
    )

    @check("answer")
    def check_answer(answer):
        got = call(answer, "answer", "for x = 1", 1, helpers={"helper": lambda x: 2 * x})
        if got != 3:
            raise Fail("wrong.")
        return "right."

    assert check_answer(namespace["answer"]).passed
    assert namespace["helper"].__name__ == "helper"  # put back afterwards
    assert call(lambda: 1, "f", "x") == 1


def test_a_forbidden_library_call_fails_with_a_sentence():
    def lazy_forward(arm, alpha, beta):
        return tuple(arm.forward(alpha, beta)[1])

    @check("forward")
    def check_own_forward(answer):
        arm = Arm(2.0, 1.0)
        where = "for alpha = beta = 0"
        got = call(answer, "forward", where, arm, 0.0, 0.0, forbidden=[(Arm, "forward")])
        if not np.allclose(got, (3.0, 0.0)):
            raise Fail("wrong.")
        return "right."

    result = check_own_forward(lazy_forward)
    assert result.state == "failed"
    assert "calls `Arm.forward`" in result.message and "yourself" in result.message
    assert check_own_forward(forward).passed
    assert Arm(2.0, 1.0).forward(0.0, 0.0)[1][0] == 3.0  # put back


def test_a_forbidden_call_inside_a_bare_except_is_still_refused():
    def sly_forward(arm, alpha, beta):
        try:
            return tuple(arm.forward(alpha, beta)[1])
        except:  # noqa: E722 - the slip under test: hide whatever the library call raises
            return (3.0, 0.0)

    @check("forward")
    def check_own_forward(answer):
        where = "for alpha = beta = 0"
        got = call(answer, "forward", where, Arm(2.0, 1.0), 0.0, 0.0, forbidden=[(Arm, "forward")])
        if not np.allclose(got, (3.0, 0.0)):
            raise Fail("wrong.")
        return "right."

    result = check_own_forward(sly_forward)
    assert result.state == "failed" and "calls `Arm.forward`" in result.message, result.message


def test_a_decorated_check_says_it_returns_a_check_result():
    for name in checks.__all__:
        if name.startswith("check_"):
            sig = inspect.signature(getattr(checks, name))
            assert sig.return_annotation is CheckResult, name
    assert checks.check_forward.__annotations__["return"] == "CheckResult"


def test_strict_failure_carries_the_result(monkeypatch):
    monkeypatch.setattr(harness, "_STRICT_REASON", "COURSE_CHECKS_STRICT=1")
    with pytest.raises(CheckFailed) as info:
        check_tip(stub)
    assert info.value.result.state == "todo"
    assert info.value._render_traceback_() == [f"CheckFailed: {info.value.result}"]


def test_a_check_in_the_main_thread_after_one_in_a_thread_still_stops():
    code = """
        import threading, time
        from course_lib.checks.harness import call, check

        def once(answer):
            call(answer, "loop", "when called")
            return "finished."

        def forever():
            while True:
                pass

        box = []
        worker = threading.Thread(
            target=lambda: box.append(check("loop", time_limit=0.3)(once)(forever)), daemon=True
        )
        worker.start()
        worker.join(10)
        print(box[0].state)
        print(check("loop", time_limit=0.3)(once)(lambda: time.sleep(5)).state)
        print(check("loop", time_limit=0.3)(once)(forever).state)
    """
    out = run_python(code, timeout=120)
    assert out.stdout.split() == ["failed", "failed", "failed"], out


def test_kernel_interrupt_in_a_real_kernel_stops_the_check_and_the_kernel_goes_on(tmp_path):
    # What a student does: a check of a function stuck in nested bare excepts, then
    # Kernel > Interrupt. The verdict says so, and the next cell runs. The interrupt is
    # sent once the student's function is running (it leaves a mark): a fixed wait raced
    # the imports on a loaded machine, and an interrupt during an import is not a check's.
    jupyter_client = pytest.importorskip("jupyter_client")
    km, kc = jupyter_client.manager.start_new_kernel(
        kernel_name="python3", env=clean_env(), cwd=str(ROOT)
    )
    mark = tmp_path / "running"
    try:
        setup = SWALLOWER.replace("{mechanism}", "").format(limit=60, run="")
        setup = textwrap.dedent(setup).split("\nprint(result.state")[0]
        setup += (
            "\ndef marked(*args):\n"
            f"    open({str(mark)!r}, 'w').close()\n"
            "    return swallow(*args)\n"
        )
        reply = kc.execute_interactive(setup, timeout=120)
        assert reply["content"]["status"] == "ok", reply["content"]
        msg_id = kc.execute("check_swallow(marked)")  # the verdict is shown
        deadline = time.monotonic() + 60
        while not mark.exists():
            assert time.monotonic() < deadline, "the student's function never started"
            time.sleep(0.05)
        time.sleep(0.3)  # well inside the loops
        km.interrupt_kernel()
        shown = []
        while True:
            msg = kc.get_iopub_msg(timeout=60)
            if msg["parent_header"].get("msg_id") != msg_id:
                continue
            if msg["msg_type"] == "display_data":
                shown.append(msg["content"]["data"]["text/plain"])
            if msg["msg_type"] == "status" and msg["content"]["execution_state"] == "idle":
                break
        assert any("The check was stopped (Kernel > Interrupt)" in s for s in shown), shown
        printed: list[str] = []

        def hook(msg):
            if msg["msg_type"] == "stream":
                printed.append(msg["content"]["text"])

        reply = kc.execute_interactive(
            "import sys; print(sys.gettrace())", timeout=30, output_hook=hook
        )
        assert reply["content"]["status"] == "ok"
        assert "".join(printed).strip() == "None"  # no tracer left behind
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)


def test_one_way_to_forbid_a_call_in_either_spelling():
    from course_lib.checks import common

    def lazy(arm, alpha, beta):
        return arm.forward(alpha, beta)[1]

    messages = []
    for forbidden in (["Arm.forward"], [(Arm, "forward")]):
        with pytest.raises(Fail) as info:
            call(lazy, "forward", "for a test arm", Arm(1, 1), 0.0, 0.0, forbidden=forbidden)
        messages.append(str(info.value))
    with pytest.raises(Fail) as info:
        common.run(
            lazy, "forward", "for a test arm", Arm(1, 1), 0.0, 0.0, forbidden=["Arm.forward"]
        )
    messages.append(str(info.value))
    assert len(set(messages)) == 1, messages
    assert "calls `Arm.forward` for a test arm" in messages[0]
    assert common.forbidding is harness.forbidding and common.reference is harness.reference
    # a pair lets the library call it; a spelling counts every call but a course reference's
    from course_lib.checks.harness import forbidding, reference

    with forbidding([(Arm, "forward")], None) as used:
        Arm(1, 1).inverse(1.0, 1.0)  # the library's own use, if any, is not the student's
        reference(lambda: Arm(1, 1).forward(0.0, 0.0))()
    assert used == []


# -- the check author's words are validated; the student's values are still verdicts ---------


@pytest.mark.parametrize(
    ("args", "error", "named"),
    [
        ((None, "passed", "Right."), TypeError, "name"),
        (("", "passed", "Right."), ValueError, "name"),
        (("f", "passed", 3), TypeError, "message"),
        (("f", "passed", ""), ValueError, "message"),
        (("f", "passed", "Right.", None), TypeError, "output"),
        (("f", "passed", "Right.", True), TypeError, "output"),
    ],
)
def test_a_check_result_refuses_words_that_are_not_a_sentence(args, error, named):
    with pytest.raises(error, match=rf"^{named} must be"):
        CheckResult(*args)


def test_a_check_result_may_have_no_output():
    assert CheckResult("f", "passed", "Right.", "").output == ""


def test_a_check_with_a_name_that_is_not_a_str_is_refused_when_decorated():
    with pytest.raises(TypeError, match="^name must be a str"):
        check(3)  # type: ignore[arg-type]


def test_a_fail_without_a_sentence_is_still_a_verdict():
    @check("silent")
    def check_silent(answer):
        raise Fail()

    result = check_silent(1)
    assert result.state == "failed"
    assert "without saying why" in result.message and "bug in course_lib" in result.message


@pytest.mark.parametrize(
    "judge", [harness.plain, harness.as_point, harness.as_number, harness.as_bool]
)
@pytest.mark.parametrize(("argument", "bad"), [("fname", None), ("where", 3), ("fname", "")])
def test_the_judges_refuse_the_check_authors_bad_words(judge, argument, bad):
    args = {"value": 1.0, "fname": "f", "where": "for x = 1", argument: bad}
    with pytest.raises((TypeError, ValueError), match=rf"^{argument} must be"):
        judge(**args)


def test_need_function_refuses_a_bad_fname_and_judges_a_bad_answer():
    with pytest.raises(TypeError, match="^fname must be a str"):
        harness.need_function(len, None)  # type: ignore[arg-type]
    with pytest.raises(Fail, match="pass your function itself"):
        harness.need_function(3.5, "forward")


@pytest.mark.parametrize(
    ("judge", "value"),
    [
        (harness.as_number, "1"),
        (harness.as_number, float("nan")),
        (harness.as_number, True),
        (harness.as_point, (1.0, float("inf"))),
        (harness.as_point, None),
        (harness.as_bool, 1),
    ],
)
def test_a_students_bad_value_is_still_a_fail_not_an_error(judge, value):
    with pytest.raises(Fail, match="^your f returned"):
        judge(value, "f", "for x = 1")


@pytest.mark.parametrize(("argument", "bad"), [("fname", None), ("where", ""), ("where", 1.0)])
def test_call_refuses_the_check_authors_bad_words_but_judges_the_students_fn(argument, bad):
    args = {"fname": "f", "where": "for x = 1", argument: bad}
    with pytest.raises((TypeError, ValueError), match=rf"^{argument} must be"):
        call(lambda: 1.0, args["fname"], args["where"])
    with pytest.raises(Fail, match="^your f raised TypeError"):
        call(None, "f", "for x = 1")  # the student passed no function: a verdict


def test_reference_refuses_what_is_not_a_function():
    with pytest.raises(TypeError, match="^fn must be a function"):
        harness.reference(None)  # type: ignore[arg-type]
    assert harness.reference(len)("abc") == 3


def test_time_limit_stops_the_block_and_puts_the_alarm_back():
    # the plain alarm of the mutation tool and the bad-input walk (one helper for both)
    from course_lib.checks._sandbox import time_limit

    class Late(Exception):
        pass

    def before(signum, frame):  # pragma: no cover - never rings
        raise AssertionError("the earlier handler rang")

    old = signal.signal(signal.SIGALRM, before)
    try:
        began = time.monotonic()
        with pytest.raises(Late):
            with time_limit(0.05, Late):
                while time.monotonic() - began < 5:
                    # a call in the loop: on Python 3.13 an exception a signal handler raises
                    # while a tight loop's condition is evaluated can escape every try and
                    # with round it (python/cpython#130279; about half the runs here)
                    time.sleep(0.001)
        assert time.monotonic() - began < 2
        assert signal.getsignal(signal.SIGALRM) is before
        assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
        with time_limit(5.0, Late):  # a block that ends in time: nothing raised, timer cleared
            pass
        assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
        assert signal.getsignal(signal.SIGALRM) is before
    finally:
        signal.signal(signal.SIGALRM, old)


def test_the_harness_exports_its_toolkit_as_its_own():
    # the toolkit's machinery sits in private modules beside the harness (issue 21); each
    # public name is still the harness's: imported from it, shown and pickled as its own,
    # and the harness's __all__ lists every one of them exactly once
    import pickle

    assert len(harness.__all__) == len(set(harness.__all__)) == 27
    for name in harness.__all__:
        obj = getattr(harness, name)
        if callable(obj) and not isinstance(obj, type(harness.Target)):
            assert obj.__module__ == "course_lib.checks.harness", name
            assert pickle.loads(pickle.dumps(obj)) is obj, name
    assert str(harness.plain.__code__.co_filename).endswith("_values.py")
    result = CheckResult("forward", "passed", "Correct.")
    assert pickle.loads(pickle.dumps(result)) == result


def test_a_stop_is_never_raised_in_the_harness_machinery():
    # a stop deferred out of the harness's own frames (its cleanup) must cover the modules
    # that hold that machinery beside harness.py, the spies and the guarded call included
    import os

    from course_lib.checks import _forbid, _running, _sandbox

    for module in (harness, _forbid, _running, _sandbox):
        assert os.path.abspath(module.__file__) in {
            os.path.abspath(f) for f in _sandbox._SAFE_FILES
        }, module.__name__
