//! Behaviour of the generated `step` against hand computations and an independent plain
//! implementation of docs/MATH.md sections 4-5 (direct `exp`, `Vec`s, loops).

use ftofc_runtime::{ftofc, Design, DesignError, DesignParts};

#[ftofc(p = 1)]
struct P1;

#[ftofc(p = 2)]
struct P2;

#[ftofc(p = 3)]
struct P3;

#[ftofc(p = 8)]
struct P8;

#[ftofc(p = 2, float = f32)]
struct P2f;

const P1_DESIGN: DesignParts<'static> = DesignParts {
    p: 1,
    dt: 1e-3,
    t_o: 1.0,
    t_c: 1.0,
    k2: 1.0,
    theta: 0.5,
    l: &[3.0, 2.0],
    gain_polynomials: &[&[7.0, -2.0], &[2.0, 1.0, 0.5]],
    ..DesignParts::EMPTY
};

#[test]
fn p1_first_two_steps_by_hand() {
    let d = Design::from_parts(P1_DESIGN).unwrap();
    let mut c = P1::new(&d).unwrap();
    // k = 0: mu = 1, x = 1: g = (5, 3.5), rho_c = 1/2, sigmah = y = 0.2.
    // u = -(0.5 + 1) 0.2 - 0 - 0.5 sgn(0.2) = -0.8
    let u0 = c.step(0.2);
    assert!((u0 - (-0.8)).abs() < 1e-15, "{u0}");
    // xih_1 = 0 + dt (0 + u + g1 e) = 1e-3 (-0.8 + 1.0); xih_2 = 1e-3 * 3.5 * 0.2
    let [a, b] = c.estimates();
    assert!(
        (a - 2e-4).abs() < 1e-18 && (b - 7e-4).abs() < 1e-18,
        "{a} {b}"
    );
    // k = 1, t = 1e-3: mu = (1 + e^t)/2.
    let mu = (1.0 + 1e-3f64.exp()) / 2.0;
    let rho = 1.0 - 1.0 / (2.0 * mu);
    let u1 = c.step(0.1);
    let expect = -(rho + 1.0) * 0.1 - 7e-4 - 0.5;
    assert!((u1 - expect).abs() < 1e-14, "{u1} vs {expect}");
    let x = 1.0 / mu;
    let (g1, g2) = (7.0 - 2.0 * x, 2.0 + x + 0.5 * x * x);
    let e = 0.1 - 2e-4;
    let want = [2e-4 + 1e-3 * (7e-4 + u1 + g1 * e), 7e-4 + 1e-3 * g2 * e];
    let got = c.estimates();
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-16, "{got:?} vs {want:?}");
    }
    assert!((c.time() - 2e-3).abs() < 1e-18);
    assert_eq!(c.samples(), 2);
    c.reset();
    assert_eq!(
        (c.time(), c.estimates(), c.samples(), c.last_u()),
        (0.0, [0.0; 2], 0, 0.0)
    );
    assert_eq!(c.step(0.2), u0, "reset restarts the time-varying gains");
}

/// Plain reference of docs/MATH.md sections 4-5: gains from the polynomials with `mu` by direct `exp`.
pub struct Reference {
    p: usize,
    dt: f64,
    t_o: f64,
    t_c: f64,
    l: Vec<f64>,
    polys: Vec<Vec<f64>>,
    a: Vec<f64>,
    k2: f64,
    theta: f64,
    phi: f64,
    b0: f64,
    lim: (f64, f64),
    /// Estimates.
    pub xh: Vec<f64>,
    k: u64,
}

impl Reference {
    fn new(d: &DesignParts<'_>) -> Self {
        Reference {
            p: d.p,
            dt: d.dt,
            t_o: d.t_o,
            t_c: d.t_c,
            l: d.l.to_vec(),
            polys: d.gain_polynomials.iter().map(|c| c.to_vec()).collect(),
            a: d.a.to_vec(),
            k2: d.k2,
            theta: d.theta,
            phi: d.phi,
            b0: d.b0,
            lim: (
                d.u_min.unwrap_or(f64::NEG_INFINITY),
                d.u_max.unwrap_or(f64::INFINITY),
            ),
            xh: vec![0.0; d.p + 1],
            k: 0,
        }
    }

    fn t(&self) -> f64 {
        self.k as f64 * self.dt
    }

    /// The control law of docs/MATH.md section 5 at the current sample.
    fn law(&self, y: f64) -> f64 {
        let p = self.p;
        let t = self.t();
        let rho = if t < self.t_c {
            (1.0 - 1.0 / (1.0 + (t / self.t_c).exp())) / self.t_c
        } else {
            0.0
        };
        let xh = &self.xh;
        let mut s = if p == 1 { y } else { xh[p - 1] + self.a[0] * y };
        for i in 2..p {
            s += self.a[i - 1] * xh[i - 1];
        }
        let sw = if self.phi > 0.0 {
            (s / self.phi).clamp(-1.0, 1.0)
        } else {
            f64::from(s > 0.0) - f64::from(s < 0.0)
        };
        let mut v = -(rho + self.k2) * s - xh[p] - self.theta * sw;
        for i in 1..p {
            v -= self.a[i - 1] * xh[i];
        }
        (v / self.b0).clamp(self.lim.0, self.lim.1)
    }

    /// The observer of docs/MATH.md section 4, one Euler step with the applied physical input `u`.
    fn observe(&mut self, y: f64, u: f64) {
        let (p, n) = (self.p, self.p + 1);
        let t = self.t();
        let g: Vec<f64> = if t < self.t_o {
            let x = 2.0 / (1.0 + (t / self.t_o).exp());
            self.polys
                .iter()
                .map(|c| c.iter().rev().fold(0.0, |acc, ci| acc * x + ci))
                .collect()
        } else {
            self.l.clone()
        };
        let xh = &self.xh;
        let e = y - xh[0];
        let mut next = vec![0.0; n];
        for i in 0..n {
            let drift = if i + 1 < n { xh[i + 1] } else { 0.0 };
            let input = if i + 1 == p { self.b0 * u } else { 0.0 };
            next[i] = xh[i] + self.dt * (drift + input + g[i] * e);
        }
        self.xh = next;
        self.k += 1;
    }

    fn step(&mut self, y: f64) -> f64 {
        let u = self.law(y);
        self.observe(y, u);
        u
    }
}

fn rel_close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * scale.max(1e-300)
}

/// A test signal that is not a solution of anything: the comparison is of the maps y -> u.
fn signal(k: usize) -> f64 {
    let t = k as f64 * 1e-3;
    (3.0 * t).sin() + 0.3 * (11.0 * t).cos() - 0.2
}

fn compare<const N: usize>(
    parts: DesignParts<'_>,
    steps: usize,
    mut gen_step: impl FnMut(f64) -> (f64, [f64; N]),
) {
    let mut r = Reference::new(&parts);
    let mut scale: f64 = 1e-12;
    for k in 0..steps {
        let y = signal(k);
        let (u, xh) = gen_step(y);
        let ur = r.step(y);
        scale = scale.max(ur.abs());
        for (g, w) in xh.iter().zip(&r.xh) {
            scale = scale.max(w.abs());
            assert!(
                rel_close(*g, *w, scale, 1e-12),
                "k {k}: {xh:?} vs {:?}",
                r.xh
            );
        }
        assert!(rel_close(u, ur, scale, 1e-12), "k {k}: u {u} vs {ur}");
    }
}

#[test]
fn p1_matches_reference_through_saturation() {
    let d = Design::from_parts(P1_DESIGN).unwrap();
    let mut c = P1::new(&d).unwrap();
    compare::<2>(P1_DESIGN, 2500, |y| (c.step(y), c.estimates()));
}

const P3_DESIGN: DesignParts<'static> = DesignParts {
    p: 3,
    m: 1,
    dt: 1e-3,
    t_o: 0.7,
    t_c: 1.3,
    k2: 0.5,
    theta: 0.8,
    phi: 0.05,
    b0: 2.0,
    u_min: Some(-3.0),
    u_max: Some(2.5),
    l: &[10.0, 35.0, 50.0, 24.0],
    gain_polynomials: &[
        &[10.5, 0.3],
        &[35.0, -1.0, 0.25],
        &[50.0, 2.0, -0.5, 0.125],
        &[24.0, 1.0, 0.5, -0.25, 0.1],
    ],
    a: &[2.0, 3.0],
    ..DesignParts::EMPTY
};

#[test]
fn p3_with_b0_limits_and_boundary_layer_matches_reference() {
    let d = Design::from_parts(P3_DESIGN).unwrap();
    let mut c = P3::new(&d).unwrap();
    let mut saturated = 0;
    compare::<4>(P3_DESIGN, 2000, |y| {
        let u = c.step(y);
        saturated += usize::from(u == -3.0 || u == 2.5);
        (u, c.estimates())
    });
    assert!(saturated > 0, "the limits were exercised");
}

#[test]
fn p8_matches_reference() {
    let l = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    let rows: Vec<Vec<f64>> = (0..9)
        .map(|i| (0..i + 2).map(|j| l[i] + 0.1 * j as f64).collect())
        .collect();
    let refs: Vec<&[f64]> = rows.iter().map(|r| r.as_slice()).collect();
    let parts = DesignParts {
        p: 8,
        l: &l,
        gain_polynomials: &refs,
        a: &[1.0, 0.5, 0.25, 0.125, 0.1, 0.2, 0.3],
        dt: 1e-3,
        t_o: 0.5,
        t_c: 0.5,
        ..DesignParts::EMPTY
    };
    let d = Design::from_parts(parts).unwrap();
    let mut c = P8::new(&d).unwrap();
    compare::<9>(parts, 300, |y| (c.step(y), c.estimates()));
}

fn p2_parts() -> DesignParts<'static> {
    DesignParts {
        p: 2,
        dt: 1e-3,
        t_o: 1.0,
        t_c: 1.0,
        l: &[6.0, 11.0, 6.0],
        gain_polynomials: &[&[9.0, -1.0], &[20.0, 2.0, -3.0], &[12.0, -1.0, 0.5, 0.25]],
        a: &[1.0],
        ..DesignParts::EMPTY
    }
}

#[test]
fn f32_tracks_f64() {
    let d = Design::from_parts(p2_parts()).unwrap();
    let mut c64 = P2::new(&d).unwrap();
    let mut c32 = P2f::new(&d).unwrap();
    for k in 0..3000 {
        let y = signal(k);
        let (u64_, u32_) = (c64.step(y), c32.step(y as f32));
        assert!(
            (f64::from(u32_) - u64_).abs() < 1e-4 * (1.0 + u64_.abs()),
            "k {k}"
        );
    }
    // Over the transient the f32 time base (compensated mu recursion) stays on the f64 one.
    let (a, b) = (c64.estimates(), c32.estimates());
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x - f64::from(y)).abs() < 1e-3 * (1.0 + x.abs()),
            "{a:?} {b:?}"
        );
    }
}

#[test]
fn nonfinite_measurement_holds_state_and_returns_last_u() {
    let d = Design::from_parts(p2_parts()).unwrap();
    let mut c = P2::new(&d).unwrap();
    let mut r = P2::new(&d).unwrap();
    for k in 0..10 {
        c.step(signal(k));
        r.step(signal(k));
    }
    let (xh, u, t) = (c.estimates(), c.last_u(), c.time());
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(c.step(bad), u);
        assert_eq!(c.estimates(), xh);
    }
    assert_eq!(c.nonfinite_count(), 3);
    assert!((c.time() - (t + 3.0 * 1e-3)).abs() < 1e-15, "time advances");
    // Overflowing state from a finite (absurd) y is refused the same way.
    assert_eq!(c.step(1e308), u);
    assert_eq!(c.estimates(), xh);
    assert_eq!(c.nonfinite_count(), 4);
    assert!(c.step(0.1).is_finite());
}

#[test]
fn wrong_p_and_bad_designs_are_refused() {
    let d = Design::from_parts(p2_parts()).unwrap();
    assert_eq!(
        P3::new(&d).err(),
        Some(DesignError::WrongP {
            expected: 3,
            found: 2
        })
    );
    let bad = |parts: DesignParts<'static>| Design::from_parts(parts).unwrap_err().to_string();
    assert_eq!(
        bad(DesignParts {
            l: &[1.0, 2.0],
            ..p2_parts()
        }),
        "observer.L: expected 3 entries, found 2"
    );
    assert_eq!(
        bad(DesignParts {
            gain_polynomials: &[&[1.0, 2.0], &[1.0, 2.0, 3.0], &[1.0]],
            ..p2_parts()
        }),
        "observer.gain_polynomials[2]: expected 4 entries, found 1"
    );
    assert_eq!(
        bad(DesignParts {
            a: &[f64::NAN],
            ..p2_parts()
        }),
        "controller.a[0]: must be a finite number (of the generated float type)"
    );
    assert_eq!(
        bad(DesignParts {
            dt: 0.0,
            ..p2_parts()
        }),
        "dt: must be > 0 (got 0)"
    );
    assert_eq!(
        bad(DesignParts {
            dt: 2.0,
            ..p2_parts()
        }),
        "dt: must be <= observer.T (got 2)"
    );
    assert_eq!(
        bad(DesignParts {
            b0: 0.0,
            ..p2_parts()
        }),
        "controller.b0: must be nonzero (got 0)"
    );
    assert_eq!(
        bad(DesignParts {
            u_min: Some(1.0),
            u_max: Some(1.0),
            ..p2_parts()
        }),
        "controller.u_min: must be < controller.u_max (got 1)"
    );
    assert_eq!(
        bad(DesignParts { p: 9, ..p2_parts() }),
        "p: must be in 1..=8 (got 9)"
    );
    assert_eq!(
        bad(DesignParts {
            valid: false,
            ..p2_parts()
        })
        .split(':')
        .next(),
        Some("valid")
    );
    assert!(Design::from_parts_allow_invalid(DesignParts {
        valid: false,
        ..p2_parts()
    })
    .is_ok());
    // f32 overflow is caught when the f32 controller is built.
    let huge = Design::from_parts(DesignParts {
        k2: 1e300,
        ..p2_parts()
    })
    .unwrap();
    assert_eq!(
        P2f::new(&huge).err(),
        Some(DesignError::NonFinite {
            field: "controller.k2",
            index: None
        })
    );
}

/// Everything observable about a controller, compared bit for bit.
fn state<const N: usize>(xh: [f64; N], last_u: f64, samples: u64, nonfinite: u64) -> String {
    let bits: Vec<u64> = xh.iter().map(|v| v.to_bits()).collect();
    format!("{bits:?} {} {samples} {nonfinite}", last_u.to_bits())
}

/// `observe(y, u_k)` with `u_k` the output of `step(y)` (of a twin) reproduces `step` exactly,
/// through both saturations of the time-varying gains, the limits, and skipped samples.
macro_rules! observe_is_step {
    ($ty:ident, $parts:expr, $steps:expr, $f:ty) => {{
        let d = Design::from_parts($parts).unwrap();
        let (mut a, mut b) = ($ty::new(&d).unwrap(), $ty::new(&d).unwrap());
        for k in 0..$steps {
            let y = if k % 97 == 13 {
                <$f>::NAN
            } else {
                signal(k) as $f
            };
            let ub = b.control(y);
            let ua = a.step(y);
            assert_eq!(
                ua.to_bits(),
                ub.to_bits(),
                "control(y) is step(y)'s output, k {k}"
            );
            b.observe(y, ua);
            let (xa, xb) = (a.estimates(), b.estimates());
            assert_eq!(xa.map(|v| v.to_bits()), xb.map(|v| v.to_bits()), "k {k}");
            assert_eq!(
                (
                    a.last_u().to_bits(),
                    a.samples(),
                    a.nonfinite_count(),
                    a.time().to_bits()
                ),
                (
                    b.last_u().to_bits(),
                    b.samples(),
                    b.nonfinite_count(),
                    b.time().to_bits()
                ),
                "k {k}"
            );
        }
        assert!(a.nonfinite_count() > 0);
    }};
}

#[test]
fn observe_with_own_control_is_step_bit_for_bit() {
    observe_is_step!(P1, P1_DESIGN, 2500, f64);
    observe_is_step!(P2, p2_parts(), 2500, f64);
    observe_is_step!(P3, P3_DESIGN, 2000, f64);
    observe_is_step!(P2f, p2_parts(), 2500, f32);
}

#[test]
fn control_changes_no_state() {
    let d = Design::from_parts(P3_DESIGN).unwrap();
    let mut c = P3::new(&d).unwrap();
    for k in 0..50 {
        c.step(signal(k));
    }
    let before = state(c.estimates(), c.last_u(), c.samples(), c.nonfinite_count());
    let u = c.control(0.3);
    assert_eq!(c.control(0.3).to_bits(), u.to_bits());
    assert_eq!(
        c.control(f64::NAN),
        c.last_u(),
        "non-finite y: the last control"
    );
    assert_eq!(
        state(c.estimates(), c.last_u(), c.samples(), c.nonfinite_count()),
        before
    );
    assert_eq!(c.step(0.3).to_bits(), u.to_bits());
}

/// With an input the controller did not choose (beyond its limits, so not clamped either),
/// `observe` is the reference observer of docs/MATH.md section 4 with `b0 = 2` and the same schedule.
#[test]
fn observe_matches_reference_with_external_input() {
    let d = Design::from_parts(P3_DESIGN).unwrap();
    let mut c = P3::new(&d).unwrap();
    let mut r = Reference::new(&P3_DESIGN);
    let mut scale: f64 = 1e-12;
    // Through the observer saturation at T_o = 0.7 s and the controller's at T_c = 1.3 s.
    for k in 0..2000 {
        let y = signal(k);
        let u = 6.0 * (2.0 * k as f64 * 1e-3).sin(); // |u| up to 6, limits are [-3, 2.5]
        c.observe(y, u);
        r.observe(y, u);
        for (g, w) in c.estimates().iter().zip(&r.xh) {
            scale = scale.max(w.abs());
            assert!(rel_close(*g, *w, scale, 1e-12), "k {k}: {g} vs {w}");
        }
        assert_eq!(c.last_u(), u, "the applied input, as given");
        assert_eq!(c.samples(), k as u64 + 1);
    }
    // The control law then runs on the estimates the external input produced.
    let y = 0.2;
    assert!(rel_close(c.control(y), r.law(y), 10.0, 1e-12));
}

#[test]
fn observe_skips_nonfinite_measurement_or_input() {
    let d = Design::from_parts(p2_parts()).unwrap();
    let mut c = P2::new(&d).unwrap();
    for k in 0..10 {
        c.observe(signal(k), 0.5);
    }
    let (xh, u, t) = (c.estimates(), c.last_u(), c.time());
    assert_eq!(u, 0.5);
    for (y, u_in) in [
        (f64::NAN, 1.0),
        (f64::INFINITY, 1.0),
        (0.1, f64::NAN),
        (0.1, f64::NEG_INFINITY),
    ] {
        c.observe(y, u_in);
        assert_eq!(c.estimates(), xh);
        assert_eq!(c.last_u(), u);
    }
    assert_eq!(c.nonfinite_count(), 4);
    assert!((c.time() - (t + 4.0 * 1e-3)).abs() < 1e-15, "time advances");
    // A measurement that would overflow the state is refused the same way.
    c.observe(1e308, 0.5);
    assert_eq!(c.estimates(), xh);
    assert_eq!(c.nonfinite_count(), 5);
    // And step after observe holds the last applied input on a bad sample.
    assert_eq!(c.step(f64::NAN), 0.5);
}
