"""Design.observer_ss / loop_ss as python-control systems: their characteristic polynomials
against the polynomials the design placed (the loop's by the separation principle)."""

import numpy as np
import pytest

import ftofc
from conftest import SPECS, chain_spec

control = pytest.importorskip("control")


@pytest.mark.parametrize(
    "spec", [SPECS / "example1.toml", chain_spec(1), chain_spec(4)], ids=["example1", "p1", "p4"]
)
def test_characteristic_polynomials_are_the_placed_ones(spec):
    d = ftofc.design(spec)
    obs = d.observer_ss()
    assert isinstance(obs, control.StateSpace)
    assert obs.ninputs == 2 and obs.noutputs == d.p + 1
    observer_poly = np.concatenate([[1.0], d.L])  # s^{p+1} + L_1 s^p + ... + L_{p+1}
    np.testing.assert_allclose(np.poly(obs.A), observer_poly, rtol=1e-9, atol=1e-9)
    loop = d.loop_ss()
    assert loop.ninputs == 1 and loop.noutputs == 2 and loop.nstates == 2 * d.p + 1
    k2 = d.document["controller"]["k2"]
    surface = np.concatenate([[1.0], d.a[::-1]])  # s^{p-1} + a_{p-1} s^{p-2} + ... + a_1
    want = np.polymul(np.polymul(observer_poly, [1.0, k2]), surface)
    np.testing.assert_allclose(np.poly(loop.A), want, rtol=1e-8, atol=1e-8)


def test_example1_loop_poles():
    d = ftofc.design(SPECS / "example1.toml")
    poles = np.sort(control.poles(d.loop_ss()).real)
    np.testing.assert_allclose(poles, [-4.0, -3.0, -2.0, -2.0, -1.0], atol=1e-6)


def test_observer_tracks_a_constant_output():
    # a constant y with u = 0: the steady estimate is xh1 = y, and the rest zero
    d = ftofc.design(SPECS / "example1.toml")
    g = control.dcgain(d.observer_ss())
    np.testing.assert_allclose(np.asarray(g)[:, 0], [1.0, 0.0, 0.0], atol=1e-9)
