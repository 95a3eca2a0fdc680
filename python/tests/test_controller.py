"""ftofc.Controller: the generated code's arithmetic, bit for bit against the simulator's runs of
the macro-generated controllers (p = 1..8), and its documented identities."""

import numpy as np
import pytest

import ftofc
from conftest import SPECS, chain_spec


@pytest.mark.parametrize("p", range(1, 9))
def test_python_loop_reproduces_the_generated_closed_loop(p):
    spec = chain_spec(p)
    d = ftofc.design(spec)
    assert d.valid, [c for c in d.checks if not c["passed"]]
    run = ftofc.simulate(spec, every=1)
    ctl = ftofc.Controller(d)
    assert ctl.p == p
    for k in range(len(run.t)):
        # estimates before the sample, then the control of the sample: identical bits
        assert np.array_equal(ctl.estimates(), run.xh[k]), (p, k)
        assert ctl.step(run.y[k]) == run.u[k], (p, k)
    assert ctl.time() == pytest.approx(len(run.t) * spec["dt"])


def test_measured_start_is_reset_to():
    spec = chain_spec(3, observer_start="measured")
    run = ftofc.simulate(spec)
    ctl = ftofc.Controller(ftofc.design(spec))
    ctl.reset_to(run.y[0])
    assert ctl.estimates()[0] == run.y[0] and not ctl.estimates()[1:].any()
    for k in range(len(run.t)):
        assert ctl.step(run.y[k]) == run.u[k]


def test_documented_identities():
    d = ftofc.design(SPECS / "example1.toml")
    ys = 0.8 * np.cos(np.linspace(0.0, 3.0, 200))
    a, b, c, e = (ftofc.Controller(d) for _ in range(4))
    dt = d.document["dt"]
    for y in ys:
        u = a.step(y)
        # step_with_period with the design dt is step
        assert b.step_with_period(y, dt) == u
        # tracking r: observer and law on y - r
        assert c.step_tracking(y + 0.25, 0.25) == e.step((y + 0.25) - 0.25)
    # reset: time 0, zero estimates, then what a fresh controller does
    a.reset()
    assert a.time() == 0.0 and not a.estimates().any()
    fresh = ftofc.Controller(d)
    a.reset()
    assert [a.step(y) for y in ys[:5]] == [fresh.step(y) for y in ys[:5]]
    with pytest.raises(ftofc.SpecError) as err:
        a.step_trajectory(0.1, [0.0, 0.0])
    assert err.value.field == "r_derivs"


def test_trajectory_along_zero_is_regulation():
    d = ftofc.design(SPECS / "example1.toml")
    a, b = ftofc.Controller(d), ftofc.Controller(d)
    for y in np.linspace(1.0, -0.5, 50):
        assert a.step_trajectory(y, [0.0, 0.0, 0.0]) == b.step(y)
        assert np.array_equal(a.estimates(), b.estimates())


def test_f32_is_the_f32_generated_code():
    d = ftofc.design(SPECS / "example1.toml")
    c32, c64, p32 = ftofc.Controller(d, float="f32"), ftofc.Controller(d), ftofc.Controller(d, "f32")
    dt = d.document["dt"]
    differs = 0
    for y in 0.8 * np.cos(np.linspace(0.0, 3.0, 500)):
        u32, u64 = c32.step(y), c64.step(y)
        # every result is an f32 value, widened exactly
        assert float(np.float32(u32)) == u32
        assert all(float(np.float32(v)) == v for v in c32.estimates())
        assert p32.step_with_period(y, dt) == u32
        assert abs(u32 - u64) <= 1e-3 * max(1.0, abs(u64))
        differs += u32 != u64
    assert differs > 0
    with pytest.raises(ftofc.SpecError):
        ftofc.Controller(d, float="f16")


def test_invalid_designs_need_allow_invalid():
    d = ftofc.design(SPECS / "paper" / "example1-printed.toml")
    with pytest.raises(ftofc.DesignError, match="refuses"):
        ftofc.Controller(d)
    assert np.isfinite(ftofc.Controller(d, allow_invalid=True).step(0.5))
    with pytest.raises(TypeError):
        ftofc.Controller("specs/example1.toml")
