"""Shared helpers: the repository's specs, the CLI binary to agree with, chain specs per p."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"


def _find_cli():
    env = os.environ.get("FTOFC_CLI")
    if env:
        return env
    targets = [os.environ.get("CARGO_TARGET_DIR"), str(ROOT / "target")]
    for t in filter(None, targets):
        for profile in ("release", "debug"):
            exe = Path(t) / profile / "ftofc-design"
            if exe.is_file():
                return str(exe)
    return shutil.which("ftofc-design")


@pytest.fixture(scope="session")
def cli():
    """Runs the ftofc-design CLI: returns (exit code, stdout, stderr)."""
    exe = _find_cli()
    if exe is None:
        pytest.skip("no ftofc-design binary (set FTOFC_CLI; scripts/python-tests.sh builds one)")

    def run(*args):
        r = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, cwd=ROOT)
        return r.returncode, r.stdout, r.stderr

    return run


def chain_spec(p, *, t_final=0.3, observer_start="zero", dt=1e-3):
    """A valid spec for relative degree p: the integrator chain, a sine disturbance."""
    controller = {"T": 2.0, "k2": 1.0, "theta": 0.5, "phi": 0.0}
    if p == 1:
        controller["a"] = []
    else:
        controller["bandwidth"] = 1.0
    return {
        "name": f"chain-p{p}",
        "p": p,
        "dt": dt,
        "observer": {"T": float(p + 1), "bandwidth": 2.0},
        "controller": controller,
        "plant": {
            "model": "chain",
            "x0": [0.5] + [-0.25] * (p - 1),
            "t_final": t_final,
            "disturbance": {"kind": "sine", "amplitude": 0.2, "frequency": 1.0, "phase": 0.0},
            "observer_start": observer_start,
        },
    }
