"""Bad cases, cards and the files they name are refused by the configuration layer
(foamsmc.config, foamsmc.units) the way docs/refuses.md says: an InputError that starts with
the file, names the key or line and what was expected, at once (no hang), nothing written.
One test per family; each draws several members of its family, not only the one reported."""

from __future__ import annotations

import signal
import time
import typing
from pathlib import Path

import pydantic
import pytest
import yaml

from foamsmc import units
from foamsmc.cli import main
from foamsmc.config import yamlio
from foamsmc.config.case import Case, load_case
from foamsmc.config.material import load_material
from foamsmc.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
TINY = ROOT / "tests" / "cases" / "tiny_strip.yaml"
CARD = ROOT / "foamsmc" / "cards" / "UPPH-GF-SMC.yaml"
PASSWD = "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n"


@pytest.fixture(autouse=True)
def no_hang():
    """Every test here must end in seconds: a hang (pint evaluating 9**9**9, an alias bomb
    walked) fails it instead of stalling the suite."""
    def stop(*_):
        raise TimeoutError("took more than 10 s: a hang")
    old = signal.signal(signal.SIGALRM, stop)
    signal.alarm(10)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, old)


_PARSED: dict = {}


@pytest.fixture(autouse=True)
def fast_yaml(monkeypatch):
    """Parse each YAML text once (the case and card are read for each of many overrides;
    the reader itself is what families 2 and 4 test, on texts of their own)."""
    import copy
    real = yamlio.load

    def load(text, file):
        if (text, file) not in _PARSED:
            _PARSED[text, file] = real(text, file)
        data, node = _PARSED[text, file]
        return copy.deepcopy(data), node
    monkeypatch.setattr(yamlio, "load", load)


def _case(tmp_path: Path, edit=None, text: str | None = None, name="c.yaml") -> Path:
    """The tiny strip (its card spliced in when ``edit`` needs it) edited by ``edit(data)``."""
    f = tmp_path / name
    if text is not None:
        f.write_text(text)
        return f
    data = yaml.safe_load(TINY.read_text())
    if edit:
        edit(data)
    f.write_text(yaml.safe_dump(data, sort_keys=False))
    return f


def _refused(fn, *args, match: str | None = None, start: str | Path | None = None) -> str:
    with pytest.raises(InputError) as exc:
        fn(*args)
    msg = str(exc.value)
    if start is not None:
        assert msg.startswith(str(start)), msg
    if match is not None:
        assert match in msg, msg
    return msg


def _cli(capsys, argv) -> str:
    """stderr of a refused command: exit code 2, no traceback."""
    try:
        code = main(argv)
    except SystemExit as exc:                      # argparse's refusals
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    return err


# ------------------------------------------------------------------ 1. --set list indices
@pytest.mark.parametrize("index", ["²", "٣", "１", "𝟙", "1²", "-1", "+1", "0x1", "9" * 5000])
def test_set_list_indices_are_ascii_decimal_digits(capsys, tmp_path, index):
    item = f"press.profile.{index}.0=1 mm"
    msg = _refused(load_case, TINY, [item], start=TINY, match="needs an index 0 ... 1")
    assert "key 'press.profile." in msg
    out = tmp_path / "out"
    err = _cli(capsys, ["oned", str(TINY), "--set", item, "-o", str(out)])
    assert err.startswith(f"foamsmc: error: {TINY}") and not out.exists()
    assert load_case(TINY, ["press.profile.1.0=0 mm"]).press.profile[1][0] == 0.0


# ------------------------------------------------------------------ 2. nesting and aliases
LAUGHS = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]\n" for i in range(1, 9))


@pytest.mark.parametrize("text, expect", [
    ("name: " + "[" * 3000, "nested deeper than 32 levels"),
    ("name: " + "{a: " * 3000, "nested deeper than 32 levels"),
    ("name: " + "[" * 33 + "]" * 33 + "\n", "nested deeper than 32 levels"),
    ("a: &a [[[[[[[[[[[[[[[[[[[[x]]]]]]]]]]]]]]]]]]]]\nb: [[[[[[[[[[[[[[*a]]]]]]]]]]]]]]\n",
     "through the alias *a"),
    (LAUGHS, "more than 200000 values"),
    ("a: &a [x]\nb: &b {k: *a, l: *b}\n", "inside its own anchor"),
    ("a: &a [*a]\n", "inside its own anchor"),
    ("a: *nowhere\n", "has no anchor"),
    ("a: " + "9" * 5000 + "\n", "not valid YAML"),
])
def test_deep_nesting_and_alias_expansion_are_refused_quickly(tmp_path, capsys, text, expect):
    f = _case(tmp_path, text=text)
    t0 = time.perf_counter()
    _refused(load_case, f, start=f, match=expect)
    assert time.perf_counter() - t0 < 2
    # the same value through --set names the --set item
    if "\n" not in text.rstrip("\n") and text.startswith("name: "):
        _refused(load_case, TINY, ["description=" + text[6:]], start=TINY, match=expect)
    out = tmp_path / "out"
    assert _cli(capsys, ["oned", str(f), "-o", str(out)]).startswith(f"foamsmc: error: {f}")
    assert not out.exists()


def test_aliases_within_the_limits_are_read_as_copies(tmp_path):
    """A modest alias is fine, and its value is a copy: --set one use leaves the other."""
    text = TINY.read_text().replace("  sensors:\n", "  sensors: &s\n") + "\nspare: *s\n"
    f = _case(tmp_path, text=text)
    doc = yamlio.Document.read(f)
    assert doc.data["spare"] == doc.data["geometry"]["sensors"]
    changed = doc.override(["geometry.sensors.P1=16 mm"]).data
    assert changed["geometry"]["sensors"]["P1"] == "16 mm" and changed["spare"]["P1"] == "15 mm"


# ------------------------------------------------------------------ 3. quantities
HOSTILE = ["9**9**9 mm", "9^9^9 mm", "(9**9**9) mm", "1 mm**9**9**9", "1 mm^9^9^9",
           "1 m^(9**9)", "2*3 mm", "1e3*1e3 mm", "1 mm + 1 mm", "1 m^99", "1 m**-99",
           "10**400 mm", "1 " + "m*" * 60 + "m", "１ mm", "1,5 mm", "0x10 mm", "mm"]


@pytest.mark.parametrize("text", HOSTILE)
def test_quantities_are_a_number_and_a_unit_never_an_expression(text):
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match="expected a length"):
        units.parse(text, "length")
    assert time.perf_counter() - t0 < 0.5


@pytest.mark.parametrize("text, dim, si", [
    ("1480 kg/m^3", "density", 1480.0), ("1530 J/(kg K)", "specific heat", 1530.0),
    ("1e-3 m**2/s", "kinematic viscosity", 1e-3), ("0.03 mm^2", "area", 3e-8),
    ("0.03 mm²", "area", 3e-8), ("403 W/(m^2 K)", "heat transfer coefficient", 403.0),
    ("3.0 MN s/m^3", "friction coefficient", 3e6), ("0.1 1/s", "rate", 0.1),
    ("1 kg m^-3", "density", 1.0), ("4.5mm", "length", 4.5e-3), ("-1 mm/s", "velocity", -1e-3),
    ("145 °C", "temperature", 418.15), ("23 %", "dimensionless", 0.23),
    ("1.5E+3 kN", "force", 1.5e6),
])
def test_units_with_small_powers_keep_working(text, dim, si):
    assert units.parse(text, dim) == pytest.approx(si, rel=1e-12)


def test_power_expressions_are_refused_in_cases_cards_and_options(tmp_path, capsys):
    f = _case(tmp_path, lambda d: d["geometry"].update(tool_length="9**9**9 mm"))
    _refused(load_case, f, start=f, match="key 'geometry.tool_length' (line ")
    _refused(load_case, TINY, ["geometry.tool_length=9**9**9 mm"], start=TINY,
             match="geometry.tool_length")
    card = tmp_path / "card.yaml"
    card.write_text(CARD.read_text().replace("D1: 72 kPa s", "D1: 9**9**9 kPa s"))
    _refused(load_material, card, start=card, match="key 'viscosity.D1' (line ")
    _refused(load_material, CARD, ["compaction.tables.interpolation.pressure_unit=bar**9**9"],
             start=CARD, match="compaction")
    out = tmp_path / "fit"
    err = _cli(capsys, ["fit", "compaction", str(ROOT / "data" / "compaction_trials.csv"),
                        "--p-max", "9**9**9 bar", "-o", str(out)])
    assert "--p-max" in err and "9**9**9 bar" in err and not out.exists()
    mesh = tmp_path / "part.vtu"
    mesh.write_text("x")
    err = _cli(capsys, ["export", str(tmp_path), "--map", str(mesh), "--mesh-unit",
                        "mm**9**9**9", "-o", str(tmp_path / "o.vtu")])
    assert "--mesh-unit" in err


# ------------------------------------------------------------------ 4. merge keys
@pytest.mark.parametrize("text, line, first", [
    ("name: m\ngeometry:\n  <<: {tool_length: 300 mm}\n  tool_length: 200 mm\n", 4, 3),
    ("name: m\ngeometry:\n  <<: [{tool_length: 300 mm}, {tool_length: 250 mm}]\n", 3, 3),
    ("base: &g {tool_length: 1 m}\ngeometry:\n  <<: *g\n  tool_length: 200 mm\n", 4, 1),
    ("a: &a {k: 1}\nb: &b {<<: *a}\nc:\n  <<: *b\n  k: 2\n", 5, 1),
])
def test_a_key_repeated_through_a_merge_key_is_refused(tmp_path, text, line, first):
    f = _case(tmp_path, text=text)
    msg = _refused(yamlio.Document.read, f, start=f"{f}:{line}",
                   match=f"key '{'k' if 'k:' in text else 'tool_length'}' given twice "
                         f"(first on line {first}")
    assert "merge key '<<'" in msg
    _refused(load_case, f, start=f"{f}:{line}", match="given twice")


def test_keys_equal_once_read_are_one_key(tmp_path):
    f = _case(tmp_path, text="name: a\nsensors: {1: x, 0x1: y}\n")
    _refused(yamlio.Document.read, f, start=f"{f}:2", match="given twice")
    f = _case(tmp_path, text="a: {True: 1, true: 2}\n")
    _refused(yamlio.Document.read, f, match="given twice")


def test_a_merge_without_repeated_keys_is_read(tmp_path):
    text = "x-p: &p {P1: 15 mm}\n" + TINY.read_text().replace(
        "  sensors:\n    P1: 15 mm\n", "  sensors:\n    <<: *p\n")
    f = _case(tmp_path, text=text)
    doc = yamlio.Document.read(f)
    assert doc.data["geometry"]["sensors"]["P1"] == "15 mm"
    assert "<<" not in doc.data["geometry"]["sensors"]
    assert doc.line(("geometry", "sensors", "P1")) == 1         # where its value is written


# ------------------------------------------------------------------ 5. bounds
@pytest.mark.parametrize("items, key, expect", [
    (["numerics.foam.cells_x=1000000000"], "numerics.foam.cells_x", "less than or equal to"),
    (["numerics.oned.cells=1000000000"], "numerics.oned.cells", "less than or equal to"),
    (["numerics.oned={dt_min: 1 s, dt_max: 1 ms}"], "numerics.oned.dt_min", "dt_min <= dt_max"),
    (["press.controller=pi_paper", "press.P_p=-1e300"], "press.P_p", "greater than or equal"),
    (["press.P_i=1e300"], "press.P_i", "less than or equal"),
    (["material.fibers.youngs_modulus=1e30 GPa"], "material.fibers.youngs_modulus",
     "not a plausible value"),
    (["numerics.foam.processors=41"], "numerics.foam.processors", "one processor per cell"),
    (["numerics.foam={dimension: 3d, cells_x: 20000, cells_y: 1000, cells_z: 1000}"],
     "numerics.foam", "at most 5000000"),
    (["output.max_time=1 h", "numerics.foam.write_interval=1 ms"],
     "numerics.foam.write_interval", "time folders"),
    (["numerics.oned={grid: stretched, cells: 2000}"], "numerics.oned.cells", "dense"),
    (["bundles.seed=-1"], "bundles.seed", "greater than or equal to 0"),
    (["bundles.seed=4294967296"], "bundles.seed", "less than or equal"),
])
def test_values_outside_their_bounds_are_refused(items, key, expect):
    msg = _refused(load_case, TINY, items, start=TINY, match=expect)
    assert f"key '{key}'" in msg and "(from --set" in msg


def _leaf(annotation, metadata):
    """'number', the unit of a quantity, or None (not a number field)."""
    candidates = [(annotation, metadata)]
    for a in typing.get_args(annotation):
        if typing.get_origin(a) is typing.Annotated:
            candidates.append((typing.get_args(a)[0], a.__metadata__))
        else:
            candidates.append((a, ()))
    for t, meta in candidates:
        for m in meta:
            schema = getattr(m, "json_schema", None)
            if schema and schema.get("description") in units.SI:
                return units.EXAMPLE[schema["description"]].split(" ", 1)[1]
        if t in (int, float):
            return "number"
    return None


def _numeric_fields(model, prefix=()):
    """(dotted path, unit or 'number') of every number field of a model and its sections."""
    for name, field in model.model_fields.items():
        path = prefix + (field.alias or name,)
        ann = field.annotation
        sub = next((a for a in (ann, *typing.get_args(ann)) if isinstance(a, type)
                    and issubclass(a, pydantic.BaseModel)), None)
        if sub is not None:
            yield from _numeric_fields(sub, path)
        elif (leaf := _leaf(ann, field.metadata)) is not None:
            yield ".".join(path), leaf


#: Numbers in lists, which the sweep over fields does not reach.
LIST_ITEMS = {
    "output.profile_times": "[{v} s]", "bundles.tagged": "[{v}]",
    "press.profile": "[[{v} mm, -1 mm/s]]", "geometry.sensors.P1": "{v} mm",
    "material.compaction.tables.interpolation.hencky_strain": "[0, {v}]",
    "material.compaction.tables.interpolation.pressure": "[0, {v}]",
}


def test_every_number_of_the_case_and_card_has_bounds():
    """Sweep: every number and quantity field of the schemas (found from the models, so a
    field added later is swept too) refuses 1e30 and -1e30 in its unit, naming its key."""
    fields = dict(_numeric_fields(Case))
    assert {"numerics.foam.cells_x", "press.P_p", "material.fibers.youngs_modulus",
            "bundles.seed", "numerics.oned.dt_min", "material.viscosity.alpha1",
            "press.pi.K_p", "numerics.foam.vent_open_to_end"} <= set(fields), sorted(fields)
    assert len(fields) > 60
    items = [(path, ("{v}" if unit == "number" else "{v} " + unit)) for path, unit in
             fields.items()] + list(LIST_ITEMS.items())
    for path, form in items:
        for v in ("1e30", "-1e30", "1000000000000000000000000000000"):
            if "{v} " in form and not v.startswith(("1e", "-1e")):
                continue
            item = f"{path}={form.format(v=v)}"
            with pytest.raises(InputError) as exc:
                load_case(TINY, ["bundles={}", item])
            msg = str(exc.value)
            assert path in msg or path.rsplit(".", 1)[0] in msg, (item, msg)


# ------------------------------------------------------------------ 6. strict numbers
@pytest.mark.parametrize("item, expect", [
    ("numerics.foam.processors=yes", "got the text 'yes'"),
    ("numerics.foam.cells_x=no", "got the text 'no'"),
    ("numerics.foam.cells_x=true", "YAML boolean"),
    ("numerics.foam.cells_x='40'", "a number in quotes is text"),
    ("numerics.oned.cells=40.5", "a whole number"),
    ("press.P_p='0.5'", "a number in quotes is text"),
    ("press.P_p=on", "got the text 'on'"),
    ("press.P_p=false", "YAML boolean"),
    ("press.P_p=0.5 mm", "without a unit"),
    ("press.pi.K_p=[1]", "expected a number"),
    ("material.fibers.shape_factor=yes", "got the text 'yes'"),
    ("material.fibers.shape_factor=TRUE", "YAML boolean"),
    ("material.fibers.volume_fraction='0.2'", "a number in quotes is text"),
    ("material.compaction.tables.interpolation.hencky_strain=[0, '-0.1']", "quotes"),
    ("numerics.foam.compaction=1", "expected true or false"),
    ("bundles.contact='yes'", "expected true or false"),
    ("geometry.tool_length=200", "the unit is missing"),
    ("geometry.tool_length=true", "expected a length"),
])
def test_booleans_and_text_are_not_numbers(item, expect):
    msg = _refused(load_case, TINY, [item], start=TINY, match=expect)
    assert f"key '{item.split('=')[0]}" in msg


def test_numbers_are_read_as_yaml_1_2_writes_them(tmp_path):
    """Plain 1e-3 is a number (PyYAML's YAML 1.1 would read the text '1e-3'), 010 is ten."""
    f = _case(tmp_path, lambda d: d["numerics"].update(
        oned={"change_tolerance": 1e-3, "cells": 10}))
    f.write_text(f.read_text().replace("0.001", "1e-3").replace("cells: 10", "cells: 010"))
    case = load_case(f)
    assert case.numerics.oned.change_tolerance == 1e-3 and case.numerics.oned.cells == 10


# ------------------------------------------------------------------ 7. orientation files
ROW = "x,y,z,A11,A22,A33,A12,A23,A13\n"


@pytest.mark.parametrize("rows, expect", [
    ("0,0,0,1.5,-0.5,0,0,0,0\n", "eigenvalues of A are -0.5, 0, 1.5"),
    ("0,0,0,0.5,0.5,0,100,0,0\n", "eigenvalues of A are -99.5"),
    ("0,0,0,0.5,0.5,0,0,0,0.6\n", "eigenvalues"),
    ("0,0,0,0.6,0.41,-0.01,0,0,0\n", "eigenvalues"),
    ("0,0,0,1,1,1,0,0,0\n", "trace of A is 3"),
    ("0,0,0,0.5,0.5,1e-3,0,0,0\n", "trace of A is 1.001"),
])
def test_orientation_rows_that_are_not_orientation_tensors(tmp_path, capsys, rows, expect):
    o = tmp_path / "o.csv"
    o.write_text("# a comment line\n" + ROW + "0,0,0,0.5,0.5,0,0,0,0\n" + rows)
    f = _case(tmp_path, lambda d: d.update(fibers={"initial_orientation": "o.csv"}))
    msg = _refused(load_case, f, start=f, match=expect)
    assert f"{o}:4" in msg and "key 'fibers.initial_orientation'" in msg
    assert "expected an orientation tensor" in msg
    out = tmp_path / "case"
    _cli(capsys, ["build-case", str(f), "-o", str(out)])
    assert not out.exists()


def test_orientation_files_within_the_tolerance_and_other_files(tmp_path):
    o = tmp_path / "o.csv"
    o.write_text(ROW + "0,0,0,0.5000004,0.4999999,-0.0000003,0,0,0\n0,0,0,0.9,0.1,0,0.3,0,0\n")
    f = _case(tmp_path, lambda d: d.update(fibers={"initial_orientation": "o.csv"}))
    assert load_case(f).fibers.initial_orientation == str(o)
    o.write_text(PASSWD)
    msg = _refused(load_case, f, start=f, match="expected an orientation file")
    assert "root:x" not in msg and "daemon" not in msg
    o.unlink()
    o.mkdir()
    _refused(load_case, f, start=f, match="folder")


# ------------------------------------------------------------------ 8. messages
@pytest.mark.parametrize("material, expect", [
    ("NO-SUCH-CARD", "no material card named 'NO-SUCH-CARD'"),
    ("/tmp", "/tmp is a folder, not a card"),
    ('""', "an empty card name"),
    ("'   '", "an empty card name"),
    ("missing/card.yaml", "no such card file"),
    (".", "is a folder"),
])
def test_a_card_that_cannot_be_found_names_the_case_and_key(tmp_path, capsys, material, expect):
    f = _case(tmp_path, text=TINY.read_text().replace("material: UPPH-GF-SMC",
                                                      f"material: {material}"))
    line = TINY.read_text().splitlines().index("material: UPPH-GF-SMC") + 1
    _refused(load_case, f, start=f"{f}:{line}: key 'material'", match=expect)
    _refused(load_case, TINY, [f"material={material}"], start=f"{TINY}: key 'material'",
             match=expect)
    assert "(from --set material=" in _refused(load_case, TINY, [f"material={material}"])
    out = tmp_path / "out"
    _cli(capsys, ["oned", str(f), "-o", str(out)])
    assert not out.exists()
    assert load_case(TINY, ["material=UPPH-GF-SMC"]).material.name == "UPPH-GF-SMC"


def test_a_bundle_seed_is_refused_with_its_key_and_line(tmp_path):
    text = TINY.read_text() + "\nbundles:\n  seed: -1\n"
    f = _case(tmp_path, text=text)
    _refused(load_case, f, start=f, match=f"key 'bundles.seed' (line {text.count(chr(10))})")


@pytest.mark.parametrize("content", [PASSWD, "\x00\x01binary", "a,b\n1,2\n", "",
                                     b"\xff\xfe\x00garbage"])
def test_a_compaction_table_file_that_is_not_one_is_not_echoed(tmp_path, capsys, content):
    t = tmp_path / "table.csv"
    t.write_bytes(content if isinstance(content, bytes) else content.encode())
    card = tmp_path / "card.yaml"
    data = yaml.safe_load(CARD.read_text())
    data["compaction"]["tables"]["interpolation"] = {"file": "table.csv"}
    card.write_text(yaml.safe_dump(data, sort_keys=False))
    msg = _refused(load_material, card, start=card,
                   match="key 'compaction.tables.interpolation.file'")
    assert str(t) in msg
    assert "root:x" not in msg and "daemon" not in msg and "garbage" not in msg
    err = _cli(capsys, ["material", "show", str(card)])
    assert "root:x" not in err


def test_messages_stay_short_whatever_the_value(tmp_path):
    msg = _refused(load_case, TINY, ["geometry.tool_length=" + "1" * 10000 + " mm"])
    assert len(msg) < 1000
    msg = _refused(load_case, TINY, ["numerics.foam.cells_x=" + "9" * 4000])
    assert len(msg) < 1000


# ------------------------------------------------------------------ 9. sizes, switches, cards
@pytest.mark.parametrize("item, expect", [
    ("geometry.stack_height=1e-300 mm", "expected from 0.1 mm to 200 mm"),
    ("geometry.stack_height=1 nm", "expected from 0.1 mm to 200 mm"),
    ("geometry.stack_height=0.05 mm", "expected from 0.1 mm to 200 mm"),
    ("geometry.tool_width=1e-320 m", "expected from 1 mm to 1e+04 mm"),
    ("geometry.tool_length=0.5 mm", "expected from 1 mm to 1e+04 mm"),
    ("geometry.stack_length=1 um", "expected from 1 mm to 1e+04 mm"),
    ("numerics.foam.strip_width=1e-9 m", "expected from 1 mm to 1e+04 mm"),
    ("material.fibers.length=1 nm", "expected from 0.1 mm to 1000 mm"),
    ("material.fibers.bundle_thickness=1e-12 m", "expected from 0.001 mm to 10 mm"),
])
def test_lengths_have_a_physical_lower_bound(tmp_path, capsys, item, expect):
    """A stack of 1e-300 mm or 1 nm broke the 1D model (infs in solve_banded, a division by
    zero); a 1e-320 m tool was accepted: every size has a lower bound, in the range's form."""
    key = item.split("=")[0]
    _refused(load_case, TINY, [item], start=f"{TINY}: key '{key}'", match=expect)
    out = tmp_path / "out"
    for cmd in (["oned", str(TINY), "-q"], ["build-case", str(TINY)]):
        err = _cli(capsys, cmd + ["--set", item, "-o", str(out)])
        assert f"key '{key}'" in err and expect in err and not out.exists()
    assert load_case(TINY, ["geometry.stack_height=0.1 mm"]).geometry.stack_height == 1e-4


@pytest.mark.parametrize("error", [ZeroDivisionError("float division by zero"),
                                   ValueError("array must not contain infs or NaNs"),
                                   __import__("numpy").linalg.LinAlgError("singular matrix")])
def test_a_numerical_breakdown_of_the_1d_model_names_the_case_and_time(tmp_path, capsys,
                                                                       monkeypatch, error):
    from foamsmc.oned import model

    calls = {"n": 0}
    real = model.Model.residual

    def residual(self, *args, **kw):
        calls["n"] += 1
        if calls["n"] > 30:
            raise error
        return real(self, *args, **kw)
    monkeypatch.setattr(model.Model, "residual", residual)
    out = tmp_path / "out"
    try:
        code = main(["oned", str(TINY), "-q", "-o", str(out)])
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err + (code if isinstance(code, str) else "")
    assert code not in (0, None), err
    assert "Traceback" not in err
    assert str(TINY) in err and "tiny_strip" in err and "after t = " in err, err
    assert type(error).__name__ in err, err
    assert not out.exists()


def test_a_non_finite_1d_state_is_a_breakdown(monkeypatch):
    import numpy as np

    from foamsmc.oned import model, solver

    real = model.Model.step

    def step(self, *args, **kw):
        got = real(self, *args, **kw)
        if got is not None:
            got[0].rho[0] = np.nan
        return got
    monkeypatch.setattr(model.Model, "step", step)
    with pytest.raises(solver.NumericalBreakdown, match=r"after t = 0 s .*non-finite"):
        solver.run(load_case(TINY), progress=False)


@pytest.mark.parametrize("word", ["on", "off", "yes", "no", "On", "OFF", "Yes", "y", "n"])
def test_a_switch_is_true_or_false_only(tmp_path, capsys, word):
    """docs/refuses.md: anything but true/false for a switch is refused; YAML 1.1 read
    ``inertia: on`` as true."""
    text = TINY.read_text().replace("numerics:\n", f"numerics:\n  oned:\n    inertia: {word}\n")
    f = _case(tmp_path, text=text)
    line = text.splitlines().index(f"    inertia: {word}") + 1
    _refused(load_case, f, start=f, match=f"key 'numerics.oned.inertia' (line {line}): "
                                          f"expected true or false, got '{word}'")
    _refused(load_case, TINY, [f"bundles.contact={word}"],
             match=f"key 'bundles.contact' (from --set bundles.contact={word}): expected true")
    out = tmp_path / "out"
    err = _cli(capsys, ["oned", str(f), "-q", "-o", str(out)])
    assert "numerics.oned.inertia" in err and not out.exists()
    msg = _refused(load_case, TINY, [f"numerics.foam.processors={word}"],
                   match="key 'numerics.foam.processors'")
    assert "expected a whole number" in msg
    assert yamlio.load(f"a: {word}", "x")[0] == {"a": word}


@pytest.mark.parametrize("word, value", [("true", True), ("True", True), ("TRUE", True),
                                         ("false", False), ("False", False),
                                         ("FALSE", False)])
def test_true_and_false_are_the_booleans(word, value):
    assert yamlio.load(f"a: {word}", "x")[0] == {"a": value}
    assert load_case(TINY, [f"numerics.oned.inertia={word}"]).numerics.oned.inertia is value


def test_every_shipped_case_and_card_still_loads():
    cases = sorted((ROOT / "cases").glob("*.yaml")) + sorted((ROOT / "tests" / "cases").glob("*.yaml"))
    cards = sorted((ROOT / "foamsmc" / "cards").glob("*.yaml"))
    assert cases and cards
    for f in cases:
        load_case(f)
    for f in cards:
        load_material(f)


@pytest.mark.parametrize("content", [PASSWD, "just text\n", "- a\n- b\n", "a: [\n",
                                     b"\xff\xfe\x00garbage"])
def test_a_material_that_is_not_a_card_names_the_case_key_and_line(tmp_path, capsys, content):
    card = tmp_path / "passwd"
    card.write_bytes(content if isinstance(content, bytes) else content.encode())
    f = _case(tmp_path, text=TINY.read_text().replace("material: UPPH-GF-SMC",
                                                      f"material: {card}"))
    line = TINY.read_text().splitlines().index("material: UPPH-GF-SMC") + 1
    msg = _refused(load_case, f, start=f"{f}:{line}: key 'material': {card} ",
                   match="material card")
    assert "root:x" not in msg and "daemon" not in msg and "garbage" not in msg
    msg = _refused(load_case, TINY, [f"material={card}"], start=f"{TINY}: key 'material': ",
                   match=f"(from --set material={card})")
    out = tmp_path / "out"
    for cmd in ("build-case", "oned"):
        err = _cli(capsys, [cmd, str(f), "-o", str(out)])
        assert err.startswith(f"foamsmc: error: {f}:{line}: key 'material'"), err
        assert not out.exists()
    if content == PASSWD and Path("/etc/passwd").is_file():
        f2 = _case(tmp_path, text=TINY.read_text().replace("material: UPPH-GF-SMC",
                                                           "material: /etc/passwd"), name="e.yaml")
        _refused(load_case, f2, start=f"{f2}:{line}: key 'material': /etc/passwd is not a "
                                     "material card (")
