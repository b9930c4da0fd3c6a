"""The model's numbers have one home, pfsph.params: no other file of the package, the campaigns or the tests writes one.

Every number of pfsph.params with two significant digits or more (39.2, 16.9975, 0.078, 0.131, the
values of the calibration tables, ...) is a *model number*; the keys of a table (the s_ff or s_sf grid
it was measured on) are not.  The guard reads the syntax tree of every Python file of
``python/``, ``calibration/``, ``workflow/`` and ``tests/``: a float literal within a relative 5e-5 of
a model number (so ``39.20`` and ``3.92e1`` are caught too), and a number written in a string that is
not a docstring (LAMMPS text, an f-string), are offences.  Import the number from pfsph.params instead.

Some model numbers are also common numbers with other meanings (a quarter, box lengths of 16, 64 and
128 h, angles of 25 and 110 degrees): :data:`COMMON` lists them, and they are offences only where a name
says they are the model's (``sigma=0.25``, ``"sigma": 0.25``).

Allowed: ``python/pfsph/params.py`` (the home), a case of a campaign's table named by the value it ran
(``"slab-shared-s0.078": ("shared", 0.078, 4000)``: the record of a run keeps the value its name says), ``tests/reference_model.py`` (the independent oracle keeps
its own constants, to be checked against), this file (its probe), and a line that says why with the comment ``# literal: <why>``
(a deliberate bad input, a number of the paper quoted as the paper's).
"""

from __future__ import annotations

import ast
import dataclasses
import math
import re
from pathlib import Path

import pytest

from pfsph import params

REPO = Path(__file__).resolve().parents[2]
TREES = ("python", "calibration", "workflow", "tests")
HOME = REPO / "python" / "pfsph" / "params.py"
ORACLE = REPO / "tests" / "reference_model.py"
MARKER = "# literal:"
REL_TOL = 5e-5
#: model numbers that are common numbers too, and the names that make them the model's
COMMON = {0.25: ("sigma",), 16.0: (), 64.0: (), 128.0: (), 25.0: (), 110.0: ()}
_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")


def _significant_digits(value: float) -> int:
    digits = f"{abs(value):.10e}".split("e")[0].replace(".", "").rstrip("0")
    return len(digits)


def model_numbers() -> dict:
    """Model number -> where pfsph.params holds it, for every number of two significant digits or more."""
    found = {}

    def add(where, value):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return
        value = float(value)
        if value and math.isfinite(value) and _significant_digits(value) >= 2:
            found.setdefault(value, where)

    def walk(where, value):
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            for f in dataclasses.fields(value):
                walk(f"{where}.{f.name}", getattr(value, f.name))
        elif isinstance(value, dict):  # the values; the keys are the grid a table was measured on
            for key, item in value.items():
                walk(f"{where}[{key!r}]", item)
        elif isinstance(value, (tuple, list)):
            for k, item in enumerate(value):
                walk(f"{where}[{k}]", item)
        else:
            add(where, value)

    for name, value in vars(params).items():
        if not name.startswith("_") and not callable(value) and not isinstance(value, type(params)):
            walk(f"pfsph.params.{name}", value)
    return found


MODEL = model_numbers()


def _match(value: float):
    for number, where in MODEL.items():
        if math.isclose(value, number, rel_tol=REL_TOL, abs_tol=0.0):
            return number, where
    return None


def _docstrings(tree) -> set:
    return {id(node.body[0].value) for node in ast.walk(tree)
            if isinstance(node, (ast.Module, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)) and node.body
            and isinstance(node.body[0], ast.Expr) and isinstance(node.body[0].value, ast.Constant)}


def _named(parents: dict, node) -> str:
    """The name a literal is bound to: a keyword, a dict key, an assignment target; '' if none."""
    parent = parents.get(id(node))
    if isinstance(parent, ast.keyword):
        return parent.arg or ""
    if isinstance(parent, ast.Dict):
        for key, value in zip(parent.keys, parent.values):
            if value is node and isinstance(key, ast.Constant) and isinstance(key.value, str):
                return key.value
    if isinstance(parent, (ast.Assign, ast.AnnAssign)):
        targets = parent.targets if isinstance(parent, ast.Assign) else [parent.target]
        return " ".join(t.id if isinstance(t, ast.Name) else getattr(t, "attr", "") for t in targets)
    return ""


def _case_key(parents: dict, node) -> str:
    """The string key of the dict entry whose value holds ``node`` (a case of a campaign's table), or ''."""
    child, parent = node, parents.get(id(node))
    while parent is not None:
        if isinstance(parent, ast.Dict):
            for key, value in zip(parent.keys, parent.values):
                if value is child and isinstance(key, ast.Constant) and isinstance(key.value, str):
                    return key.value
        child, parent = parent, parents.get(id(parent))
    return ""


def offences(path: Path) -> list:
    """``path:line: <literal> is <where in pfsph.params>`` for every model number the file writes."""
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    tree = ast.parse(text)
    docstrings = _docstrings(tree)
    parents = {id(child): node for node in ast.walk(tree) for child in ast.iter_child_nodes(node)}
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Constant) or id(node) in docstrings:
            continue
        if isinstance(node.value, float) and not isinstance(node.value, bool):
            values = [(node.value, repr(node.value))]
        elif isinstance(node.value, str):
            values = [(float(t), t) for t in _NUMBER.findall(node.value) if "." in t or "e" in t.lower()]
        else:
            continue
        for value, token in values:
            hit = _match(value)
            if hit is None:
                continue
            number, where = hit
            if number in COMMON and not any(n in _named(parents, node) for n in COMMON[number]):
                continue
            if re.search(rf"(?<![\d.]){re.escape(f'{value:g}')}(?![\d])", _case_key(parents, node)):
                continue  # a case of a campaign named by the value it ran: the record of a run
            line = lines[node.lineno - 1] if node.lineno <= len(lines) else ""
            if MARKER in line:
                continue
            out.append(f"{path.relative_to(REPO)}:{node.lineno}: {token} is {where}")
    return out


def test_the_guard_catches_a_model_number_however_it_is_written(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text('"""39.2 in a docstring is prose."""\n'
                     "a = 39.20\nb = 3.92e1\nc = f'pair_coeff * * {a} 16.9975'\n"
                     "d = dict(sigma=0.25)\ne = 0.25  # a quarter\nf = 0.078  # literal: a deliberate copy\n"
                     "g = 17.0\nh = {'slab-s0.078': (0.078, 1), 'slab-s0.05': (0.078, 2)}\n")
    probe = probe.rename(REPO / "tests" / f"_probe_{tmp_path.name}.py")
    try:
        found = offences(probe)
    finally:
        probe.unlink()
    assert [f.split(": ", 1)[1] for f in found] == [
        "39.2 is pfsph.params.NUMBER_DENSITY", "39.2 is pfsph.params.NUMBER_DENSITY",
        "16.9975 is pfsph.params.VDW_SCALE", "0.25 is pfsph.params.PAPER.sigma",
        "0.078 is pfsph.params.CALIBRATED.s_ff"], found


def test_the_model_numbers_are_the_ones_that_identify_the_model():
    for number in (params.NUMBER_DENSITY, params.VDW_SCALE, params.CALIBRATED.s_ff, params.PAPER_LITERAL.sigma,
                   params.PAPER.g_sliding, params.PAPER.g_critical, params.KERNEL_CONSTANT):
        assert number in MODEL
    assert 0.01 not in MODEL and 2.0 not in MODEL  # one significant digit: too common to be the model's


@pytest.mark.parametrize("tree", TREES)
def test_no_model_number_outside_pfsph_params(tree):
    found = []
    for path in sorted((REPO / tree).rglob("*.py")):
        if path in (HOME, ORACLE, Path(__file__).resolve()) or path.name.startswith("_probe_"):
            continue
        found += offences(path)
    assert found == [], f"{len(found)} model numbers outside pfsph.params (import them from there):\n" + "\n".join(found)
