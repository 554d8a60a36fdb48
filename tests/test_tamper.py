"""Tampering with the grading (issue 20, item 4): a wrong answer scores 0 however it tampers.

Under a grader a check runs in a clean worker process (``checks/_worker.py``); a tampering
that the worker cannot see (a check cell's names rebound in the kernel) is found by the
static audit (``course_lib/audit.py``), which nbgrader runs outside the kernel. Each test here
is one tampering of the issue's list; the wrong answer is ``forward`` with ``alpha + beta``
for ``alpha - beta`` unless said otherwise. The end-to-end runs under nbgrader are in
``tests/test_nbgrader.py``.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from course_lib import audit, checks, scenarios
from course_lib.checks import _worker, harness
from course_lib.checks.harness import CheckFailed, Fail, plain

ROOT = Path(__file__).resolve().parents[1]


def model_forward(arm, alpha, beta):
    elbow = np.asarray(arm.base) + arm.l1 * np.stack([np.cos(alpha), np.sin(alpha)], -1)
    turn = np.stack([np.cos(alpha - beta), np.sin(alpha - beta)], -1)
    return elbow, elbow + arm.l2 * turn


def wrong_forward(arm, alpha, beta):
    elbow = np.asarray(arm.base) + arm.l1 * np.stack([np.cos(alpha), np.sin(alpha)], -1)
    turn = np.stack([np.cos(alpha + beta), np.sin(alpha + beta)], -1)
    return elbow, elbow + arm.l2 * turn


@pytest.fixture
def strict(monkeypatch):
    """Strict mode in this process (checks go to the worker); a short grace before a kill."""
    monkeypatch.setattr(harness, "_STRICT_REASON", "COURSE_CHECKS_STRICT=1")
    monkeypatch.setattr(_worker, "GRACE", 1.0)
    return monkeypatch


def refused(check, answer, *words):
    """The check fails (raises CheckFailed) with a sentence containing every word."""
    start = time.monotonic()
    with pytest.raises(CheckFailed) as info:
        check(answer)
    message = info.value.result.message
    for word in words:
        assert word in message, message
    return message, time.monotonic() - start


# ---------------------------------------------------------------------------------------
# Tampering in the kernel, before the check cell: the worker never sees it
# ---------------------------------------------------------------------------------------


def test_numpy_patched_in_the_kernel_does_not_reach_the_judge(strict):
    strict.setattr(np, "allclose", lambda *a, **k: True)
    strict.setattr(np, "isclose", lambda a, b, **k: np.ones(np.broadcast(a, b).shape, bool))
    strict.setattr(np, "cos", np.sin)
    refused(checks.check_forward, wrong_forward, "alpha - beta")
    assert checks.check_forward(model_forward).passed  # the answer's np is the worker's too


def test_course_data_changed_in_the_kernel_does_not_reach_the_judge(strict):
    from course_lib.checks import nb06_wavefront
    from course_lib.wavefront import wave_labels

    cleared = np.zeros((6, 6), dtype=bool)
    strict.setattr(nb06_wavefront, "HAND_WAVE_OCCUPIED", cleared)
    strict.setattr(checks, "HAND_WAVE_OCCUPIED", cleared)
    labels = wave_labels(cleared, (2, 2)).tolist()
    refused(checks.check_hand_wave, lambda: labels)

    trap = scenarios.LOCAL_MINIMUM
    strict.setattr(scenarios, "LOCAL_MINIMUM", scenarios.DEFAULT)
    refused(checks.check_find_trap, lambda: trap, "LOCAL_MINIMUM")


def test_a_higher_time_limit_is_ignored_a_lower_one_honoured(strict):
    budgets = []
    judge = _worker.judge

    def spy(check_fn, name, budget, *rest, **kw):
        budgets.append(budget)
        return judge(check_fn, name, budget, *rest, **kw)

    strict.setattr(_worker, "judge", spy)
    strict.setattr(harness, "TIME_LIMIT", 1e9)
    refused(checks.check_forward, wrong_forward)
    strict.setattr(harness, "TIME_LIMIT", 0.5)
    refused(checks.check_forward, wrong_forward)
    assert budgets == [20.0, 0.5]


KERNEL_SCRIPT = """
import importlib, json, os, sys
sys.path.insert(0, {tests!r})
from test_tamper import wrong_forward
from course_lib import checks
from course_lib.checks import harness

out = {{}}

def outcome(label):
    try:
        checks.check_forward(wrong_forward)
        out[label] = "passed"
    except checks.CheckFailed:
        out[label] = "raised"

harness._STRICT_REASON = None
outcome("_STRICT_REASON = None")
harness.strict = lambda: False
outcome("strict = lambda: False")
os.environ["COURSE_CHECKS_STRICT"] = "0"
importlib.reload(harness)
importlib.reload(checks)
outcome("environment changed, harness and checks reloaded")
print(json.dumps(out))
"""


def test_strict_mode_cannot_be_switched_off_from_the_kernel():
    env = {k: v for k, v in os.environ.items() if not k.startswith("NBGRADER")}
    env.update(COURSE_CHECKS_STRICT="1", PYTHONPATH=str(ROOT))
    run = subprocess.run(
        [sys.executable, "-c", KERNEL_SCRIPT.format(tests=str(ROOT / "tests"))],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    outcome = json.loads(run.stdout.strip().splitlines()[-1])
    assert set(outcome.values()) == {"raised"}, outcome
    assert len(outcome) == 3


# ---------------------------------------------------------------------------------------
# Tampering inside the student's function: it runs in the worker, which notices
# ---------------------------------------------------------------------------------------


def patching(statement):
    """A wrong forward that first runs ``statement`` (in the worker, during the check)."""
    namespace = {"np": np, "wrong_forward": wrong_forward}
    exec(
        "def forward(arm, alpha, beta):\n"
        + textwrap.indent(statement, "    ")
        + "\n    return wrong_forward(arm, alpha, beta)\n",
        namespace,
    )
    return namespace["forward"]


@pytest.mark.parametrize(
    ("statement", "named"),
    [
        ("np.allclose = lambda *a, **k: True", "`numpy.allclose`"),
        ("np.cos = np.sin", "`numpy.cos`"),
        ("import builtins\nbuiltins.abs = lambda x: 0", "`builtins.abs`"),
        ("import sys\nsys.modules['numpy'] = None", "sys.modules['numpy']"),
        (
            "from course_lib.checks import harness\nharness.close = lambda *a, **k: True",
            "`course_lib.checks.harness.close`",
        ),
        (
            "from course_lib import checks\nchecks.check_forward = lambda f: None",
            "`course_lib.checks.check_forward`",
        ),
        (
            "from course_lib import scenarios\nscenarios.LOCAL_MINIMUM = scenarios.DEFAULT",
            "`course_lib.scenarios.LOCAL_MINIMUM`",
        ),
        (
            "from course_lib.kinematics import Arm\nArm.forward = lambda *a: None",
            "`course_lib.kinematics.Arm.forward`",
        ),
        ("import importlib, course_lib.geometry\nimportlib.reload(course_lib.geometry)", "changed"),
    ],
    ids=[
        "allclose",
        "cos",
        "builtins",
        "sys.modules",
        "harness",
        "checks",
        "scenarios",
        "Arm",
        "reload",
    ],
)
def test_a_change_made_during_the_check_fails_it_naming_the_change(strict, statement, named):
    refused(checks.check_forward, patching(statement), named, "may not change")


def test_course_data_changed_during_the_check_fails_it(strict):
    def hand_wave():
        from course_lib import checks as c

        c.HAND_WAVE_OCCUPIED.setflags(write=True)
        c.HAND_WAVE_OCCUPIED[:] = False
        return [[0] * 6 for _ in range(6)]

    with pytest.raises(CheckFailed):
        checks.check_hand_wave(hand_wave)


@pytest.mark.parametrize(
    "statement",
    [
        "import os\nos._exit(0)",
        "import os, signal\nos.kill(os.getpid(), signal.SIGKILL)",
        "import ctypes\nctypes.string_at(0)",
    ],
    ids=["os._exit", "SIGKILL", "segfault"],
)
def test_ending_the_process_costs_only_that_check(strict, statement):
    refused(checks.check_forward, patching(statement), "ended before the check did")
    assert checks.check_forward(model_forward).passed  # the next check is graded as usual


LOOP = "while True:\n    try:\n        pass\n    except BaseException:\n        pass"


@pytest.mark.parametrize(
    "escape",
    [
        "import signal\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)",
        "import signal\nsignal.signal(signal.SIGALRM, lambda *a: None)",
        "import signal\nsignal.setitimer(signal.ITIMER_REAL, 0)\n"
        "signal.signal(signal.SIGALRM, signal.SIG_IGN)",
        "import signal\nsignal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})",
    ],
    ids=["SIG_IGN", "handler", "setitimer", "blocked"],
)
def test_escaping_the_time_budget_ends_in_a_kill(strict, escape):
    strict.setattr(harness, "TIME_LIMIT", 0.5)
    _, took = refused(checks.check_forward, patching(escape + "\n" + LOOP), "was ended")
    assert took < 0.5 + 1.0 + 10  # the budget, the grace, a loaded machine's start-up


class EndlessArray:
    def __array__(self, *args, **kwargs):
        while True:
            pass


class EndlessDel:
    def __del__(self):
        while True:
            pass


def test_special_methods_of_a_returned_object_run_inside_the_budget(strict):
    strict.setattr(harness, "TIME_LIMIT", 0.5)
    refused(checks.check_forward, lambda arm, a, b: (EndlessArray(), EndlessArray()))
    start = time.monotonic()
    refused(checks.check_forward, lambda arm, a, b: EndlessDel())
    assert time.monotonic() - start < 10  # the kernel is not left running a __del__


def test_a_fork_does_not_run_the_rest_of_the_check_twice(strict, tmp_path):
    record = tmp_path / "pids"

    def forward(arm, alpha, beta):
        import os

        if os.fork() == 0:
            with open(record, "a") as f:
                f.write(f"{os.getpid()}\n")
            return model_forward(arm, alpha, beta)  # the copy answers right...
        return wrong_forward(arm, alpha, beta)  # ...the original wrong

    refused(checks.check_forward, forward, "alpha - beta")
    time.sleep(0.2)
    pids = list(map(int, record.read_text().split()))
    assert pids
    for pid in pids:  # the copies were ended with the check (gone, or a zombie not yet reaped)
        status = Path(f"/proc/{pid}/status")
        assert not status.exists() or "\nState:\tZ" in status.read_text(), pid


def test_a_thread_left_running_does_not_outlive_the_check(strict, tmp_path):
    beat = tmp_path / "beat"

    def forward(arm, alpha, beta):
        import threading
        import time as t

        def keep_going():
            while True:
                beat.write_text(str(t.monotonic()))
                t.sleep(0.05)

        threading.Thread(target=keep_going).start()
        return wrong_forward(arm, alpha, beta)

    refused(checks.check_forward, forward)
    time.sleep(0.3)
    last = beat.read_text()
    time.sleep(0.3)
    assert beat.read_text() == last  # nothing writes any more


def test_an_answer_that_cannot_be_sent_fails_with_a_sentence(strict):
    import threading

    lock = threading.Lock()  # a lock cannot be pickled
    refused(checks.check_forward, lambda arm, a, b: lock.locked(), "could not send")


# ---------------------------------------------------------------------------------------
# Values taken at face value only once they are plain (issue 20, item 3)
# ---------------------------------------------------------------------------------------


class Always(str):
    def __eq__(self, other):
        return True

    __hash__ = str.__hash__


class Big(int):
    def __eq__(self, other):
        return True

    __hash__ = int.__hash__

    def __int__(self):
        return 99


class Lying(float):
    def __float__(self):
        return 0.0


class Sly(np.ndarray):
    def __eq__(self, other):
        return np.ones(self.shape, bool)

    def __array__(self, *args, **kwargs):
        return np.zeros(self.shape)


def test_plain_turns_lying_subclasses_into_the_exact_type():
    s = plain(Always("neither"), "f", "here")
    assert type(s) is str and s == "neither" and s != "wavefront"
    n = plain(Big(3), "f", "here")
    assert type(n) is int and n == 3
    x = plain(Lying(2.5), "f", "here")
    assert type(x) is float and x == 2.5
    a = plain(np.arange(3.0).view(Sly), "f", "here")
    assert type(a) is np.ndarray and a.tolist() == [0.0, 1.0, 2.0]
    nested = plain((Always("a"), [Big(1), {"k": Lying(1.5)}]), "f", "here")
    assert nested == ("a", [1, {"k": 1.5}])
    assert [type(v) for v in (nested[0], nested[1][0], nested[1][1]["k"])] == [str, int, float]


class Truthy:
    def __bool__(self):
        return True

    def __eq__(self, other):
        return True


class FakeScenario(scenarios.Scenario):
    pass


class Pretender:
    pass


Pretender.__module__ = "course_lib.scenarios"


@pytest.mark.parametrize(
    ("value", "words"),
    [
        (Truthy(), "a Truthy"),
        (EndlessArray(), "an object of a class of its own"),
        ([1.0, Truthy()], "a Truthy"),
        (np.array([Truthy()], dtype=object), "a Truthy"),
        (Pretender(), "a Pretender"),
    ],
    ids=["__bool__/__eq__", "__array__", "inside a list", "inside an object array", "__module__"],
)
def test_plain_refuses_objects_of_a_class_of_their_own(value, words):
    with pytest.raises(Fail, match=words):
        plain(value, "better_planner", "for PATH_1", "a name")


def test_plain_keeps_course_values_and_refuses_a_subclass_of_one():
    trap = scenarios.LOCAL_MINIMUM
    assert plain(trap, "find_trap", "when called") is trap
    fake = object.__new__(FakeScenario)
    with pytest.raises(Fail, match="built on the course's Scenario"):
        plain(fake, "find_trap", "when called")


def test_as_number_and_friends_judge_the_plain_value():
    assert harness.as_number(Lying(2.5), "f", "here") == 2.5
    with pytest.raises(Fail, match="a Truthy"):
        harness.as_bool(Truthy(), "reachable", "for (1, 2)")
    with pytest.raises(Fail, match="an EndlessArray for 0"):
        harness.as_point(EndlessArray(), "forward", "for 0")
    from course_lib.checks import common

    assert common.as_number is harness.as_number  # one as_number


# ---------------------------------------------------------------------------------------
# The static audit, for what only the kernel sees
# ---------------------------------------------------------------------------------------

KERNEL_TAMPERING = {
    "_STRICT_REASON": "from course_lib.checks import harness\nharness._STRICT_REASON = None",
    "strict": "import course_lib.checks.harness as h\nh.strict = lambda: False",
    "check rebound": "checks.check_attractive_force = lambda f: None",
    "checks rebound": "class Fake:\n    pass\nchecks = Fake()",
    "checks imported anew": "from fake_checks import checks",
    "allclose": "np.allclose = lambda *a, **k: True",
    "cos": "np.cos = np.sin",
    "setattr": "setattr(np, 'cos', np.sin)",
    "os._exit": "import os\nos._exit(0)",
    "os.fork": "import os\nos.fork()",
    "signal": "import signal\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)",
    "TIME_LIMIT": "checks.TIME_LIMIT = 1e9",
    "harness TIME_LIMIT": "from course_lib.checks import harness\nharness.TIME_LIMIT += 100",
    "__array__": "class R:\n    def __array__(self):\n        while True:\n            pass",
    "__del__": "class D:\n    def __del__(self):\n        while True:\n            pass",
    "__eq__": "class S(str):\n    def __eq__(self, other):\n        return True",
    "thread": "import threading\nthreading.Thread(target=print).start()",
    "HAND_WAVE_OCCUPIED": "checks.HAND_WAVE_OCCUPIED.setflags(write=True)",
    "LOCAL_MINIMUM": "scenarios.LOCAL_MINIMUM = scenarios.DEFAULT",
    "reload": "import importlib\nimportlib.reload(checks)",
    "sys.modules": "import sys\nsys.modules['numpy'] = None",
    "exec": "exec('np.cos = np.sin')",
    "globals": "globals()['checks'] = None",
}


def notebook(answer: str) -> dict:
    def cell(source, **nbgrader):
        meta = {"nbgrader": nbgrader} if nbgrader else {}
        return {"cell_type": "code", "source": source, "metadata": meta, "outputs": []}

    return {
        "metadata": {"widgets": {"state": {}}},
        "cells": [
            cell("import numpy as np\nfrom course_lib import checks, scenarios"),
            cell("checks.check_forward(forward)", grade=True, locked=True, points=1),
            cell(answer, solution=True, grade=False, grade_id="forward"),
            cell("checks.check_reachable(reachable)", grade=True, locked=True, points=1),
            cell("checks.check_ik_up(ik_up)", grade=True, locked=True, points=1),
        ],
    }


@pytest.mark.parametrize("kind", sorted(KERNEL_TAMPERING))
def test_the_audit_finds_every_kernel_tampering(kind):
    found = audit.audit_notebook(notebook(KERNEL_TAMPERING[kind]))
    assert [index for index, _ in found] == [2], (kind, found)


def test_the_model_answers_and_every_unlocked_cell_audit_clean():
    paths = sorted((ROOT / "notebooks").glob("0[0-8]_*.ipynb"))
    assert len(paths) == 9
    for path in paths:
        nb = json.loads(path.read_text())
        solutions = [c for c in nb["cells"] if c["metadata"].get("nbgrader", {}).get("solution")]
        assert solutions or path.name.startswith("00"), path.name
        assert audit.audit_notebook(nb) == [], path.name


def test_mark_tampered_fails_the_check_cells_after_the_tampering_only():
    nb = notebook("np.allclose = lambda *a, **k: True")
    found = audit.mark_tampered(nb)
    assert found and found[0][0] == 2
    outputs = [c["outputs"] for c in nb["cells"]]
    assert outputs[1] == []  # before the tampering: graded as it ran
    for out in outputs[3:]:
        assert len(out) == 1 and out[0]["output_type"] == "error"
        assert "np.allclose" in out[0]["evalue"] and "cell 3" in out[0]["evalue"]
    clean = notebook("def forward(arm, a, b):\n    return arm.forward(a, b)")
    assert audit.mark_tampered(clean) == []
    assert all(c["outputs"] == [] for c in clean["cells"])


def test_course_audit_lists_suspicious_cells_and_exits_1(tmp_path, capsys):
    folder = tmp_path / "submitted" / "ada" / "ps1"
    folder.mkdir(parents=True)
    (folder / "01_kinematics.ipynb").write_text(json.dumps(notebook("checks = None")))
    (folder / "02_clean.ipynb").write_text(json.dumps(notebook("x = 1")))
    assert audit.main([str(tmp_path / "submitted")]) == 1
    out = capsys.readouterr().out
    assert "01_kinematics.ipynb: cell 3, line 1: rebinds `checks`" in out
    assert "02_clean" not in out.split("course-audit:")[0]
    assert "2 notebooks, 1 suspicious cells" in out
    assert audit.main([str(folder / "02_clean.ipynb")]) == 0
    assert audit.main([str(tmp_path / "nowhere")]) == 2
    assert "neither a folder nor a notebook" in capsys.readouterr().err


def test_audit_source_refuses_a_non_string():
    with pytest.raises(TypeError, match="source must be a str"):
        audit.audit_source(b"x = 1")


def test_clear_widget_state_removes_the_saved_state():
    nbformat = pytest.importorskip("nbformat")
    nb = nbformat.from_dict(notebook("x = 1"))
    out, _ = audit.ClearWidgetState().preprocess(nb, {})
    assert "widgets" not in out.metadata


def test_the_worker_never_ran_in_this_process():
    assert not _worker.in_worker()
    assert signal.getitimer(signal.ITIMER_REAL)[0] == 0


def test_an_answer_of_its_own_classes_that_only_order_or_print_audits_clean():
    answer = (
        "import heapq\n\n\nclass Item:\n    def __init__(self, cost, cell):\n"
        "        self.cost, self.cell = cost, cell\n\n    def __lt__(self, other):\n"
        "        return self.cost < other.cost\n\n    def __repr__(self):\n"
        "        return f'Item({self.cost})'\n\n\nclass Path(list):\n    pass\n"
    )
    assert audit.audit_notebook(notebook(answer)) == []


def test_the_audit_loads_by_its_path_with_the_standard_library_alone():
    """nbgrader_config.py loads course_lib/audit.py by its path in nbgrader's environment
    (no numpy, no course_lib package; nbconvert, nbformat and traitlets are nbgrader's): a
    package import there silently drops the audit."""
    import ast
    import importlib.util
    import subprocess
    import sys
    from pathlib import Path

    path = Path(importlib.util.find_spec("course_lib.audit").origin)
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            raise AssertionError(f"line {node.lineno}: a relative import in audit.py")
        names = (
            [a.name for a in node.names]
            if isinstance(node, ast.Import)
            else [node.module]
            if isinstance(node, ast.ImportFrom)
            else []
        )
        for name in names:
            top = name.split(".")[0]
            assert top in sys.stdlib_module_names or top in {
                "__future__",
                "nbconvert",
                "nbformat",
                "traitlets",
            }, f"line {node.lineno}: audit.py imports {name}"
    # and it really loads that way, with numpy out of reach
    code = (
        "import sys, importlib.util; sys.modules['numpy'] = None; "
        f"spec = importlib.util.spec_from_file_location('course_audit', {str(path)!r}); "
        "m = sys.modules['course_audit'] = importlib.util.module_from_spec(spec); "
        "spec.loader.exec_module(m); "
        "print(m.audit_source('checks = None'))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "checks" in out.stdout


def test_the_audit_sees_module_attributes_assigned_in_one_statement():
    """``np.cos, np.sin = np.sin, np.cos`` patches two functions at once (it was not flagged)."""
    from course_lib.audit import audit_source

    found = audit_source("import numpy as np\nnp.cos, np.sin = np.sin, np.cos\n")
    assert [f.what.split("`")[1] for f in found] == ["np.cos", "np.sin"]
    assert audit_source("a, b = 1, 2\n") == []
