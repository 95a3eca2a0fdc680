//! The sliding bands of docs/MATH.md section 12 against a direct simulation of the sampled
//! loop: an Euler plant chain `xi_p' = u + Delta`, the explicit-Euler observer with `g = L`
//! and the law of section 5 with `sgn`, written here from the equations (not the generated
//! code), with `Delta(t)` a sum of sines whose rate stays within `sigma_S`. Designs near the
//! lemma's edges: `a = dt k2` close to 1 and to 2, and a slow observer with a large
//! `eta >= |sigma - sigmah|`. The measured `sup |sigma|`, `sup |sigmah|` over the last 10 % of
//! the run must stay below `band_bounds`, which come from the exactly computed sampled theta
//! bound.

use ftofc_design_core::{band_bounds, design_str, BandBounds, DesignReport};

/// A fixed-profile design (`g = L`, `rho_c = 0` from the start, so the bounds hold after
/// `t = 0`): `p`, period `dt`, observer bandwidth, `sigma_S`, `k2`, `theta`.
fn spec(p: usize, dt: f64, bw: f64, sigma_s: f64, k2: f64, theta: f64) -> String {
    let a = match p {
        1 => "a = []".to_string(),
        _ => "bandwidth = 2.0".to_string(),
    };
    format!(
        "name = \"band\"\np = {p}\ndt = {dt:e}\n[observer]\nprofile = \"fixed\"\nT = 1.0\nbandwidth = {bw:e}\nsigma_S = {sigma_s:e}\n[controller]\nprofile = \"fixed\"\nT = 1.0\n{a}\nk2 = {k2:e}\ntheta = {theta:e}\n"
    )
}

/// `Delta(t)`: sines with `sum_j amp_j w_j = sigma_S` (so `|Delta'| <= sigma_S`), one near the
/// observer's bandwidth to excite its error.
fn delta(t: f64, sigma_s: f64, bw: f64) -> f64 {
    let parts = [(0.5, 0.7), (0.3, bw), (0.2, 3.1 * bw)];
    parts
        .iter()
        .map(|&(share, w)| share * sigma_s / w * (w * t + 0.3).sin())
        .sum()
}

/// The sampled loop, `steps` samples from `xi = 1`, `xih = 0`: the largest `|sigma|` and
/// `|sigmah|` over the last 10 %.
fn run(r: &DesignReport, sigma_s: f64, bw: f64, steps: usize) -> (f64, f64) {
    let (p, h) = (r.p, r.dt);
    let (l, a) = (&r.observer.l, &r.controller.a);
    let (k2, theta) = (r.controller.k2, r.controller.theta);
    let mut xi = vec![1.0; p];
    let mut xh = vec![0.0; p + 1];
    let (mut ms, mut mh) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let t = k as f64 * h;
        let y = xi[0];
        // sigma = xi_p + sum a_i xi_i; sigmah = xih_p + a_1 y + sum_{i >= 2} a_i xih_i
        let sigma = xi[p - 1] + (1..p).map(|i| a[i - 1] * xi[i - 1]).sum::<f64>();
        let sigmah = if p == 1 {
            y
        } else {
            xh[p - 1] + a[0] * y + (2..p).map(|i| a[i - 1] * xh[i - 1]).sum::<f64>()
        };
        if k >= steps - steps / 10 {
            ms = ms.max(sigma.abs());
            mh = mh.max(sigmah.abs());
        }
        let sgn = if sigmah > 0.0 {
            1.0
        } else if sigmah < 0.0 {
            -1.0
        } else {
            0.0
        };
        let u = -k2 * sigmah - (1..p).map(|i| a[i - 1] * xh[i]).sum::<f64>() - xh[p] - theta * sgn;
        let e = y - xh[0];
        let d = delta(t, sigma_s, bw);
        let old = xi.clone();
        for i in 0..p - 1 {
            xi[i] += h * old[i + 1];
        }
        xi[p - 1] += h * (u + d);
        let oh = xh.clone();
        for i in 0..p {
            let drive = oh[i + 1] + if i == p - 1 { u } else { 0.0 };
            xh[i] += h * (drive + l[i] * e);
        }
        xh[p] += h * l[p] * e;
    }
    (ms, mh)
}

/// Designs, simulates and compares; returns the bounds and the measured bands.
fn check(p: usize, dt: f64, bw: f64, sigma_s: f64, k2: f64, theta: f64) -> (BandBounds, f64, f64) {
    let r = design_str(&spec(p, dt, bw, sigma_s, k2, theta), "band.toml").unwrap();
    assert!(r.valid, "{:#?}", r.failed());
    let b = band_bounds(&r);
    assert!(b.certified, "{b:?}");
    let steps = (40.0 / dt) as usize;
    let (ms, mh) = run(&r, sigma_s, bw, steps);
    let (bs, bh) = (b.sigma.unwrap(), b.sigmah.unwrap());
    assert!(
        ms <= bs,
        "sigma: measured {ms:e} > bound {bs:e} (p = {p}, a = {})",
        dt * k2
    );
    assert!(
        mh <= bh,
        "sigmah: measured {mh:e} > bound {bh:e} (p = {p}, a = {})",
        dt * k2
    );
    (b, ms, mh)
}

/// `a = 0.98` and `a = 1.9`: the switching variable chatters at nearly its bound
/// (`h theta / min(1, 2 - a)` against `h (theta + W_hat) / min(1, 2 - a)`), so the bound is
/// tight where `W_hat << theta`.
#[test]
fn near_one_and_near_two() {
    for (k2, tight) in [(98.0, 0.5), (190.0, 0.5)] {
        let (b, _, mh) = check(2, 1e-2, 20.0, 0.02, k2, 5.0);
        assert!(
            mh >= tight * b.sigmah.unwrap(),
            "a = {}: {mh:e} vs {b:?}",
            1e-2 * k2
        );
    }
    // p = 1 (sigma = sigmah) and p = 3
    check(1, 1e-2, 20.0, 0.02, 150.0, 5.0);
    check(3, 1e-3, 30.0, 0.02, 1500.0, 5.0);
}

/// A slow observer with a fast disturbance at `a = 0.02`, `theta` a quarter above the sampled
/// theta bound (which does not depend on `theta`): `|sigma - sigmah|` is large against
/// `dt theta`, so the measured `sigma` leaves the band of `sigmah` (the `eta` term is needed)
/// and stays in its own.
#[test]
fn large_eta() {
    let (dt, bw, sigma_s, k2) = (1e-3, 4.0, 3.0, 20.0);
    let probe = design_str(&spec(2, dt, bw, sigma_s, k2, 1.0), "band.toml").unwrap();
    let st = probe.certificates.unwrap().theta.sampled.unwrap();
    let theta = 1.25 * st.bound_e.unwrap().max(st.bound_ehat.unwrap());
    let (b, ms, mh) = check(2, dt, bw, sigma_s, k2, theta);
    assert!(ms > b.sigmah.unwrap() && ms > mh, "{ms:e} {mh:e} {b:?}");
}
