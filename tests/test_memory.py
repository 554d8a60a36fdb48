"""Memory bounded per call and in total (issue 24): the field's construction under the budget,
the caches bounded in bytes, a sentence instead of a bare MemoryError, and a sweep of
resolutions in a process limited to 2 GiB that is never killed.

Every test here fails on the code before the budget had a module of its own: the field was
built whatever its size, the caches counted entries, and ``set_memory_budget(inf)`` at
0.05 deg ended in a ``MemoryError``.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import course_lib._budget as budget
from course_lib import (
    CSpace,
    MemoryBudgetError,
    PotentialField,
    build_cspace,
    scenarios,
    set_memory_budget,
)
from course_lib.scenarios import PATH_1


@pytest.fixture
def budgets():
    """Restore the memory and cache budgets (and empty the scenarios' caches) afterwards."""
    old, old_cache = budget.memory_budget(), budget.cache_budget()
    yield
    set_memory_budget(old)
    budget.set_cache_budget(old_cache)
    scenarios._cspace.cache_clear()
    scenarios._field.cache_clear()


def _blob_cspace(n: int) -> CSpace:
    occ = np.zeros((n, n), dtype=bool)
    occ[n // 4 : n // 2, n // 4 : n // 2] = True
    return CSpace.from_occupancy(occ)


def _one_sentence(message: str) -> None:
    assert 40 < len(message) < 400 and "\n" not in message and message.count(". ") == 0


# ------------------------------------------------------------------ the field's construction
def test_a_field_too_large_for_the_budget_is_refused_at_construction(budgets) -> None:
    cs = _blob_cspace(400)
    set_memory_budget(2)  # its distance grid alone is 400 * 400 * 36 bytes, 5.5 MiB
    with pytest.raises(MemoryBudgetError) as caught:
        PotentialField(cs, goal=(0.1, 0.1), zeta=1.0, eta=0.1, rho0=0.3)
    message = str(caught.value)
    _one_sentence(message)
    assert message.startswith("a PotentialField over a 400 x 400 C-space (10,000 obstacle points)")
    assert "more than the memory budget of 2 MiB" in message
    # without repulsion nothing is built, so nothing is refused; with the budget back, all is
    PotentialField(cs, goal=(0.1, 0.1), zeta=1.0, eta=0.0, rho0=0.3)
    set_memory_budget(None)
    field = PotentialField(cs, goal=(0.1, 0.1), zeta=1.0, eta=0.1, rho0=0.3)
    assert field.force([0.1, 0.1]).shape == (2,)


def test_the_geometry_is_checked_again_when_it_is_built(budgets) -> None:
    # the budget may be lowered between the construction and the first force
    field = PotentialField(_blob_cspace(300), goal=(0.1, 0.1), zeta=1.0, eta=0.1, rho0=0.3)
    set_memory_budget(1)
    with pytest.raises(
        MemoryBudgetError, match=r"300 x 300 C-space .*: its distance grid needs 3 MiB"
    ):
        field.force([0.1, 0.1])


def test_a_memory_error_while_building_is_a_sentence(budgets, monkeypatch) -> None:
    import course_lib.potential as potential

    def no_memory(*args, **kwargs):
        raise MemoryError()

    monkeypatch.setattr(potential.ndimage, "distance_transform_edt", no_memory)
    field = PotentialField(_blob_cspace(64), goal=(0.1, 0.1), zeta=1.0, eta=0.1, rho0=0.3)
    with pytest.raises(MemoryBudgetError) as caught:
        field.force([0.1, 0.1])
    _one_sentence(str(caught.value))
    assert "its distance grid ran out of memory: it needs about" in str(caught.value)


def test_over_the_machine_is_refused_whatever_the_budget(budgets, monkeypatch) -> None:
    # set_memory_budget(inf), the hint of every MemoryBudgetError, lifts the budget, not the
    # machine: what it cannot give is refused with what it has, before allocating
    monkeypatch.setattr(budget, "available_bytes", lambda: 3 * 2**20)
    set_memory_budget(math.inf)
    with pytest.raises(MemoryBudgetError) as caught:
        build_cspace(PATH_1.arm, PATH_1.workspace, resolution_deg=0.25)  # 6 MiB
    _one_sentence(str(caught.value))
    assert "more than this machine can still give this process (3 MiB" in str(caught.value)
    field = PotentialField(_blob_cspace(500), goal=(0.1, 0.1), zeta=1.0, eta=0.1, rho0=0.3)
    with pytest.raises(MemoryBudgetError, match="this machine can still give"):
        field.grid()
    assert build_cspace(PATH_1.arm, PATH_1.workspace, resolution_deg=2).n == 180


def test_available_bytes_reads_the_address_space_limit() -> None:
    code = textwrap.dedent(
        """
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (2**31, 2**31))
        from course_lib._budget import available_bytes
        print(available_bytes())
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert 0 < float(out.stdout) < 2**31


# ------------------------------------------------------------------------ caches in bytes
def test_the_scenario_caches_are_bounded_in_bytes(budgets) -> None:
    scenarios._cspace.cache_clear()
    scenarios._field.cache_clear()
    budget.set_cache_budget(2)  # MiB: a 1-degree C-space with its geometry is about 5
    seen = []
    for r in (4.0, 3.0, 1.0, 2.0):
        s = PATH_1.with_(resolution_deg=r)
        assert s.descend().status == "reached"
        seen.append(s)
        # only the newest entries stay: what they keep is within the total, or is the newest
        # (trimmed again here: a descent adds candidate points per cell after its last miss)
        newest = scenarios._field(s.cspace(), *_field_key(s))
        budget.trim_caches()
        assert budget.cached_bytes() <= 2 * 2**20 or budget.cached_bytes() == sum(
            scenarios._field_parts(newest).values()
        )
    assert len(scenarios._cspace.cache) < len(seen)
    # the newest field's C-space is kept with it: the next call builds nothing again
    s = seen[-1]
    assert s.field().cspace is s.cspace()
    assert s.cspace() is s.cspace()


def _field_key(s: scenarios.Scenario) -> tuple:
    g = s.goal_q()
    return (float(g[0]), float(g[1])), s.zeta, s.eta, s.rho0, s.aggregate


def test_a_grid_computed_later_counts_against_the_cache_budget(budgets) -> None:
    scenarios._cspace.cache_clear()
    scenarios._field.cache_clear()
    a, b = PATH_1.with_(resolution_deg=1.0), PATH_1.with_(resolution_deg=1.0, eta=0.02)
    fa, fb = a.field(), b.field()
    budget.set_cache_budget(8)  # one 360 x 360 grid is 3 MiB, the C-space's geometry 2.6
    fa.grid()
    fb.grid()
    assert budget.cached_bytes() <= 8 * 2**20
    assert scenarios._field(*((fb.cspace,) + _field_key(b))) is fb  # the newest stayed


def test_set_cache_budget_validates_and_round_trips(budgets) -> None:
    old = scenarios.set_cache_budget(100)
    assert old == budget.DEFAULT_CACHE_BUDGET_MIB and scenarios.cache_budget() == 100.0
    assert scenarios.set_cache_budget(None) == 100.0
    assert scenarios.cache_budget() == budget.DEFAULT_CACHE_BUDGET_MIB
    for bad, error in ((0, ValueError), (-1, ValueError), (math.nan, ValueError), ("1", TypeError)):
        with pytest.raises(error, match="mib must be a number of MiB > 0"):
            scenarios.set_cache_budget(bad)


# -------------------------------------------------- a sweep in a process limited to 2 GiB
SWEEP = textwrap.dedent(
    """
    import json, math, resource
    resource.setrlimit(resource.RLIMIT_AS, (2 * 2**30, 2 * 2**30))
    from course_lib import MemoryBudgetError, set_memory_budget
    from course_lib.scenarios import PATH_1

    log = []
    def attempt(what, make):
        try:
            log.append([what, "ok", str(make())])
        except MemoryBudgetError as error:
            log.append([what, "refused", str(error)])
        except BaseException as error:  # a MemoryError or anything else breaks the promise
            log.append([what, "error", f"{type(error).__name__}: {error}"])

    for r in (0.3, 0.2, 0.15, 0.1):  # the issue's sweep: 68 -> 2,278 MiB, every call accepted
        attempt(f"descend at {r} deg", lambda: PATH_1.with_(resolution_deg=r).descend().status)
    for r in (0.05, 0.044):  # 2,061 and 2,640 MiB, with the 512 MiB budget
        attempt(f"field at {r} deg", lambda: PATH_1.with_(resolution_deg=r).field())
    set_memory_budget(math.inf)  # the hint: a bare MemoryError at 2.5 GiB
    attempt("descend at 0.05 deg, no budget", lambda: PATH_1.with_(resolution_deg=0.05).descend())
    attempt("grid at 0.05 deg, no budget", lambda: PATH_1.with_(resolution_deg=0.05).field().grid())
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(json.dumps({"log": log, "peak": peak}))
    """
)


def test_a_sweep_of_resolutions_under_2_gib_is_never_killed() -> None:
    run = subprocess.run(
        [sys.executable, "-c", SWEEP], capture_output=True, text=True, timeout=240, check=False
    )
    assert run.returncode == 0, f"killed or crashed ({run.returncode}): {run.stderr[-2000:]}"
    out = json.loads(run.stdout)
    log = {what: (kind, text) for what, kind, text in out["log"]}
    assert [kind for kind, _ in log.values()].count("error") == 0, log
    for r in (0.3, 0.2, 0.15):
        assert log[f"descend at {r} deg"] == ("ok", "reached")
    for what in ("field at 0.05 deg", "field at 0.044 deg", "descend at 0.05 deg, no budget"):
        kind, text = log[what]
        assert kind == "refused" and text.startswith("a PotentialField over a"), (what, text)
        _one_sentence(text)
    kind, text = log["grid at 0.05 deg, no budget"]
    assert kind == "refused" and "more than this machine can still give" in text
    kind, text = log["descend at 0.1 deg"]
    assert kind == "ok" or text.startswith("a PotentialField over a 3600 x 3600 C-space")
    assert out["peak"] < 1.5 * 2**30  # the caches stay within their total
