"""ftofc.simulate and Run: the CLI's numbers to the last printed digit, and the arrays against
quantities recomputed from them."""

import math
import re

import numpy as np
import pytest

import ftofc
from conftest import SPECS, chain_spec

EXAMPLE1 = SPECS / "example1.toml"


def rs(v, spec):
    """``v`` formatted as Rust's ``{:.Ne}`` / ``{:.Nf}`` prints it (``2.891e-6``, no padding)."""
    text = format(v, spec)
    if "e" not in text:
        return text
    mantissa, exponent = text.split("e")
    return f"{mantissa}e{int(exponent)}"


def _cli_numbers(out):
    """name -> printed text of the CLI's simulate lines."""
    nums = {}
    for key in ["J_x", "J_u", "J_e"]:
        nums[key] = re.search(rf"^{key} = (\S+)", out, re.M).group(1)
    nums["peak_u"] = re.search(r"^peak \|u\| = (\S+)", out, re.M).group(1)
    nums["peak_u_plant"] = re.search(r"^peak \|u_plant\|: (\S+)", out, re.M).group(1)
    m = re.search(r"^settling time \(2 %\): (\S+) s", out, re.M)
    nums["settling"] = m.group(1) if m else None
    nums["overshoot"] = re.search(r"^overshoot: (\S+) %", out, re.M).group(1)
    m = re.search(r"^final error: max \|y\| = (\S+), mean y = (\S+) over", out, re.M)
    nums["final_error"], nums["final_mean"] = m.group(1), m.group(2)
    nums["saturated"] = re.search(r"^saturated: (\S+) %", out, re.M).group(1)
    for name in ["sigma", "sigmah"]:
        m = re.search(rf"^band of {name}: measured (\S+) \(bound (\S+)\)", out, re.M)
        nums[f"band_{name}"], nums[f"band_{name}_bound"] = m.group(1), m.group(2)
    m = re.search(r"convergence time .*: (\S+) s$", out, re.M)
    nums["convergence"] = m.group(1) if m else None
    return nums


def test_indices_agree_with_the_cli_to_the_last_digit(cli, tmp_path):
    run = ftofc.simulate(EXAMPLE1, every=1)
    code, out, _ = cli("simulate", EXAMPLE1)
    assert code == 0
    n, s = _cli_numbers(out), run.summary
    for key in ["J_x", "J_u", "J_e", "peak_u"]:
        assert rs(s[key], ".6e") == n[key], key
    assert rs(s["peak_u_plant"], ".6e") == n["peak_u_plant"]
    assert (s["settling_time"] and rs(s["settling_time"], ".4f")) == n["settling"]
    assert rs(s["overshoot_percent"], ".2f") == n["overshoot"]
    assert rs(s["final_error"], ".3e") == n["final_error"]
    assert rs(s["final_mean"], ".3e") == n["final_mean"]
    assert rs(s["saturated_percent"], ".2f") == n["saturated"]
    for key in ["band_sigma", "band_sigma_bound", "band_sigmah", "band_sigmah_bound"]:
        assert rs(s[key], ".3e") == n[key], key
    assert (s["convergence_time"] and rs(s["convergence_time"], ".4f")) == n["convergence"]
    # example1 settles neither y nor the estimation errors within 10 s (the disturbance moves)
    assert s["settling_time"] is None and s["convergence_time"] is None
    # The CSV is the same trajectory, value for value.
    csv = tmp_path / "run.csv"
    code, _, _ = cli("simulate", EXAMPLE1, "--csv", csv, "--every", 50)
    assert code == 0
    coarse = ftofc.simulate(EXAMPLE1, every=50)
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert csv.read_text().splitlines()[0].split(",") == coarse.columns
    assert np.array_equal(table, coarse.data)


def test_arrays_recompute_the_indices():
    run = ftofc.simulate(EXAMPLE1, every=1)
    s, dt = run.summary, 1e-4
    n = len(run.t)
    assert n == s["samples"] == 100_000
    assert run.x.shape == (n, 2) and run.xh.shape == (n, 3) and run.e.shape == (n, 3)
    assert np.array_equal(run.t, np.arange(n) * dt)
    # J = dt * sum over samples (left rectangle rule), recomputed with exact summation.
    assert math.isclose(s["J_x"], dt * math.fsum((run.x ** 2).ravel()), rel_tol=1e-12)
    assert math.isclose(s["J_u"], dt * math.fsum(run.u ** 2), rel_tol=1e-12)
    assert math.isclose(s["J_e"], dt * math.fsum((run.e ** 2).ravel()), rel_tol=1e-12)
    assert s["peak_u"] == np.max(np.abs(run.u))
    # No noise: the measurement is the plant's first state; b0 = 1: u_plant = u.
    assert np.array_equal(run.y, run.x[:, 0])
    assert np.array_equal(run.u_plant, run.u)
    # The estimation error is the extended state minus the estimate.
    assert np.array_equal(run.e[:, :2], run.x - run.xh[:, :2])
    # Final error: the last 10 % of the samples.
    tail = run.x[int(0.9 * n):, 0]
    assert s["final_error"] == np.max(np.abs(tail))


def test_u_plant_divides_by_the_plant_gain():
    spec = chain_spec(2)
    spec["controller"]["b0"] = 4.0
    run = ftofc.simulate(spec)
    assert run.results["b_plant"] == 4.0
    assert np.array_equal(run.u_plant * 4.0, run.u)
    assert run.summary["peak_u_plant"] == np.max(np.abs(run.u_plant))


def test_f32_deviation_against_its_bound(cli):
    run = ftofc.simulate(EXAMPLE1, float="f32", every=100)
    s = run.summary
    assert 0 < s["f32_deviation"] <= s["f32_deviation_bound"]
    code, out, _ = cli("simulate", EXAMPLE1, "--float", "f32")
    m = re.search(r"measured (\S+) \(bound (\S+)\)\s*$", out.split("f32 deviation")[1].splitlines()[0])
    assert (m.group(1), m.group(2)) == (rs(s["f32_deviation"], ".3e"), rs(s["f32_deviation_bound"], ".3e"))


def test_invalid_design_and_bad_arguments():
    printed = SPECS / "paper" / "example1-printed.toml"
    with pytest.raises(ftofc.DesignError, match="not simulated"):
        ftofc.simulate(printed)
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.simulate(EXAMPLE1, every=0)
    assert e.value.field == "every"
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.simulate(EXAMPLE1, float="f16")
    assert e.value.field == "float"
    no_plant = chain_spec(2)
    del no_plant["plant"]
    with pytest.raises(ftofc.SpecError) as e:
        ftofc.simulate(no_plant)
    assert e.value.field == "plant"


def test_a_diverging_run_raises(cli):
    spec = chain_spec(2, t_final=50.0)
    spec["controller"]["k2"] = 0.0
    spec["controller"]["theta"] = 0.0
    spec["plant"]["disturbance"] = {"kind": "constant", "value": 1e9}
    with pytest.raises(ftofc.DivergedError, match="diverged") as e:
        ftofc.simulate(spec, every=1000)
    assert isinstance(e.value, ftofc.DesignError)
