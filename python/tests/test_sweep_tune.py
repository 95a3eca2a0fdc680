"""ftofc.sweep and ftofc.tune against the CLI's CSV files and printed summaries."""

import csv

import numpy as np
import pytest

import ftofc
from conftest import SPECS

SWEEP = SPECS / "example1-sweep.toml"
TUNE = SPECS / "tune" / "noisy-p2.toml"


def _read_csv(path):
    """The CSV's rows; a sweep CSV's identity line (`# ftofc-sweep ...`, docs/SWEEPS.md) is
    skipped."""
    with open(path) as f:
        lines = f.read().splitlines()
    if lines and lines[0].startswith("# ftofc-sweep "):
        lines = lines[1:]
    return list(csv.DictReader(lines))


def _as_float(v):
    return np.nan if v == "" else float(v)


def test_sweep_columns_are_the_cli_csv(cli, tmp_path):
    out_csv = tmp_path / "sweep.csv"
    code, out, _ = cli("sweep", SWEEP, "--runs", 12, "--seed", 3, "--csv", out_csv)
    assert code == 0
    r = ftofc.sweep(SWEEP, runs=12, seed=3, threads=2)
    rows = _read_csv(out_csv)
    assert list(rows[0].keys()) == [k for k in r if k not in ("summary", "summary_text", "varied")]
    for name in rows[0]:
        col = r[name]
        if name == "diverged":
            assert list(col) == [v == "true" for v in (x[name] for x in rows)]
        elif col.dtype in (np.uint64, object):
            assert list(col) == [None if x[name] == "" else int(x[name]) for x in rows]
        else:
            want = np.array([_as_float(x[name]) for x in rows])
            assert np.array_equal(col, want, equal_nan=True), name
    # The summary table is the CLI's, line for line.
    assert r["summary_text"] in out
    s = r["summary"]
    assert s["runs"] == 12 and s["diverged"] == 0
    jx = np.sort(r["J_x"])
    assert s["indices"]["J_x"]["min"] == jx[0] and s["indices"]["J_x"]["max"] == jx[-1]
    # nearest-rank median of 12 values: the 6th
    assert s["indices"]["J_x"]["p50"] == jx[5]


def test_sweep_does_not_depend_on_threads():
    a = ftofc.sweep(SWEEP, runs=6, seed=1, threads=1)
    b = ftofc.sweep(SWEEP, runs=6, seed=1, threads=2)
    assert np.array_equal(a["J_x"], b["J_x"]) and np.array_equal(a["x0_1"], b["x0_1"])


def test_sweep_argument_errors():
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.sweep(SWEEP, runs=0)
    assert e.value.field == "runs"
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.sweep(SWEEP, runs=2, threads=0)
    assert e.value.field == "threads"


def rs(v):
    """``v`` as Rust's ``{:.6e}`` prints it."""
    mantissa, exponent = f"{v:.6e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def test_tune_agrees_with_the_cli(cli, tmp_path):
    best_path, all_csv = tmp_path / "best.toml", tmp_path / "all.csv"
    code, out, _ = cli("tune", TUNE, "--budget", 12, "--seed", 2, "--out", best_path, "--csv", all_csv)
    assert code == 0
    best, table = ftofc.tune(TUNE, budget=12, seed=2)
    rows = _read_csv(all_csv)
    assert len(table["candidate"]) == len(rows) == 12
    for name in ["J_x", "J_u", "J_e", "objective", "observer_bandwidth", "theta"]:
        want = np.array([_as_float(x[name]) for x in rows])
        assert np.array_equal(table[name], want, equal_nan=True), name
    assert list(table["accepted"]) == [x["accepted"] == "true" for x in rows]
    assert list(table["rejected_by"]) == [x["rejected_by"] for x in rows]
    # The best spec, designed and simulated again, gives the printed objective's indices.
    i = int(np.nanargmin(np.where(table["accepted"], table["objective"], np.nan)))
    run = ftofc.simulate(best, every=1000)
    assert rs(run.summary["J_x"]) == rs(table["J_x"][i])
    assert f"J_x = {rs(table['J_x'][i])}" in out.split("best (candidate")[1]
    assert f"best (candidate {table['candidate'][i]})" in out
    assert best["observer"]["bandwidth"] == table["observer_bandwidth"][i]
    assert best["controller"]["theta"] == table["theta"][i]
    no_tune = SPECS / "example1.toml"
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.tune(no_tune, budget=2)
    assert e.value.field == "tune"
