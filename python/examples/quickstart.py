"""ftofc quickstart: design Example 1, check it, simulate it with the generated code, plot.

    python python/examples/quickstart.py [--out quickstart.png]

Runs headless (set MPLBACKEND=Agg, as CI does) and writes the figure to --out.
"""

import argparse
from pathlib import Path

import matplotlib.pyplot as plt  # the backend comes from MPLBACKEND (Agg in CI)

import ftofc

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="quickstart.png", help="PNG to write")
    args = parser.parse_args()

    spec = ROOT / "specs" / "example1.toml"
    d = ftofc.design(spec)
    print(f"{d.document['name']}: valid = {d.valid}, L = {d.L}, a = {d.a}")
    for c in d.checks:
        print(f"  {'pass' if c['passed'] else 'FAIL'}  {c['name']}")

    run = ftofc.simulate(spec, every=10)
    s = run.summary
    print(f"J_x = {s['J_x']:.6e}, J_u = {s['J_u']:.6e}, J_e = {s['J_e']:.6e}")
    settling = "not reached" if s["settling_time"] is None else f"{s['settling_time']:.4f} s"
    print(f"settling time (2 %): {settling}, peak |u_plant| = {s['peak_u_plant']:.4g}")

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7))
    axes[0].plot(run.t, run.x[:, 0], label="x1 = y")
    axes[0].plot(run.t, run.x[:, 1], label="x2")
    axes[0].set_ylabel("plant state")
    axes[1].plot(run.t, run.e[:, -1], label="Delta - xh3")
    axes[1].plot(run.t, run.e[:, 0], label="x1 - xh1")
    axes[1].set_ylabel("estimation error")
    axes[2].plot(run.t, run.u_plant, label="u_plant")
    axes[2].set_ylabel("input")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        ax.legend(loc="upper right")
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{d.document['name']}: generated FT-ESO + FT-OFC, p = {d.p}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
