"""The mutation tool (tools/mutation): its operators, its oracles, its survivors file, and a
quick run on two exercises; CI runs the whole table with ``python -m tools.mutation --check``."""

from __future__ import annotations

import numpy as np
import pytest

from course_lib.checks import EXERCISES
from tools.mutation import judge, read_survivors
from tools.mutation.mutator import mutants, solution_lines
from tools.mutation.oracles import ORACLES, same

SOURCE = '''def f(x, k=2):
    """Doc."""
    ### BEGIN SOLUTION
    if x.sum() < 0:
        return None
    y = np.array(x, dtype=float)
    n = int(np.ceil(abs(y[1:-1].sum()) / np.radians(k)))
    return [i for i in range(n, len(y)) if y[i] >= 0 and i % 2 == 0]
    ### END SOLUTION
'''


def idents() -> set[str]:
    return {m.ident for m in mutants(SOURCE, "f")}


def test_every_operator_the_issue_names_makes_its_mutant():
    found = idents()
    expected = [
        "compare: x.sum() < 0 -> x.sum() <= 0",  # strict / non-strict
        "compare: i % 2 == 0 -> i % 2 != 0",  # == / !=
        "unwrap: np.radians(k) -> k",  # wrappers dropped
        "unwrap: abs(y[1:-1].sum()) -> y[1:-1].sum()",
        "unwrap: np.ceil(abs(y[1:-1].sum()) / np.radians(k)) -> abs(y[1:-1].sum()) / np.radians(k)",
        "unwrap: i % 2 -> i",
        "unwrap: np.array(x, dtype=float) -> x",  # the input then used in place
        "rounding: np.ceil(abs(y[1:-1].sum()) / np.radians(k)) -> "
        "np.floor(abs(y[1:-1].sum()) / np.radians(k))",
        "rounding: int(np.ceil(abs(y[1:-1].sum()) / np.radians(k))) -> "
        "round(np.ceil(abs(y[1:-1].sum()) / np.radians(k)))",
        "drop: if x.sum() < 0: -> (removed)",  # an early return removed
        "drop: return None -> (removed)",
        "swap: range(n, len(y)) -> range(len(y), n)",  # arguments swapped
        "bound: range(n, len(y)) -> range(n + 1, len(y))",  # range ends +-1
        "bound: range(n, len(y)) -> range(n, len(y) - 1)",
        "boolop: y[i] >= 0 and i % 2 == 0 -> y[i] >= 0 or i % 2 == 0",
        "default: k=2 -> k=3",  # default values changed
        "default: k=2 -> k=4",
        "const: 2 -> 1",  # constants: +-1, 0/1, x2
        "const: 2 -> 4",
        "const: 0 -> 1",
        "inplace: x -> x changed in place",  # the input mutated in place
    ]
    missing = [e for e in expected if e not in found]
    assert not missing, missing


def test_slice_ends_move_by_one_and_the_region_is_respected():
    found = idents()
    assert "const: 1 -> 2" in found  # y[1:-1] -> y[2:-1] (literal ends are constants)
    assert "const: -1 -> -2" in found
    assert not any("Doc." in i for i in found)  # the docstring is outside the region
    region = solution_lines(SOURCE)
    assert SOURCE.splitlines()[region[0] - 1].strip().startswith("if x.sum()")


def test_mutants_are_distinct_and_compile():
    found = mutants(SOURCE, "f")
    assert len({m.ident for m in found}) == len(found) == len({m.source for m in found})
    for m in found:
        compile(m.source, m.ident, "exec")


def test_bad_arguments_are_refused_with_a_sentence():
    with pytest.raises(TypeError, match="source"):
        mutants(b"def f(): pass", "f")
    with pytest.raises(ValueError, match="'g'"):
        mutants(SOURCE, "g")


def test_every_exercise_has_an_oracle_with_seeded_inputs():
    names = [n for ex in EXERCISES.values() for n in ex]
    assert sorted(ORACLES) == sorted(names)
    for name in names:
        first = ORACLES[name].cases(np.random.default_rng(1), 0.1)
        again = ORACLES[name].cases(np.random.default_rng(1), 0.1)
        assert len(first) == len(again) >= 1, name


def test_same_compares_answers_not_their_containers():
    assert same([(0, 1), (2, 3)], np.array([[0, 1], [2, 3]]))
    assert same(np.bool_(True), True) and not same(1, True)
    assert not same(np.zeros((2, 2)), np.zeros((2, 3)))
    assert not same("descent", "wavefront") and not same(None, 0)
    assert same(float("nan"), float("nan")) and not same(1.0, 1.0 + 1e-6)


def test_the_survivors_file_is_well_formed_and_names_real_exercises():
    names = {n for ex in EXERCISES.values() for n in ex}
    listed = read_survivors()
    for (exercise, ident), reason in listed.items():
        assert exercise in names and ident and len(reason.split()) >= 3


@pytest.mark.parametrize("name", ["relax", "is_local_minimum"])
def test_the_checks_refuse_every_mutant_their_oracle_tells_apart(model_sources, name):
    row = judge(model_sources[name], scale=0.3)
    listed = read_survivors()
    survivors = [
        v.mutant.ident
        for v in row.verdicts
        if v.status == "survived" and (name, v.mutant.ident) not in listed
    ]
    assert row.killed >= 20 and not survivors, survivors


def test_check_mode_fails_on_an_unlisted_survivor_and_passes_otherwise(monkeypatch, capsys):
    import tools.mutation.__main__ as command
    from tools.mutation import Row, Verdict
    from tools.mutation.mutator import Mutant

    hole = Mutant("compare: a < b -> a <= b", "compare", "")
    rows = [Row("relax", mutants=1, survived=1, verdicts=[Verdict(hole, "survived", "input 3")])]
    monkeypatch.setattr(command, "run", lambda names, scale: rows)
    monkeypatch.setattr(command, "read_survivors", lambda: {})
    assert command.main(["--check"]) == 1
    assert "relax | compare: a < b -> a <= b" in capsys.readouterr().out
    assert command.main([]) == 0  # the table alone never fails
    listed = {("relax", hole.ident): "the text allows either"}
    monkeypatch.setattr(command, "read_survivors", lambda: listed)
    assert command.main(["--check"]) == 0
    rows[0].verdicts[0].status = "killed"  # a listed survivor that no longer survives
    assert command.main(["--check"]) == 1
    assert "no longer survive" in capsys.readouterr().out
