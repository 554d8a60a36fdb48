"""Strict-mode checks in a clean process: the student's calls and the judging, out of reach.

Under a grader (see :func:`course_lib.checks.harness.strict`) a check does not run in the
student's kernel, where every cell before it may have patched numpy, the checks or the
builtins. The kernel sends the check (by module and name) and the student's function (by
value, with the globals it uses, through ``cloudpickle``) to a *server*: a fresh Python
started when the checks are first imported, before any answer cell ran, that has imported
numpy and every check module and never runs student code itself. For each check the server
forks a *child* that runs the check there, with the same verdicts as in a notebook, and
sends back three strings (state, message, output); nothing the student made comes back.

In the child:

- the namespaces of numpy, ``math``, the builtins and every ``course_lib`` module and
  class, the module-level arrays of ``course_lib`` and the attributes of its module-level
  objects are compared before and after each call of the student's function and at the end
  of the check; a change fails the check with a sentence naming it;
- the check's time budget is enforced twice: by the harness's own stop (the same message
  as in a notebook) and, should the student's code escape it (signals ignored or blocked,
  a returned object whose ``__array__`` or ``__eq__`` loops), by the server killing the
  child a few seconds later;
- ``os._exit``, a crash or a signal, ``os.fork`` and threads cost only that check: the
  server reports a child that ended without a verdict, a forked copy never reports, and the
  child ends with ``os._exit`` right after reporting (no ``__del__``, no thread outlives it).

Protocol (kernel <-> server, on the server's stdin and stdout): a request is
``struct("!dQ")`` (hard limit in seconds, length) and a cloudpickle payload; a reply is
``struct("!Q")`` length and a pickled ``(kind, data)``, kind ``"done"`` (data: the three
strings), ``"timeout"`` (data: seconds) or ``"died"`` (data: how the child ended).
"""

from __future__ import annotations

import atexit
import ctypes
import operator
import os
import pickle
import select
import signal
import struct
import subprocess
import sys
import threading
import time
import types
import zlib
from collections.abc import Callable, Mapping
from typing import Any

_REQUEST = struct.Struct("!dQ")
_LENGTH = struct.Struct("!Q")

#: Set in the server's environment: checks run there are never sent on again.
WORKER_ENV = "COURSE_CHECKS_WORKER"

#: Seconds the server waits beyond a check's budget before it kills the child.
GRACE = 8.0


def in_worker() -> bool:
    """True inside the server and its children."""
    return os.environ.get(WORKER_ENV) == "1"


# ---------------------------------------------------------------------------------------
# What the child watches: the namespaces a check relies on
# ---------------------------------------------------------------------------------------

_WATCHED_MODULES = ("builtins", "math", "numpy", "numpy.linalg", "numpy.random", "operator")

#: The harness's own bookkeeping (counters, a monitoring tool id) changes as it runs.
_OWN = ("course_lib.checks._sandbox", "course_lib.checks._worker")


class Watch:
    """Fingerprints of the namespaces a check relies on; :meth:`changed` names a difference."""

    def __init__(self) -> None:
        self.modules: dict[str, Any] = {}
        for name in _WATCHED_MODULES:
            if name in sys.modules:
                self.modules[name] = sys.modules[name]
        for name, module in list(sys.modules.items()):
            if (name == "course_lib" or name.startswith("course_lib.")) and name not in _OWN:
                self.modules[name] = module
        self.classes: list[tuple[str, Any]] = []
        self.objects: list[tuple[str, Any]] = []
        self.arrays: list[tuple[str, Any]] = []
        import numpy as np

        seen: set[int] = set()
        for mname, module in self.modules.items():
            if not mname.startswith("course_lib"):
                continue
            for key, value in list(vars(module).items()):
                label = f"{mname}.{key}"
                if isinstance(value, type):
                    if value.__module__.startswith("course_lib") and id(value) not in seen:
                        seen.add(id(value))
                        self.classes.append((f"{value.__module__}.{value.__qualname__}", value))
                elif isinstance(value, np.ndarray):
                    self.arrays.append((label, value))
                elif type(value).__module__.startswith("course_lib") and hasattr(value, "__dict__"):
                    self.objects.append((label, value))

    def _spaces(self) -> list[Mapping[str, Any]]:
        return (
            [vars(m) for m in self.modules.values()]
            + [vars(c) for _, c in self.classes]
            + [vars(o) for _, o in self.objects]
        )

    def _owners(self) -> list[str]:
        return list(self.modules) + [n for n, _ in self.classes] + [n for n, _ in self.objects]

    def snapshot(self) -> tuple[Any, ...]:
        """The current fingerprint: shallow copies of the namespaces, array checksums."""
        modules = tuple(sys.modules.get(name) for name in self.modules)
        spaces = tuple(dict(space) for space in self._spaces())
        arrays = tuple(
            (a.flags.writeable, a.shape, zlib.crc32(a.tobytes()) if a.dtype != object else 0)
            for _, a in self.arrays
        )
        return modules, spaces, arrays

    def changed(self, before: tuple[Any, ...], after: tuple[Any, ...]) -> str | None:
        """None when ``after`` equals ``before``; else the first changed name, as a phrase.

        Values are compared by identity (never by ``==``, which a student's object defines);
        a name added with a module as its value (a late import) is no change.
        """
        for name, b, a in zip(self.modules, before[0], after[0]):
            if a is not b:
                return f"`sys.modules[{name!r}]`"
        for owner, b, a in zip(self._owners(), before[1], after[1]):
            if len(b) == len(a) and all(map(operator.is_, b.values(), a.values())):
                if b.keys() == a.keys():
                    continue
            key = _first_difference(b, a)
            if key is not None:
                return f"`{owner}.{key}`"
        for (name, _), b, a in zip(self.arrays, before[2], after[2]):
            if b != a:
                return f"the course data `{name}`"
        return None


def _first_difference(old: Mapping[str, Any], new: Mapping[str, Any]) -> str | None:
    """The first name rebound or removed, or added with a value that is not a module (a
    module's late import adds one); None when there is none."""
    for key, value in old.items():
        if key not in new or new[key] is not value:
            return str(key)
    for key, value in new.items():
        if key not in old and not isinstance(value, types.ModuleType):
            return str(key)
    return None


# ---------------------------------------------------------------------------------------
# The kernel's side
# ---------------------------------------------------------------------------------------


class _Server:
    def __init__(self, env: Mapping[str, str], cwd: str) -> None:
        env = dict(env)
        env[WORKER_ENV] = "1"
        env["COURSE_CHECKS_STRICT"] = "0"  # the child returns verdicts; the kernel raises
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            env.setdefault(var, "1")  # one thread: forking a threaded process is unsafe
        root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH", "")) if p)
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "course_lib.checks._worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env=env,
            cwd=cwd,
            close_fds=True,
        )

        atexit.register(self.close)  # and its end of the pipes closes with this process

    def alive(self) -> bool:
        return self.proc.poll() is None

    def ask(self, payload: bytes, hard_limit: float) -> tuple[str, Any]:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write(_REQUEST.pack(hard_limit, len(payload)) + payload)
        self.proc.stdin.flush()
        fd = self.proc.stdout.fileno()
        deadline = time.monotonic() + hard_limit + 60.0  # the server itself never hangs
        head = _read(fd, _LENGTH.size, deadline)
        body = _read(fd, _LENGTH.unpack(head)[0], deadline)
        return pickle.loads(body)

    def close(self) -> None:
        try:
            self.proc.kill()
            self.proc.wait(5)
            for pipe in (self.proc.stdin, self.proc.stdout):
                if pipe is not None:
                    pipe.close()
        except Exception:  # noqa: S110 - already gone
            pass


def _read(fd: int, n: int, deadline: float) -> bytes:
    data = b""
    while len(data) < n:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            raise TimeoutError("the grading worker did not answer")
        chunk = os.read(fd, n - len(data))
        if not chunk:
            raise EOFError("the grading worker ended")
        data += chunk
    return data


_lock = threading.Lock()
_server: _Server | None = None
_start: tuple[dict[str, str], str] | None = None


def start(env: Mapping[str, str]) -> None:
    """Start the server now (the checks' first import, before any answer cell ran)."""
    global _server, _start
    with _lock:
        _start = (dict(env), os.getcwd())
        if _server is None or not _server.alive():
            _server = _Server(*_start)


def available() -> bool:
    """Whether checks can run in a worker here (POSIX ``fork`` and cloudpickle)."""
    if not hasattr(os, "fork") or sys.platform == "win32":
        return False
    try:
        import cloudpickle  # noqa: F401
    except ImportError:
        return False
    return True


def judge(
    check_fn: Any,
    name: str,
    budget: float,
    args: tuple[Any, ...],
    kwargs: Mapping[str, Any],
    body: Callable[..., str] | None = None,
) -> tuple[str, str, str]:
    """Run the check ``check_fn`` (found again in the server by module and name; ``body`` is
    sent by value when it is not importable) in a child; its ``(state, message, output)``."""
    global _server
    import cloudpickle

    module = getattr(check_fn, "__module__", None)
    qualname = getattr(check_fn, "__qualname__", "")
    by_reference = _importable(check_fn, module, qualname)
    job = {
        "module": module if by_reference else None,
        "qualname": qualname,
        "body": None if by_reference else body,
        "name": name,
        "budget": budget,
        "args": args,
        "kwargs": dict(kwargs),
        "path": list(sys.path),
    }
    by_value = _own_modules()
    try:
        for mod in by_value:
            cloudpickle.register_pickle_by_value(mod)
        payload = cloudpickle.dumps(job)
    except Exception as exc:
        return (
            "failed",
            f"The check could not send your answer to the grader's worker ({type(exc).__name__}: "
            f"{_short(exc)}); a function that uses only plain values and modules can be sent.",
            "",
        )
    finally:
        for mod in by_value:
            cloudpickle.unregister_pickle_by_value(mod)
    hard = budget + GRACE
    with _lock:
        if _server is None or not _server.alive():
            _server = _Server(*(_start or (dict(os.environ), os.getcwd())))
        server = _server
        try:
            kind, data = server.ask(payload, hard)
        except BaseException as exc:  # an interrupt while waiting, or the server is gone
            server.close()
            _server = None
            if isinstance(exc, KeyboardInterrupt):
                return (
                    "failed",
                    f"The check was stopped (Kernel > Interrupt) while your {name} was running; "
                    "if it was stuck, look for a loop that never ends.",
                    "",
                )
            return ("failed", f"The grader's worker stopped answering ({_short(exc)}).", "")
    if kind == "done":
        state, message, output = data
        return str(state), str(message), str(output)
    if kind == "timeout":
        return (
            "failed",
            f"Your {name} did not finish within {budget:g} s (the time all of this check's "
            "calls may take together), and it kept running after the check's stop, so the "
            "process running it was ended; look for a loop that never ends, and do not catch, "
            "ignore or block the check's stop.",
            "",
        )
    return (
        "failed",
        f"The process running the check of your {name} ended before the check did ({data}): "
        "your code ended it (os._exit, sys.exit in a thread, os.kill, a signal) or crashed "
        "it; a function must return its answer.",
        "",
    )


def _own_modules() -> list[Any]:
    """The loaded modules that are neither the course's nor installed (test modules, an
    instructor's module beside the notebooks): their functions are sent by value, as a
    notebook's are, since the server may not be able to import them."""
    import site

    installed = tuple({sys.prefix, sys.base_prefix, sys.exec_prefix, *site.getsitepackages()})
    out = []
    for name, module in list(sys.modules.items()):
        path = getattr(module, "__file__", None)
        if (
            isinstance(path, str)
            and name.split(".")[0] != "course_lib"
            and getattr(module, "__name__", None) == name
            and not os.path.abspath(path).startswith(installed)
        ):
            out.append(module)
    return out


def _importable(check_fn: Any, module: str | None, qualname: str) -> bool:
    """Whether the server can find ``check_fn`` again by module and name: always for the
    course's checks (the server's own copy, whatever the kernel rebound), for others when the
    module is a file and holds it under that name."""
    if not isinstance(module, str) or "<" in qualname:
        return False
    if module.startswith("course_lib."):
        return True
    target: Any = sys.modules.get(module)
    if getattr(target, "__file__", None) is None:
        return False
    for part in qualname.split("."):
        target = getattr(target, part, None)
    return target is check_fn


def _short(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text if len(text) <= 120 else text[:117] + "..."


# ---------------------------------------------------------------------------------------
# The server and its children
# ---------------------------------------------------------------------------------------


def _child(payload: bytes, out: int) -> None:  # pragma: no cover - runs in a forked child
    me = os.getpid()
    text: tuple[str, str, str]
    try:
        _die_with_parent()
        devnull = os.open(os.devnull, os.O_RDWR)
        for fd in (0, 1, 2):
            os.dup2(devnull, fd)
        from . import _running

        watch = Watch()
        before = watch.snapshot()
        job = pickle.loads(payload)
        sys.path[:] = [p for p in job["path"] if isinstance(p, str)]
        unpacked = watch.changed(before, watch.snapshot())
        if unpacked is not None:
            text = ("failed", f"Sending your answer to the check changed {unpacked}.", "")
        else:
            body = job["body"]
            if body is None:
                target: Any = __import__(job["module"], fromlist=["_"])
                for part in job["qualname"].split("."):
                    target = getattr(target, part)
                name, body, _ = target._course_check
            result = _running._judge_here(
                job["name"], body, job["args"], job["kwargs"], job["budget"], watch
            )
            text = (result.state, result.message, result.output)
    except BaseException as exc:
        text = ("failed", f"The check itself failed in the grader's worker ({exc!r:.200}).", "")
    if os.getpid() == me:  # a copy forked by the student's code never reports
        try:
            data = pickle.dumps(("done", tuple(str(t) for t in text)))
            os.write(out, _LENGTH.pack(len(data)) + data)
        except BaseException:  # noqa: S110 - nothing to report to
            pass
    os._exit(0)


def _die_with_parent() -> None:  # pragma: no cover - runs in a forked child
    try:
        libc = ctypes.CDLL(None)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG: the server's end is this one's
    except (OSError, AttributeError):
        pass


#: What the server imports besides the checks: every module a check may import late, so
#: that a change a student's call makes to one of them is seen (drawing is left out).
_PRELOAD = (
    "course_lib.checks",
    "course_lib.scenarios",
    "course_lib.paths",
    "course_lib.beyond",
    "course_lib.roadmap",
    "course_lib.weighted",
    "course_lib.arm3",
)


def _serve() -> None:  # pragma: no cover - runs in the server process
    import importlib

    import numpy  # noqa: F401 - preloaded: a child never imports them from the student's path

    for name in _PRELOAD:
        importlib.import_module(name)

    requests = os.fdopen(os.dup(0), "rb", buffering=0)
    replies = os.dup(1)
    devnull = os.open(os.devnull, os.O_RDWR)
    for fd in (0, 1):
        os.dup2(devnull, fd)
    while True:
        head = _read_exactly(requests, _REQUEST.size)
        if head is None:
            return
        hard, n = _REQUEST.unpack(head)
        payload = _read_exactly(requests, n)
        if payload is None:
            return
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:
            os.close(r)
            os.close(replies)
            requests.close()
            os.setpgid(0, 0)
            _child(payload, w)
        os.close(w)
        reply = _collect(r, pid, hard)
        os.close(r)
        data = pickle.dumps(reply)
        os.write(replies, _LENGTH.pack(len(data)) + data)


def _read_exactly(stream: Any, n: int) -> bytes | None:  # pragma: no cover - in the server
    data = b""
    while len(data) < n:
        chunk = stream.read(n - len(data))
        if not chunk:
            return None
        data += chunk
    return data


def _collect(r: int, pid: int, hard: float) -> tuple[str, Any]:  # pragma: no cover - server
    deadline = time.monotonic() + hard
    data = b""
    reply: tuple[str, Any] | None = None
    while reply is None:
        if len(data) >= _LENGTH.size:
            n = _LENGTH.unpack(data[: _LENGTH.size])[0]
            if len(data) >= _LENGTH.size + n:
                reply = pickle.loads(data[_LENGTH.size : _LENGTH.size + n])
                break
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([r], [], [], left)[0]:
            reply = ("timeout", hard)
            break
        chunk = os.read(r, 65536)
        if not chunk:
            break
        data += chunk
    for target in (-pid, pid):  # the child and whatever it forked
        try:
            os.kill(target, signal.SIGKILL)
        except OSError:
            pass
    _, status = os.waitpid(pid, 0)
    if reply is None:
        if os.WIFSIGNALED(status):
            sig = os.WTERMSIG(status)
            reply = ("died", f"signal {signal.Signals(sig).name}")
        else:
            reply = ("died", f"exit code {os.WEXITSTATUS(status)}")
    return reply


if __name__ == "__main__":  # pragma: no cover - the server
    _serve()
