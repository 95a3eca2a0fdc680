#!/usr/bin/env python3
"""Compare the sampled observer certificates of two ftofc-design binaries.

Runs `BIN design SPEC --json` with both binaries on every spec and reports, over the specs
where both certify, the distribution of the ratios (1 - r_new) / (1 - r_old) (above 1: the new
certificate proves a faster decay) and dt_max_new / dt_max_old, the specs whose verified status
changed, and the total user time of each binary.

    python3 scripts/sampled-compare.py OLD_BIN NEW_BIN [--random N] [SPEC ...]

`--random N` adds N generated specs (p in 3..8, m in {0, 1, 2, 4}, several dt, T, observer
bandwidths or poles, controller bandwidths; fixed seed 12), written to a temporary directory.
Without SPEC arguments the specs in specs/ and specs/paper/ are used.
"""
import glob
import json
import math
import os
import random
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor


def random_specs(count, folder):
    rng = random.Random(12)
    paths = []
    for i in range(count):
        p = rng.randint(3, 8)
        m = rng.choice([0, 0, 1, 2, 4])
        dt = rng.choice(["1e-4", "1e-4", "5e-4", "1e-3", "1e-2"])
        t_o = rng.choice(["0.5", "1.0", "2.0", "5.0", "20.0"])
        if rng.random() < 0.5:
            obs = f"bandwidth = {round(rng.uniform(1, 20), 3)}"
        else:
            base = rng.uniform(1, 8)
            poles = ", ".join(str(round(-(base + rng.uniform(0, 6)), 3)) for _ in range(p + 1))
            obs = f"poles = [{poles}]"
        bw = round(rng.uniform(0.5, 4), 2)
        text = (
            f'name = "r{i}"\np = {p}\nm = {m}\ndt = {dt}\n[observer]\nT = {t_o}\n{obs}\n'
            f"[controller]\nT = 5.0\nbandwidth = {bw}\nk2 = 2.0\ntheta = 25.0\n"
        )
        path = os.path.join(folder, f"r{i:02d}.toml")
        with open(path, "w") as f:
            f.write(text)
        paths.append(path)
    return paths


def run(binary, spec):
    cmd = ["/usr/bin/time", "-f", "%U", binary, "design", spec, "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    user = float(out.stderr.strip().split("\n")[-1])
    try:
        s = json.loads(out.stdout).get("certificates", {}).get("sampled") or {}
    except json.JSONDecodeError:
        s = {}
    return {"t": user, "r": s.get("r"), "dt_max": s.get("dt_max"), "verified": s.get("verified")}


def summary(values):
    logs = sorted(math.log(v) for v in values)
    g = math.exp(sum(logs) / len(logs))
    return (f"min {math.exp(logs[0]):.3f} median {math.exp(logs[len(logs) // 2]):.3f} "
            f"max {math.exp(logs[-1]):.3f} geomean {g:.4f}")


def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    old, new, rest = args[0], args[1], args[2:]
    specs, tmp = [], None
    if "--random" in rest:
        i = rest.index("--random")
        tmp = tempfile.mkdtemp(prefix="sampled-compare-")
        specs += random_specs(int(rest[i + 1]), tmp)
        rest = rest[:i] + rest[i + 2:]
    specs += rest
    if not rest:
        root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
        specs += sorted(glob.glob(f"{root}/specs/*.toml") + glob.glob(f"{root}/specs/paper/*.toml"))
    with ThreadPoolExecutor(2) as pool:
        a = list(pool.map(lambda s: run(old, s), specs))
        b = list(pool.map(lambda s: run(new, s), specs))
    q, d, changed = [], [], 0
    for spec, x, y in zip(specs, a, b):
        if x["verified"] != y["verified"]:
            print(f"verified changed: {spec}: {x['verified']} -> {y['verified']}")
        if x["r"] is None or y["r"] is None or not x["dt_max"] or not y["dt_max"]:
            continue
        q.append((1 - y["r"]) / (1 - x["r"]))
        d.append(y["dt_max"] / x["dt_max"])
        changed += q[-1] != 1.0 or d[-1] != 1.0
    print(f"{len(specs)} specs, {len(q)} certified by both, {changed} of them changed")
    if q:
        print(f"(1 - r) new/old: {summary(q)}; better by > 3 %: {sum(v > 1.03 for v in q)}, "
              f"worse by > 3 %: {sum(v < 0.97 for v in q)}")
        print(f"dt_max new/old:  {summary(d)}; better by > 3 %: {sum(v > 1.03 for v in d)}, "
              f"worse by > 3 %: {sum(v < 0.97 for v in d)}")
    print(f"user time: old {sum(x['t'] for x in a):.2f} s, new {sum(y['t'] for y in b):.2f} s")


if __name__ == "__main__":
    main()
