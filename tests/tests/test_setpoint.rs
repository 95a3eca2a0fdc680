//! Setpoints, measured periods, slew limits, bumpless start and the checked variants (issue
//! 14): every new generated method against a plain hand-written reference (gains from the
//! design library's dense `M^{-1}(w + mu_o L)` at the *accumulated* time, `mu` by `exp`, not
//! by the recursion), on the chain plant tracking a trajectory with random periods.

use ftofc_runtime::{ftofc, Design, DesignParts, StepError};

#[ftofc(p = 2)]
struct Loop;

#[ftofc(p = 2, float = f32)]
struct Loop32;

#[ftofc(p = 3)]
struct Loop3;

/// A `p`-order spec with short transients (so random periods cross `T_o` and `T_c`).
fn spec(p: usize) -> String {
    let (poles, a) = match p {
        2 => ("[-4.0, -5.0, -6.0]", "[2.0]"),
        _ => ("[-4.0, -5.0, -6.0, -7.0]", "[3.0, 3.0]"),
    };
    format!(
        "name = \"setpoint\"\np = {p}\nm = 0\ndt = 1e-3\n[observer]\nT = 0.4\nw = 1.0\n\
         poles = {poles}\n[controller]\nT = 0.3\nw = 1.0\na = {a}\nk2 = 2.0\ntheta = 0.5\n\
         phi = 0.05\nu_min = -40.0\nu_max = 40.0\n"
    )
}

/// The design of [`spec`] with a period range and a slew limit.
fn design(p: usize, dt_range: Option<[f64; 2]>, du_max: Option<f64>) -> Design {
    let report = ftofc_design_core::design_str(&spec(p), "setpoint.toml").expect("designs");
    let base = Design::from_json_allow_invalid(&report.to_json()).expect("reads");
    let polys: Vec<&[f64]> = (0..=p).map(|i| base.gain_polynomial(i)).collect();
    Design::from_parts_allow_invalid(DesignParts {
        p,
        m: base.m(),
        dt: base.dt(),
        t_o: base.t_o(),
        w_o: base.w_o(),
        l: base.l(),
        gain_polynomials: &polys,
        t_c: base.t_c(),
        w_c: base.w_c(),
        a: base.a(),
        k2: base.k2(),
        theta: base.theta(),
        phi: base.phi(),
        b0: base.b0(),
        u_min: base.u_min(),
        u_max: base.u_max(),
        dt_range,
        du_max,
        valid: true,
        observer_profile: base.observer_profile(),
        controller_profile: base.controller_profile(),
    })
    .expect("limits valid")
}

/// How the reference consumes the reference signal.
#[derive(Clone, Copy)]
enum Mode {
    /// `y - r` into the plain law and observer.
    Tracking,
    /// Observer on `y`, law on the errors plus `r^(p)`.
    Trajectory,
}

/// A plain FT-ESO + FT-OFC written from docs/MATH.md sections 2-5 and 13, for any `p`.
struct Reference {
    d: Design,
    mode: Mode,
    xh: Vec<f64>,
    t: f64,
    u_last: f64,
}

impl Reference {
    fn new(d: &Design, mode: Mode) -> Self {
        Self {
            d: *d,
            mode,
            xh: vec![0.0; d.p() + 1],
            t: 0.0,
            u_last: 0.0,
        }
    }

    fn mu(t: f64, big_t: f64) -> f64 {
        (1.0 + (t / big_t).exp()) / 2.0
    }

    /// The control for `y`, reference `r = (r, ..., r^(p))`, period `h`; then the observer.
    fn step(&mut self, y: f64, r: &[f64], h: f64) -> f64 {
        let d = &self.d;
        let p = d.p();
        let n = p + 1;
        // Error coordinates the law reads: e_1 = y - r, e_i = xh_i - r^(i-1), e_n = xh_n - r^(p).
        let (y_obs, mut e) = match self.mode {
            Mode::Tracking => (y - r[0], self.xh.clone()),
            Mode::Trajectory => (y, (0..n).map(|i| self.xh[i] - r[i]).collect::<Vec<_>>()),
        };
        e[0] = y - r[0];
        // sigma = e_p + sum_{i=1}^{p-1} a_i e_i (p = 1: e_1).
        let a = d.a();
        let mut s = e[p - 1];
        for i in 1..p {
            s += a[i - 1] * e[i - 1];
        }
        let rho = if self.t < d.t_c() {
            (1.0 - 0.5 / Self::mu(self.t, d.t_c())) / d.t_c()
        } else {
            0.0
        };
        let sw = if d.phi() > 0.0 {
            (s / d.phi()).clamp(-1.0, 1.0)
        } else {
            s.signum()
        };
        let mut v = -(rho + d.k2()) * s - e[n - 1] - d.theta() * sw;
        for i in 1..p {
            v -= a[i - 1] * e[i];
        }
        let mut u = v / d.b0();
        if let Some(du) = d.du_max() {
            u = u.clamp(self.u_last - du * h, self.u_last + du * h);
        }
        u = u.clamp(
            d.u_min().unwrap_or(f64::NEG_INFINITY),
            d.u_max().unwrap_or(f64::INFINITY),
        );
        self.observe(y_obs, u, h);
        u
    }

    fn observe(&mut self, y: f64, u: f64, h: f64) {
        let d = &self.d;
        let (p, n) = (d.p(), d.p() + 1);
        let g = if self.t < d.t_o() {
            ftofc_design_core::dense_gains(p, d.m(), d.t_o(), d.l(), self.t)
        } else {
            d.l().to_vec()
        };
        let x = &self.xh;
        let e = y - x[0];
        let mut next = vec![0.0; n];
        for i in 0..n {
            let drift = if i + 1 < n { x[i + 1] } else { 0.0 };
            let input = if i + 1 == p { d.b0() * u } else { 0.0 };
            next[i] = x[i] + h * (drift + input + g[i] * e);
        }
        self.xh = next;
        self.t += h;
        self.u_last = u;
    }
}

/// Deterministic uniform draws in `[0, 1)` (SplitMix64).
struct Draws(u64);

impl Draws {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `r = sin(w t)` and its derivatives up to order `p`.
fn trajectory(t: f64, p: usize) -> Vec<f64> {
    let w: f64 = 2.0;
    (0..=p)
        .map(|k| w.powi(k as i32) * (w * t + k as f64 * std::f64::consts::FRAC_PI_2).sin())
        .collect()
}

/// Exact chain step over `h` with `u` held and `d(t) = 0.5 sin 3t` at the sample (Euler).
fn chain(x: &mut [f64], u: f64, t: f64, h: f64) {
    let p = x.len();
    let d = 0.5 * (3.0 * t).sin();
    let old = x.to_vec();
    for i in 0..p {
        let rate = if i + 1 < p { old[i + 1] } else { u + d };
        x[i] += h * rate;
    }
}

struct Run {
    /// Largest |u_gen - u_ref| / max |u_ref|, and of the estimates.
    u_rel: f64,
    x_rel: f64,
    /// |y - r| over the last 10 % of the run.
    tail: f64,
    /// Largest |u_k - u_{k-1}| / h_k.
    slew: f64,
}

/// Runs the generated `step` (given as a closure over the controller) against the reference
/// on the chain with random periods in `dt_range`.
fn compare<C>(
    d: &Design,
    mode: Mode,
    mut ctl: C,
    mut step: impl FnMut(&mut C, f64, &[f64], f64) -> f64,
    est: impl Fn(&C) -> Vec<f64>,
    t_end: f64,
) -> Run {
    let p = d.p();
    let mut reference = Reference::new(d, mode);
    let mut x = vec![0.0; p];
    x[0] = 0.4;
    let [lo, hi] = d.dt_range();
    let mut draws = Draws(7);
    let (mut t, mut u_prev) = (0.0, 0.0);
    let (mut du, mut su, mut dx, mut sx, mut tail, mut slew) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    while t < t_end {
        let h = lo + (hi - lo) * draws.next();
        let r = trajectory(t, p);
        let y = x[0];
        let u = step(&mut ctl, y, &r, h);
        let ur = reference.step(y, &r, h);
        du = du.max((u - ur).abs());
        su = su.max(ur.abs());
        for (g, q) in est(&ctl).iter().zip(&reference.xh) {
            dx = dx.max((g - q).abs());
            sx = sx.max(q.abs());
        }
        slew = slew.max((u - u_prev).abs() / h);
        u_prev = u;
        if t > 0.9 * t_end {
            tail = tail.max((y - r[0]).abs());
        }
        chain(&mut x, u, t, h);
        t += h;
    }
    Run {
        u_rel: du / su,
        x_rel: dx / sx,
        tail,
        slew,
    }
}

#[test]
fn trajectory_with_random_periods_matches_the_reference_and_tracks() {
    let d = design(2, Some([0.5e-3, 2e-3]), None);
    let run = compare(
        &d,
        Mode::Trajectory,
        Loop::new(&d).unwrap(),
        |c, y, r, h| c.step_trajectory_with_period(y, [r[0], r[1], r[2]], h),
        |c| c.estimates().to_vec(),
        4.0,
    );
    // The same loop on `step_tracking`: r's derivatives (|r'''| = 8) are disturbance there.
    let tracking = compare(
        &d,
        Mode::Tracking,
        Loop::new(&d).unwrap(),
        |c, y, r, h| c.step_tracking_with_period(y, r[0], h),
        |c| c.estimates().to_vec(),
        4.0,
    );
    eprintln!(
        "u {:.2e}, xh {:.2e}, tail |y - r| {:.2e} (tracking variant: {:.2e}, agreement {:.1e})",
        run.u_rel, run.x_rel, run.tail, tracking.tail, tracking.u_rel
    );
    assert!(
        run.u_rel < 1e-9 && run.x_rel < 1e-9,
        "{} {}",
        run.u_rel,
        run.x_rel
    );
    assert!(tracking.u_rel < 1e-9 && tracking.x_rel < 1e-9);
    // It tracks: a small fraction of the amplitude 1, and better than with the derivatives
    // left to the observer.
    assert!(run.tail < 0.1, "{}", run.tail);
    assert!(
        run.tail < tracking.tail,
        "{} vs {}",
        run.tail,
        tracking.tail
    );
}

#[test]
fn tracking_with_random_periods_matches_the_reference_for_p3() {
    let d = design(3, Some([0.5e-3, 1.5e-3]), None);
    let run = compare(
        &d,
        Mode::Tracking,
        Loop3::new(&d).unwrap(),
        |c, y, r, h| c.step_tracking_with_period(y, r[0], h),
        |c| c.estimates().to_vec(),
        3.0,
    );
    eprintln!("u {:.2e}, xh {:.2e}", run.u_rel, run.x_rel);
    assert!(
        run.u_rel < 1e-9 && run.x_rel < 1e-9,
        "{} {}",
        run.u_rel,
        run.x_rel
    );
}

#[test]
fn slew_limit_holds_and_the_observer_sees_the_limited_input() {
    let du_max = 100.0;
    let d = design(2, Some([0.5e-3, 2e-3]), Some(du_max));
    let run = compare(
        &d,
        Mode::Trajectory,
        Loop::new(&d).unwrap(),
        |c, y, r, h| c.step_trajectory_with_period(y, [r[0], r[1], r[2]], h),
        |c| c.estimates().to_vec(),
        2.0,
    );
    assert!(
        run.u_rel < 1e-9 && run.x_rel < 1e-9,
        "{} {}",
        run.u_rel,
        run.x_rel
    );
    assert!(run.slew <= du_max * (1.0 + 1e-9), "{}", run.slew);
    assert!(
        run.slew >= 0.99 * du_max,
        "the limit never bound: {}",
        run.slew
    );
    // The limit is active (else this proves nothing): without it the first controls jump.
    let free = design(2, Some([0.5e-3, 2e-3]), None);
    let mut c = Loop::new(&free).unwrap();
    assert!(c.step_with_period(0.4, 1e-3).abs() > du_max * 1e-3 * 10.0);
}

#[test]
fn f32_follows_f64_on_a_trajectory() {
    let d = design(2, Some([0.5e-3, 2e-3]), Some(1e3));
    let (mut a, mut b) = (Loop::new(&d).unwrap(), Loop32::new(&d).unwrap());
    let mut draws = Draws(3);
    let (mut x, mut t, mut worst, mut size) = ([0.4, 0.0], 0.0, 0.0f64, 0.0f64);
    while t < 1.0 {
        let h = 0.5e-3 + 1.5e-3 * draws.next();
        let r = trajectory(t, 2);
        let ua = a.step_trajectory_with_period(x[0], [r[0], r[1], r[2]], h);
        let r32 = [r[0] as f32, r[1] as f32, r[2] as f32];
        let ub = b.step_trajectory_with_period(x[0] as f32, r32, h as f32);
        worst = worst.max((ua - f64::from(ub)).abs());
        size = size.max(ua.abs());
        chain(&mut x, ua, t, h);
        t += h;
    }
    assert!(worst < 1e-3 * size, "{worst} of {size}");
}

#[test]
fn measured_period_equal_to_dt_is_step_and_out_of_range_is_clamped() {
    let d = design(2, Some([0.5e-3, 2e-3]), None);
    let (mut a, mut b, mut c) = (
        Loop::new(&d).unwrap(),
        Loop::new(&d).unwrap(),
        Loop::new(&d).unwrap(),
    );
    let mut dd = Loop::new(&d).unwrap();
    for k in 0..700 {
        let y = (k as f64 * 0.01).cos();
        assert_eq!(a.step(y).to_bits(), b.step_with_period(y, 1e-3).to_bits());
        // Clamped to dt_max = 2e-3 (and +inf too; NaN is the design dt).
        let long = if k % 2 == 0 { 5e-3 } else { f64::INFINITY };
        assert_eq!(
            c.step_with_period(y, long).to_bits(),
            dd.step_with_period(y, 2e-3).to_bits()
        );
    }
    assert_eq!(a.estimates(), b.estimates());
    assert_eq!(c.estimates(), dd.estimates());
    assert!((c.time() - 700.0 * 2e-3).abs() < 1e-12, "{}", c.time());
    let mut e = Loop::new(&d).unwrap();
    let mut f = Loop::new(&d).unwrap();
    e.step_with_period(0.3, f64::NAN);
    f.step(0.3);
    assert_eq!(e.estimates(), f.estimates());
}

/// Everything observable of a controller, for "nothing committed" checks.
fn snapshot(c: &Loop) -> ([f64; 3], f64, u64, u64, f64) {
    (
        c.estimates(),
        c.time(),
        c.samples(),
        c.nonfinite_count(),
        c.last_u(),
    )
}

#[test]
fn checked_variants_refuse_and_commit_nothing() {
    let d = design(2, Some([0.5e-3, 2e-3]), None);
    let mut c = Loop::new(&d).unwrap();
    for _ in 0..5 {
        c.step(0.2);
    }
    let before = snapshot(&c);
    let nan = f64::NAN;
    let refusals = [
        c.try_step(nan).unwrap_err(),
        c.try_step_tracking(0.1, f64::INFINITY).unwrap_err(),
        c.try_step_trajectory(0.1, [0.0, nan, 0.0]).unwrap_err(),
        c.try_step_with_period(0.1, 3e-3).unwrap_err(),
        c.try_step_with_period(0.1, nan).unwrap_err(),
        c.try_step_tracking_with_period(0.1, 0.0, 1e-4).unwrap_err(),
        c.try_step_trajectory_with_period(0.1, [0.0; 3], 1.0)
            .unwrap_err(),
        c.try_observe(0.1, nan).unwrap_err(),
        c.try_observe_tracking(0.1, nan, 0.0).unwrap_err(),
        c.try_observe_with_period(0.1, 0.0, 0.0).unwrap_err(),
        c.try_observe_tracking_with_period(nan, 0.0, 0.0, 1e-3)
            .unwrap_err(),
    ];
    assert_eq!(snapshot(&c), before);
    assert_eq!(refusals[0], StepError::NonFinite { input: "y" });
    assert_eq!(refusals[1], StepError::NonFinite { input: "r" });
    assert_eq!(refusals[2], StepError::NonFinite { input: "r" });
    assert_eq!(
        refusals[3],
        StepError::Period {
            dt: 3e-3,
            min: 0.5e-3,
            max: 2e-3
        }
    );
    assert!(matches!(refusals[4], StepError::Period { .. }));
    assert_eq!(refusals[7], StepError::NonFinite { input: "u" });
    assert!(refusals[3].to_string().contains("dt_range"));
    // Accepted inputs: the checked method is the plain one, bit for bit.
    let mut twin = Loop::new(&d).unwrap();
    for _ in 0..5 {
        twin.step(0.2);
    }
    let (u1, u2) = (
        c.try_step_tracking_with_period(0.3, 0.1, 1.5e-3).unwrap(),
        twin.step_tracking_with_period(0.3, 0.1, 1.5e-3),
    );
    assert_eq!(u1.to_bits(), u2.to_bits());
    assert_eq!(snapshot(&c), snapshot(&twin));
    // The plain methods keep the skip policy: counted, time advances.
    twin.step_tracking(0.3, nan);
    assert_eq!(twin.nonfinite_count(), 1);
    assert_eq!(twin.samples(), 7);
}

#[test]
fn split_variants_compose_to_step() {
    let d = design(2, Some([0.5e-3, 2e-3]), Some(300.0));
    let (mut a, mut b) = (Loop::new(&d).unwrap(), Loop::new(&d).unwrap());
    for k in 0..600 {
        let t = k as f64 * 1e-3;
        let r = trajectory(t, 2);
        let r = [r[0], r[1], r[2]];
        let h = 0.5e-3 + (k % 7) as f64 * 0.2e-3;
        let y = 0.3 * (3.0 * t).cos();
        let (ua, ub) = match k % 3 {
            0 => {
                let u = b.control_trajectory_with_period(y, r, h);
                b.observe_with_period(y, u, h);
                (a.step_trajectory_with_period(y, r, h), u)
            }
            1 => {
                let u = b.control_tracking(y, r[0]);
                b.observe_tracking(y, r[0], u);
                (a.step_tracking(y, r[0]), u)
            }
            _ => {
                let u = b.control_tracking_with_period(y, r[0], h);
                b.observe_tracking_with_period(y, r[0], u, h);
                (a.step_tracking_with_period(y, r[0], h), u)
            }
        };
        assert_eq!(ua.to_bits(), ub.to_bits(), "sample {k}");
    }
    assert_eq!(a.estimates(), b.estimates());
    assert_eq!(a.time().to_bits(), b.time().to_bits());
}

#[test]
fn reset_to_starts_bumplessly() {
    let d = design(2, None, None);
    let y0 = 0.8;
    let (mut cold, mut warm) = (Loop::new(&d).unwrap(), Loop::new(&d).unwrap());
    warm.step(0.1);
    warm.reset_to(y0);
    assert_eq!(warm.estimates(), [y0, 0.0, 0.0]);
    assert_eq!((warm.time(), warm.samples()), (0.0, 0));
    // First control: the law reads y, not xih_1, so it is the cold start's.
    assert_eq!(cold.step(y0).to_bits(), warm.step(y0).to_bits());
    // First observer update: zero innovation, so the disturbance estimate is not kicked:
    // cold: dt g_3(0) y0 with g_3(0) = (k/T_o)^3 + ... > 0; warm: exactly 0.
    assert_eq!(warm.estimates()[2], 0.0);
    assert!(cold.estimates()[2].abs() > 0.1, "{}", cold.estimates()[2]);
    // And so the second control stays near the first.
    let (uc, uw) = (cold.step(y0), warm.step(y0));
    assert!(uw.abs() < uc.abs(), "{uw} vs {uc}");
}

#[test]
fn design_rejects_bad_limits() {
    let e = std::panic::catch_unwind(|| design(2, Some([2e-3, 3e-3]), None));
    assert!(e.is_err());
    let base = design(2, None, None);
    let polys: Vec<&[f64]> = (0..=2).map(|i| base.gain_polynomial(i)).collect();
    let parts = DesignParts {
        p: 2,
        l: base.l(),
        gain_polynomials: &polys,
        a: base.a(),
        dt: 1e-3,
        t_o: 0.4,
        t_c: 0.3,
        ..DesignParts::EMPTY
    };
    let msg = |p: DesignParts<'_>| Design::from_parts(p).unwrap_err().to_string();
    assert!(msg(DesignParts {
        dt_range: Some([0.0, 1e-3]),
        ..parts
    })
    .contains("dt_range[0] must be > 0"));
    assert!(msg(DesignParts {
        dt_range: Some([1e-3, 0.35]),
        ..parts
    })
    .contains("controller.T"));
    assert!(msg(DesignParts {
        dt_range: Some([1e-3, 0.9e-3]),
        ..parts
    })
    .contains(">= dt"));
    assert!(msg(DesignParts {
        du_max: Some(0.0),
        ..parts
    })
    .contains("controller.du_max"));
    assert!(msg(DesignParts {
        du_max: Some(f64::NAN),
        ..parts
    })
    .contains("controller.du_max"));
}
