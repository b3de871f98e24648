"""Unit parsing, the material card and its error messages."""

import json
import math
import textwrap
from pathlib import Path

import pytest
import yaml

from foamsmc import units
from foamsmc.cli import main
from foamsmc.config.material import CARDS, load_material
from foamsmc.errors import InputError

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("text, dim, si", [
    ("72 kPa s", "viscosity", 72e3),
    ("403 W/(m^2 K)", "heat transfer coefficient", 403.0),
    ("3.0 MN s/m^3", "friction coefficient", 3.0e6),
    ("0 MPa s/m", "friction coefficient", 0.0),
    ("145 degC", "temperature", 418.15),
    ("145 °C", "temperature", 418.15),
    ("105.96 degC", "temperature difference", 105.96),
    ("105.96 K", "temperature difference", 105.96),
    ("-1 mm/s", "velocity", -1e-3),
    ("122 bar", "pressure", 122e5),
    ("4400 kN", "force", 4.4e6),
    ("0.03 mm^2", "area", 3e-8),
    (0.6, "dimensionless", 0.6),
])
def test_parse_to_si(text, dim, si):
    assert units.parse(text, dim) == pytest.approx(si, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("text, dim, expect", [
    ("72", "viscosity", "unit is missing"),
    (72, "viscosity", "unit is missing"),
    ("72 kPa", "viscosity", "expected a viscosity"),
    ("3 bananas", "pressure", "cannot read"),
    ("1 m", "dimensionless", "dimensionless"),
])
def test_parse_rejects(text, dim, expect):
    with pytest.raises(ValueError, match=expect):
        units.parse(text, dim)


def test_output_conversion_roundtrip():
    assert units.to(418.15, "degC") == pytest.approx(145.0)
    assert units.to(122e5, "bar") == pytest.approx(122.0)
    assert units.format(3e6, "MN s/m^3") == "3 MN s/m^3"
    assert units.parse(units.format(72e3, "kPa s"), "viscosity") == pytest.approx(72e3)


def test_default_card_values(card):
    assert card.name == "UPPH-GF-SMC"
    assert card.viscosity.D1 == 72e3
    assert card.viscosity.T_star == pytest.approx(40.73 + 273.15)
    assert card.friction.lambda_ == 3.0e6 and card.friction.v0 == 1e-3
    assert card.thermal.gap_conductance == 403.0
    # model.md §1: R = 0.0977 mm, r_p = 127.9, eta2/eta ~ 2490
    assert card.fibers.radius == pytest.approx(0.0977e-3, rel=1e-3)
    assert card.fibers.r_p == pytest.approx(127.9, abs=0.05)
    assert card.fibers.eta2_ratio == pytest.approx(2490, rel=2e-3)
    # both of the paper's tables are on the card, the figure's curve is the default
    assert set(card.compaction.tables) == {"interpolation", "appendix"}
    assert card.eos.pressure_of_strain(-0.218996) == pytest.approx(120e5)


def test_card_tables_match_the_data_files(card, data_dir):
    from foamsmc.tables import read_csv
    for name, f in (("interpolation", "compaction_interpolation_figure.csv"),
                    ("appendix", "compaction_table_appendix.csv")):
        c = read_csv(data_dir / f)
        E, p = card.compaction.tables[name].arrays(None)
        assert E == pytest.approx(c["hencky_strain"])
        assert p == pytest.approx(c["pressure_bar"] * 1e5)


def test_override_selects_appendix_table(card):
    m = load_material(overrides=["compaction.table=appendix"])
    assert m.eos.pressure_of_strain(-0.2407) == pytest.approx(120e5)
    assert m.eos.pressure_of_strain(-0.2) < card.eos.pressure_of_strain(-0.2)


def test_override_quantity_and_zero_friction():
    m = load_material(overrides=["friction.lambda=0 MPa s/m", "viscosity.n=0.5"])
    assert m.friction.lambda_ == 0.0 and m.viscosity.n == 0.5
    assert m.friction.stress(0.01) == 0.0


def _card_with(tmp_path, edit):
    data = yaml.safe_load((CARDS / "UPPH-GF-SMC.yaml").read_text())
    edit(data)
    path = tmp_path / "card.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.mark.parametrize("edit, key, expect", [
    (lambda d: d["viscosity"].update(D1="-72 kPa s"), "viscosity.D1", "greater than 0"),
    (lambda d: d["viscosity"].update(D1="72"), "viscosity.D1", "unit is missing"),
    (lambda d: d["viscosity"].update(D1="72 kPa"), "viscosity.D1", "expected a viscosity"),
    (lambda d: d["viscosity"].pop("n"), "viscosity.n", "missing value"),
    (lambda d: d["friction"].update(lamda="3 MN s/m^3"), "friction.lamda", "unknown key"),
    (lambda d: d["compaction"]["tables"]["interpolation"]["pressure"].__setitem__(3, 1.0),
     "compaction", "not monotonic"),
    (lambda d: d["compaction"].update(table="nope"), "compaction", "not among the tables"),
    (lambda d: d["fibers"].update(closure="magic"), "fibers.closure", "unknown closure"),
])
def test_bad_card_names_file_key_and_expectation(tmp_path, edit, key, expect):
    path = _card_with(tmp_path, edit)
    with pytest.raises(InputError) as e:
        load_material(path)
    msg = str(e.value)
    assert str(path) in msg and f"key '{key}" in msg and expect in msg


def test_error_reports_line_number(tmp_path):
    path = _card_with(tmp_path, lambda d: d["viscosity"].update(D1="72"))
    lines = path.read_text().splitlines()
    line = next(i for i, s in enumerate(lines, 1) if s.strip().startswith("D1:"))
    with pytest.raises(InputError, match=f"line {line}"):
        load_material(path)


def test_bad_yaml_and_missing_card(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("viscosity:\n  D1: [72\n")
    with pytest.raises(InputError, match="bad.yaml.*not valid YAML"):
        load_material(bad)
    with pytest.raises(InputError, match="no material card named 'NOPE'"):
        load_material("NOPE")


def test_eos_table_from_csv_file(tmp_path):
    (tmp_path / "eos.csv").write_text("# mine\nhencky_strain,pressure_MPa\n0,0\n-0.1,1\n-0.2,10\n")
    path = _card_with(tmp_path, lambda d: d["compaction"].update(
        table="mine", tables={"mine": {"file": "eos.csv"}}))
    m = load_material(path)
    assert m.eos.pressure_of_strain(-0.2) == pytest.approx(10e6)
    (tmp_path / "eos.csv").write_text("hencky_strain,pressure_MPa\n0,0\n-0.1,oops\n")
    with pytest.raises(InputError, match=r"eos.csv:3.*pressure_MPa.*expected a finite number"):
        load_material(path)


def test_override_bad_syntax():
    with pytest.raises(InputError, match="dotted.key=value"):
        load_material(overrides=["friction.lambda"])


@pytest.mark.parametrize("name", ["../../x", "a/b", "x\nrm -rf ~", "x; touch pwned", "$(id)",
                                  ".hidden", "-x", "x y", "a" * 101])
def test_case_name_is_a_safe_identifier(tmp_path, capsys, name):
    """The case name names output folders (results/<name>/...) and appears in the generated
    Allrun: anything but letters, digits, _ - . is refused, with the key, before anything is
    written (a newline and a command in it would have run from Allrun; ../../x made oned
    write outside its folder)."""
    case = tmp_path / "case.yaml"
    text = (ROOT / "cases" / "press_rheometer_75.yaml").read_text()
    case.write_text(text.replace("name: press_rheometer_75", f"name: {json.dumps(name)}"))
    out = tmp_path / "out"
    for cmd in (["build-case", str(case), "-o", str(out)], ["oned", str(case), "-o", str(out)]):
        assert main(cmd) == 2
        err = capsys.readouterr().err
        assert "'name'" in err and "letters, digits" in err
    assert not out.exists()
