"""Rules of issue 7 for the RAPID library itself (rapid/*.mod, rapid/rw6/*.mod), on the AST.

Each rule is one a controller may enforce or a reader relies on: RAISE with a number never in
an ERROR handler, no handler that only passes errors on, no robot motion from a FUNC, module
names unlike any routine, no datum named like a data type, no Max/Min, and no module VAR that
could carry state from one call to the next (only booked error numbers and LinAlgQR's
scratch arrays, which every call writes before it reads them).
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterator
from pathlib import Path

import pytest
from spherecal.rapid import ast as A
from spherecal.rapid.parser import parse_module
from spherecal.rapid.types import BUILTIN_TYPES

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "rapid").glob("*.mod")) + sorted((ROOT / "rapid" / "rw6").glob("*.mod"))
MODULES = [parse_module(p.read_text(encoding="latin-1"), str(p)) for p in FILES]
ROUTINES = [r for m in MODULES for r in m.routines]
MOVES = {"movel", "movej", "moveabsj", "movec", "searchl", "softact", "softdeact"}
SCRATCH = {"lsr", "lsqtb", "lsnorm2"}


def statements(body: object) -> Iterator[A.Stmt]:
    """Every statement in body (a statement or nested lists/tuples of them), nested ones
    included: IF branches, loop bodies, TEST cases."""
    if isinstance(body, A.Stmt):
        yield body
        for f in dataclasses.fields(body):
            yield from statements(getattr(body, f.name))
    elif isinstance(body, list | tuple):
        for item in body:
            yield from statements(item)


def calls(r: A.Routine) -> set[str]:
    return {s.name.lower() for s in statements(r.body) if isinstance(s, A.Call)}


def test_the_files_parse_and_have_handlers_to_check():
    assert {m.name for m in MODULES} == {
        "LinAlgQR",
        "SphereFit",
        "scProbe",
        "scLocate",
        "TcpCalib",
        "WobjCalib",
        "scFlow",
        "FitSphereRW6",
    }
    assert sum(r.error is not None for r in ROUTINES) >= 5


@pytest.mark.parametrize("r", [r for r in ROUTINES if r.error], ids=lambda r: r.name)
def test_handlers_raise_no_number_and_do_more_than_pass_on(r: A.Routine):
    body = r.error.body
    raises = [s for s in statements(body) if isinstance(s, A.Raise)]
    assert all(s.expr is None for s in raises)
    assert not (len(body) == 1 and isinstance(body[0], A.Raise))


def test_no_func_moves_the_robot():
    procs = {r.name.lower(): r for r in ROUTINES}

    def moves(name: str, seen: frozenset[str] = frozenset()) -> bool:
        r = procs.get(name)
        if r is None or name in seen:
            return name in MOVES
        return any(moves(c, seen | {name}) for c in calls(r))

    for r in ROUTINES:
        if r.kind == "PROC":
            continue
        assert not any(moves(c) for c in calls(r)), r.name


def test_module_names_differ_from_routine_and_data_names():
    names = {r.name.lower() for r in ROUTINES} | {d.name.lower() for m in MODULES for d in m.data}
    assert not names & {m.name.lower() for m in MODULES}


def test_no_datum_or_parameter_is_named_like_a_type():
    types = set(BUILTIN_TYPES) | {rec.name.lower() for m in MODULES for rec in m.records}
    names = {d.name.lower() for m in MODULES for d in m.data}
    for r in ROUTINES:
        names |= {p.name.lower() for p in r.params} | {d.name.lower() for d in r.decls}
    assert not names & types


def test_records_are_global_and_prefixed():
    """No source confirms that LOCAL applies to a RECORD (docs/rapid-assumptions.md, o): our
    records are global, with the prefix."""
    records = [rec for m in MODULES for rec in m.records]
    assert {rec.name for rec in records} == {
        "scsphfit",
        "scprbargs",
        "scprbtouch",
        "sclocargs",
        "sctcpres",
        "sctcpargs",
        "sctcpsph",
        "scwobjres",
        "scflowres",
        "scflowargs",
    }
    assert not any(rec.local for rec in records)


def test_no_max_or_min():
    for p in FILES:
        text = re.sub(r"!.*", "", p.read_text(encoding="latin-1"))
        assert not re.search(r"\b(max|min)\s*\(", text, re.I), p.name


def test_module_vars_are_error_numbers_or_scratch():
    for m in MODULES:
        for d in m.data:
            if d.storage == "VAR":
                assert d.type_name.lower() == "errnum" or d.name.lower() in SCRATCH, d.name


def const_value(name: str) -> float:
    """The literal value of the library's CONST num ``name`` (declared once, in one module)."""
    (decl,) = [d for m in MODULES for d in m.data if d.storage == "CONST" and d.name == name]
    assert isinstance(decl.init, A.NumLit), name
    return decl.init.value


def test_each_capacity_fits_the_one_below_it():
    """scFitSphere passes up to SC_FIT_MAXPTS rows to scLsqSolve3 (LinAlgQR), which refuses
    more than SC_LSQ_MAXROWS; ProbeSphere's points go to scFitSphere; scTcpSolve passes
    3 * SC_TCP_MAXPOSES rows to scLsqSolve. The constants live in
    different modules, so only this test keeps them in order."""
    assert const_value("SC_FIT_MAXPTS") <= const_value("SC_LSQ_MAXROWS")
    assert const_value("SC_PRB_MAXPTS") <= const_value("SC_FIT_MAXPTS")
    # scTcpSolve: 3 rows per pose
    assert 3 * const_value("SC_TCP_MAXPOSES") <= const_value("SC_LSQ_MAXROWS")


def test_a_locating_push_stays_within_the_deepest_push():
    """scLocateSphere pushes at most one step plus the undetected depth (< FreeTol <
    SC_LOC_STEP) past the contact: two steps must fit in SC_PRB_MAXPUSH (scProbe.mod)."""
    assert 2 * const_value("SC_LOC_STEP") <= const_value("SC_PRB_MAXPUSH")


def test_loops_that_count_down_say_their_step():
    """A FOR from a computed start to a literal end counts down: the -1 default step is only
    remembered (docs/rapid-assumptions.md, e2), so the library writes STEP -1."""
    loops = [s for r in ROUTINES for s in statements(r.body) if isinstance(s, A.For)]
    down = [s for s in loops if isinstance(s.stop, A.NumLit) and not isinstance(s.start, A.NumLit)]
    assert len(down) >= 2
    assert all(s.step is not None for s in down)


#: The longest pendant row (docs/rapid-assumptions.md, k), and what a number adds to one:
#: NumToStr / \Num at most 8 characters, \Pos three of them in brackets.
PENDANT_ROW = 40
NUMBER_TEXT = 8
EXAMPLES = sorted(Path(__file__).parent.glob("*_integrator.mod"))


def pendant_row_bound(statement: str) -> int:
    """The longest row a TPWrite statement can show: its string literals plus the numbers."""
    literals = sum(len(s) for s in re.findall(r'"([^"]*)"', statement))
    numbers = len(re.findall(r"NumToStr\(|\\Num:=|\\Dnum:=", statement))
    return literals + NUMBER_TEXT * numbers + (3 * NUMBER_TEXT + 4) * statement.count("\\Pos:=")


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_the_examples_pendant_rows_fit(path: Path):
    """The shipped integrator examples (docs/api.md shows them) teach integrators the
    pattern: every TPWrite row they write stays within PENDANT_ROW."""
    text = path.read_text(encoding="latin-1")
    rows = re.findall(r"\bTPWrite\b[^;]*;", text)
    assert rows
    assert [r for r in rows if pendant_row_bound(r) > PENDANT_ROW] == []


def test_the_row_bound_counts_literals_and_numbers():
    assert pendant_row_bound('TPWrite "abc" + NumToStr(x, 0) + "d";') == 4 + NUMBER_TEXT
    assert pendant_row_bound('TPWrite "Ball " \\Pos:=p;') == 5 + 28
