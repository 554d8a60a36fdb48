"""The measurement tables of notebook 08, against the planners and checks run here."""

from __future__ import annotations

import math
from functools import partial

import numpy as np
import pytest

from course_lib import scenarios
from course_lib.beyond import format_table, growth_table, length_table, roadmap_table
from course_lib.paths import joint_length, shortcut, tip_travel
from course_lib.wavefront import first_collision, wavefront_path


def test_length_table_rows_are_the_planners_measured_here():
    rows = {(r["setup"], r["planner"]): r for r in length_table(["PATH_1", "LOCAL_MINIMUM"])}
    s = scenarios.PATH_1
    wave = wavefront_path(s.cspace(), s.start_q(), s.goal_q())
    row = rows["PATH_1", "wave"]
    assert math.isclose(row["joint_deg"], math.degrees(joint_length(wave.path)))
    assert math.isclose(row["tip"], tip_travel(s.arm, wave.path))
    short = shortcut(wave.path, partial(first_collision, s.arm, s.workspace))
    assert math.isclose(row["tip_short"], tip_travel(s.arm, short))
    assert rows["LOCAL_MINIMUM", "descent"]["status"] == "local_minimum"
    assert math.isnan(rows["LOCAL_MINIMUM", "descent"]["joint_deg_short"])
    for r in rows.values():
        assert r["clear"]
        if r["status"] == "reached":
            assert r["joint_deg_short"] <= r["joint_deg"] + 1e-9


def test_growth_table_counts_cells_exactly():
    rows = growth_table([10, 5], [10, 5], repeat=1)
    assert [(r["joints"], r["cells"]) for r in rows] == [
        (2, 36**2),
        (2, 72**2),
        (3, 36**3),
        (3, 72**3),
    ]
    assert all(r["mib"] == r["cells"] / 2**20 and r["build_ms"] > 0 for r in rows)


def test_roadmap_table_counts_and_clears():
    rows = roadmap_table(["PATH_3"], seeds=3, samples3=200)
    assert [r["setup"] for r in rows] == ["PATH_3", "3-link"]
    for r in rows:
        assert 0 <= r["reached"] <= 3 and r["seeds"] == 3 and r["all_clear"]
        if r["reached"]:
            assert r["joint_deg_short"] <= r["joint_deg"] + 1e-9


def test_format_table_aligns():
    text = format_table(
        [{"a": "x", "b": 1.0}, {"a": "longer", "b": 12.25}], [("a", "name", "s"), ("b", "v", ".2f")]
    )
    lines = text.splitlines()
    assert lines[0].startswith("name") and len({len(line) for line in lines}) == 1
    assert lines[2].endswith("12.25")
    assert np.all([" " in line for line in lines])


def test_best_time_checks_fn_and_repeat_naming_them():
    import pytest

    from course_lib.beyond import best_time

    with pytest.raises(TypeError, match="^fn must be a function of no argument"):
        best_time(None)  # was "'NoneType' object is not callable"
    with pytest.raises(TypeError, match="^repeat must be an integer >= 1, got bool True"):
        best_time(lambda: None, repeat=True)  # was one run
    with pytest.raises(ValueError, match="^repeat must be an integer >= 1, got 0"):
        best_time(lambda: None, repeat=0)  # was "min() arg is an empty sequence"
    assert best_time(lambda: None, repeat=2) >= 0.0


def test_the_tables_take_scenarios_and_mappings_as_well_as_names():
    """A notebook passes its own set-ups (the tables took names of scenarios.ALL only:
    a Scenario raised KeyError, a mapping was read as its keys)."""
    from course_lib import Arm

    mine = scenarios.PATH_1.with_(arm=Arm(38, 32, base=(50, 10)))
    rows = length_table([scenarios.PATH_1, mine])
    assert [r["setup"] for r in rows] == ["PATH_1"] * 3 + ["set-up 2"] * 3
    by_name = length_table(["PATH_1"])
    assert rows[:3] == by_name  # the course's set-up as an object: the same rows
    wave = wavefront_path(mine.cspace(), mine.start_q(), mine.goal_q())
    assert math.isclose(rows[4]["tip"], tip_travel(mine.arm, wave.path))  # mine's own arm
    rows = length_table({"mine": mine, "trap": scenarios.LOCAL_MINIMUM})
    assert [(r["setup"], r["planner"]) for r in rows][::3] == [
        ("mine", "descent"),
        ("trap", "descent"),
    ]
    assert rows[3]["status"] == "local_minimum"
    rows = roadmap_table({"mine": mine}, seeds=1, samples3=100)
    assert [r["setup"] for r in rows] == ["mine", "3-link"]
    assert rows[0]["tip"] > 0 and rows[0]["all_clear"]


@pytest.mark.parametrize(
    ("bad", "error", "words"),
    [
        ("PATH_1", TypeError, "got str 'PATH_1'"),
        (3, TypeError, "got int 3"),
        ([None], TypeError, "got NoneType None"),
        (["PATH_9"], ValueError, "'PATH_9' is not one of"),
        ({"a": "PATH_1"}, TypeError, "got str 'a' -> str"),
        ({1: scenarios.PATH_1}, TypeError, "got int 1 -> Scenario"),
    ],
)
def test_the_tables_name_setups_when_refusing_them(bad, error, words):
    for table in (length_table, roadmap_table):
        with pytest.raises(error, match="^setups must be names of the course's set-ups") as e:
            table(bad)
        assert words in str(e.value)
