"""`foamsmc compare`: metrics and differences of runs read back from their CSV files."""

import csv

import numpy as np
import pytest

from foamsmc.compare import compare, load_frame, metrics
from foamsmc.config.case import load_case
from foamsmc.errors import InputError
from foamsmc.oned import output, run


@pytest.fixture(scope="module")
def oned_run(tmp_path_factory):
    r = run(load_case("cases/press_rheometer_75.yaml", ["numerics.oned.cells=40",
                                                         "output.end_after_switch=2 s"]), progress=False)
    d = tmp_path_factory.mktemp("oned")
    output.write(r, d)
    return r, d


def test_frame_round_trip_and_metrics(oned_run):
    r, d = oned_run
    fr = load_frame(d)
    assert fr["F"] == pytest.approx(r.series("F") / 1e3, abs=1e-4)
    m = metrics(fr)
    assert m["switch (s after contact)"] == pytest.approx(r.t_switch, abs=1e-6)
    assert m["peak force (kN)"] == pytest.approx(r.series("F").max() / 1e3, abs=1e-3)
    # fill read from the front position: the first record at the tool end
    assert m["fill (s after switch)"] == pytest.approx(r.t_fill - r.t_switch, abs=0.02)
    # the same with the tool's length, as for an smcFoam run, which ends on the step the
    # front reaches the tool end: cut the frame there
    assert metrics(fr, 800.0)["fill (s after switch)"] == m["fill (s after switch)"]
    end = int(np.argmax(fr["X"] >= 800.0 - 1e-3)) + 1
    cut = {k: v[:end] for k, v in fr.items()}
    assert np.isnan(metrics(cut)["fill (s after switch)"])          # the front could stop there
    assert metrics(cut, 800.0)["fill (s after switch)"] == m["fill (s after switch)"]


def copy_run(source, target, change) -> None:
    """target/timeseries.csv: source's with ``change(row)`` applied to every row."""
    rows = list(csv.DictReader((source / "timeseries.csv").open()))
    with (target / "timeseries.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=rows[0].keys())
        w.writeheader()
        for row in rows:
            change(row)
            w.writerow(row)


def test_differences_against_a_shifted_copy(oned_run, tmp_path):
    _, d = oned_run

    def shift(row):
        row["F_kN"] = f"{float(row['F_kN']) + 10.0:.4f}"
        row["p_P1_bar"] = f"{float(row['p_P1_bar']) + 2.0:.5f}"

    copy_run(d, tmp_path, shift)
    text = compare([d, tmp_path], ["a", "b"], tmp_path / "cmp")
    table = list(csv.DictReader((tmp_path / "cmp" / "compare.csv").open()))
    assert float(table[1]["RMS dF (kN)"]) == pytest.approx(10.0, abs=1e-3)
    assert float(table[1]["RMS dp_P1 (bar)"]) == pytest.approx(2.0, abs=1e-3)
    assert float(table[1]["RMS dp_P2 (bar)"]) == pytest.approx(0.0, abs=1e-6)
    assert "RMS dF (kN)" in text and (tmp_path / "cmp" / "compare.png").stat().st_size > 1000


def test_a_run_that_never_switched_is_aligned_from_contact(oned_run, tmp_path):
    """Without a switch of its own a run is drawn against the first run's switch: the 1D run
    with its switch times removed differs from itself by nothing. Its label, with a comma,
    stands whole in the text and in compare.csv."""
    _, d = oned_run
    copy_run(d, tmp_path, lambda row: row.update(t_rel_s=""))
    label = "smcFoam + bundles, contact 1000 N/m"
    text = compare([d, tmp_path], ["a", label], tmp_path / "cmp")
    assert label in text.splitlines()[0]                       # labels are not cut
    table = list(csv.DictReader((tmp_path / "cmp" / "compare.csv").open()))
    assert table[1]["switch (s after contact)"] == ""
    assert float(table[1]["RMS dF (kN)"]) == pytest.approx(0.0, abs=1e-9)
    assert float(table[1]["RMS dp_P1 (bar)"]) == pytest.approx(0.0, abs=1e-9)


def test_missing_or_bad_timeseries(tmp_path):
    with pytest.raises(InputError, match="no timeseries.csv"):
        load_frame(tmp_path)
    (tmp_path / "timeseries.csv").write_text("t,F\n0,1\n1,x\n")
    with pytest.raises(InputError, match=r"timeseries.csv:3.*'F'"):
        load_frame(tmp_path)


def test_runs_written_before_the_units_headers_still_compare(oned_run, tmp_path):
    """timeseries.csv of older runs has plain keys (F, p_P1, t_rel): read the same."""
    from foamsmc.oned.output import column_key
    _, d = oned_run
    rows = list(csv.DictReader((d / "timeseries.csv").open()))
    with (tmp_path / "timeseries.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([column_key(k) for k in rows[0]])
        w.writerows(r.values() for r in rows)
    assert "F" in (tmp_path / "timeseries.csv").read_text().splitlines()[0].split(",")
    compare([d, tmp_path], ["new", "old"], tmp_path / "cmp")
    table = list(csv.DictReader((tmp_path / "cmp" / "compare.csv").open()))
    assert float(table[1]["RMS dF (kN)"]) == pytest.approx(0.0, abs=1e-9)
    assert table[1]["switch (s after contact)"] == table[0]["switch (s after contact)"]



def test_every_dimensional_column_names_its_unit():
    """The headers of timeseries.csv and gap.csv carry their units, and read back to the keys."""
    from foamsmc.timeseries import column_key, column_name
    for key, name in [("F", "F_kN"), ("p_P1", "p_P1_bar"), ("hdot", "hdot_mm_per_s"),
                      ("u_mean_P3", "u_mean_P3_mm_per_s"), ("dT_P3", "dT_P3_K"),
                      ("Axx", "Axx"), ("shear_P3", "shear_P3")]:
        assert column_name(key) == name and column_key(name) == key
