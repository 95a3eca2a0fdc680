//! The gain profiles (docs/MATH.md section 14) in the generated code, f64 and f32, against a
//! direct f64 implementation of the observer and the law that computes `mu` in closed form,
//! `(1 + e^{t/T})/2`, at every sample (no recursion, no clamp): unbounded keeps the gain
//! polynomials and `rho_c = (1/T_c)(1 - 1/(2 mu_c))` for all `t`, fixed runs `g = L`,
//! `rho_c = 0` from `t = 0`. The unbounded run goes past the generated code's end of the `mu`
//! recursion (`T ln 2^61`) and far beyond, where `mu` would overflow `f32`.

use ftofc_runtime::{ftofc, Design, Profile};

#[ftofc(p = 2)]
struct Loop;

#[ftofc(p = 2, float = f32)]
struct Loop32;

#[ftofc(p = 2, spec = "../specs/paper/example1-unbounded.toml")]
struct Embedded;

/// Example 1's gains with short time constants (`T_o = T_c = 0.05`, so the unbounded
/// recursion ends after 2.1 s) and a boundary layer (a continuous law, so that rounding cannot
/// flip a `sgn`).
fn design(profile: &str) -> Design {
    let spec = format!(
        "name = \"p\"\np = 2\ndt = 1e-4\n[observer]\nT = 0.05\nL = [9.0, 26.0, 24.0]\nprofile = \"{profile}\"\n[controller]\nT = 0.05\na = [1.0]\nk2 = 2.0\ntheta = 25.0\nphi = 0.05\nprofile = \"{profile}\"\n"
    );
    let report = ftofc_design_core::design_str_with(
        &spec,
        "p.toml",
        &ftofc_design_core::DesignOptions::checks_only(),
    )
    .expect("designs");
    Design::from_json_allow_invalid(&report.to_json()).expect("reads")
}

/// The direct implementation: estimates and `u` at sample `k` for the measured `y`.
struct Direct {
    d: Design,
    xh: [f64; 3],
}

impl Direct {
    fn mu(t: f64, big_t: f64) -> f64 {
        0.5 * (1.0 + (t / big_t).exp())
    }

    /// `(g, rho_c)` at time `t`, from the profile's definition.
    fn gains(&self, t: f64) -> ([f64; 3], f64) {
        let d = &self.d;
        let l = [d.l()[0], d.l()[1], d.l()[2]];
        let poly = |x: f64| {
            let mut g = [0.0; 3];
            for (i, gi) in g.iter_mut().enumerate() {
                *gi = d
                    .gain_polynomial(i)
                    .iter()
                    .rev()
                    .fold(0.0, |acc, c| c + x * acc);
            }
            g
        };
        let (to, tc) = (d.t_o(), d.t_c());
        let g = match d.observer_profile() {
            Profile::Fixed => l,
            Profile::Unbounded => poly(1.0 / Self::mu(t, to)),
            Profile::Saturated if t < to => poly(1.0 / Self::mu(t, to)),
            Profile::Saturated => l,
        };
        let rho = match d.controller_profile() {
            Profile::Fixed => 0.0,
            Profile::Unbounded => (1.0 - 0.5 / Self::mu(t, tc)) / tc,
            Profile::Saturated if t < tc => (1.0 - 0.5 / Self::mu(t, tc)) / tc,
            Profile::Saturated => 0.0,
        };
        (g, rho)
    }

    fn step(&mut self, k: u64, y: f64) -> f64 {
        let d = &self.d;
        let (dt, a1, k2, theta, phi) = (d.dt(), d.a()[0], d.k2(), d.theta(), d.phi());
        let t = k as f64 * dt;
        let (g, rho) = self.gains(t);
        let [x1, x2, x3] = self.xh;
        let s = x2 + a1 * y;
        let u = -(rho + k2) * s - a1 * x2 - x3 - theta * (s / phi).clamp(-1.0, 1.0);
        let e = y - x1;
        self.xh = [
            x1 + dt * (x2 + g[0] * e),
            x2 + dt * (x3 + u + g[1] * e),
            x3 + dt * (g[2] * e),
        ];
        u
    }
}

/// Relative difference with a floor of 1.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

/// Closed loop (Euler double integrator, Example 1's disturbance) driven by the generated f64
/// controller; the direct implementation and the f32 controller see the same `y`. Returns
/// the worst relative differences (f64, f32) of `u` and of the estimates.
fn agreement(profile: &str, steps: u64) -> (f64, f64) {
    let d = design(profile);
    let (mut gen, mut g32) = (Loop::new(&d).unwrap(), Loop32::new(&d).unwrap());
    let mut direct = Direct { d, xh: [0.0; 3] };
    let dt = d.dt();
    let mut x = [1.0, -1.0];
    let (mut worst, mut worst32) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let y = x[0];
        let u = gen.step(y);
        let u32 = g32.step(y as f32);
        let ur = direct.step(k, y);
        worst = worst.max(rel(u, ur));
        worst32 = worst32.max(rel(f64::from(u32), ur));
        for i in 0..3 {
            worst = worst.max(rel(gen.estimates()[i], direct.xh[i]));
            worst32 = worst32.max(rel(f64::from(g32.estimates()[i]), direct.xh[i]));
        }
        let t = k as f64 * dt;
        x = [
            x[0] + dt * x[1],
            x[1] + dt * (u + (t.sin() + t.cos()) / 2.0),
        ];
    }
    assert!(gen.estimates().iter().all(|v| v.is_finite()));
    assert_eq!((gen.nonfinite_count(), g32.nonfinite_count()), (0, 0));
    (worst, worst32)
}

#[test]
fn unbounded_agrees_with_the_closed_form_past_the_recursion_end() {
    let d = design("unbounded");
    // The recursion ends at T ln 2^61 = 2.11410 s: sample 21141 is the first at or after it.
    let end = 0.05 * 61.0 * std::f64::consts::LN_2;
    assert!((end - 2.114_10).abs() < 1e-5);
    assert_eq!(d.observer_steps(), (end / 1e-4).ceil() as u64);
    let g0: Vec<f64> = (0..3).map(|i| d.gain_polynomial(i)[0]).collect();
    assert_eq!(d.steady_gains(), &g0[..]);
    assert!((d.steady_rate_c() - 20.0).abs() < 1e-12);
    let (w, w32) = agreement("unbounded", 30_000);
    assert!(w < 1e-9, "f64: worst relative difference {w:e}");
    // f32 rounding (6e-8) amplified by the boundary layer's gain theta/phi = 500 and the large
    // gains of T_o = 0.05: a sanity bound, the f64 comparison is the exact one.
    assert!(w32 < 1e-2, "f32: worst relative difference {w32:e}");
}

#[test]
fn fixed_agrees_with_the_linear_eso() {
    let d = design("fixed");
    assert_eq!((d.observer_steps(), d.controller_steps()), (0, 0));
    let (w, w32) = agreement("fixed", 5_000);
    assert!(w < 1e-9, "f64: worst relative difference {w:e}");
    assert!(w32 < 2e-3, "f32: worst relative difference {w32:e}");
}

#[test]
fn saturated_still_agrees() {
    let (w, w32) = agreement("saturated", 5_000);
    assert!(w < 1e-9 && w32 < 2e-3, "{w:e} {w32:e}");
}

/// Far past the end of the recursion (40 times it), f32 included: finite, no skipped sample.
#[test]
fn unbounded_stays_finite_for_long_runs() {
    let d = design("unbounded");
    let mut c = Loop32::new(&d).unwrap();
    let mut x = [1.0f32, -1.0];
    for _ in 0..850_000 {
        let u = c.step(x[0]);
        x = [x[0] + 1e-4 * x[1], x[1] + 1e-4 * (u + 0.5)];
    }
    assert!(c.estimates().iter().all(|v| v.is_finite()) && x[0].is_finite());
    assert_eq!(c.nonfinite_count(), 0);
    assert!(x[0].abs() < 0.1, "regulated: x1 = {}", x[0]);
}

#[test]
fn embedded_design_carries_the_profile() {
    let d = Embedded::DESIGN;
    assert_eq!(
        (d.observer_profile(), d.controller_profile()),
        (Profile::Unbounded, Profile::Unbounded)
    );
    // T_o = 5: the recursion runs 5 ln 2^61 = 211.4 s.
    assert!((d.observer_schedule_end() - 5.0 * 61.0 * std::f64::consts::LN_2).abs() < 1e-9);
}
