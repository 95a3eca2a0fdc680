"""Design.observer_ss / loop_ss as python-control systems: their poles against the polynomials
the design placed (the loop's by the separation principle)."""

import numpy as np
import pytest

import ftofc
from conftest import SPECS, chain_spec

control = pytest.importorskip("control")


def _sorted(z):
    z = np.asarray(z, dtype=complex)
    return z[np.lexsort((z.imag, z.real))]


@pytest.mark.parametrize("spec", [SPECS / "example1.toml", chain_spec(1), chain_spec(4)], ids=["example1", "p1", "p4"])
def test_poles_are_the_placed_polynomials(spec):
    d = ftofc.design(spec)
    obs = d.observer_ss()
    assert isinstance(obs, control.StateSpace)
    want_obs = np.roots(np.concatenate([[1.0], d.L]))
    np.testing.assert_allclose(_sorted(control.poles(obs)), _sorted(want_obs), rtol=1e-6, atol=1e-6)
    assert obs.ninputs == 2 and obs.noutputs == d.p + 1
    loop = d.loop_ss()
    k2 = d.document["controller"]["k2"]
    surface = np.roots(np.concatenate([[1.0], d.a[::-1]])) if d.p > 1 else []
    want = np.concatenate([want_obs, [-k2], surface])
    np.testing.assert_allclose(_sorted(control.poles(loop)), _sorted(want), rtol=1e-5, atol=1e-5)
    assert loop.ninputs == 1 and loop.noutputs == 2


def test_observer_tracks_a_constant_output():
    # a constant y with u = 0: the steady estimate is xh1 = y, and the rest zero
    d = ftofc.design(SPECS / "example1.toml")
    obs = d.observer_ss()
    g = control.dcgain(obs)
    np.testing.assert_allclose(g[:, 0], [1.0, 0.0, 0.0], atol=1e-9)
