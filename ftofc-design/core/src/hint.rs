//! Actionable failures: the nearest change that makes a failing check pass, computed with the
//! exact decisions of the checks themselves and verified before it is suggested (docs/TUNING.md),
//! and the noise-gain warning of a design that passes.
//!
//! Every suggested number is rounded *up* to three significant digits (what a user types) and
//! then re-decided exactly; a candidate that fails is raised by one unit in the last digit until
//! one passes (at most [`MAX_TRIES`] steps), so the hint is a value that passes, not an estimate.

use crate::checks::{roots_left_of, Bound, Decision};
use crate::poly::Poly;
use crate::rational::{from_decimal_f64, q_int, Q};
use crate::spec::GainSource;
use ftofc_document::DesignReport;

mod cert;
mod frozen;
mod sampled;

pub(crate) use cert::{hurwitz_hint, CertTarget};
pub(crate) use frozen::euler_hint;
pub(crate) use sampled::sampled_hint;

/// How many candidates above the estimate are decided before a hint gives up.
const MAX_TRIES: usize = 200;

/// The noise-gain figure above which a passing design gets a warning (see [`noise_gain`]).
pub const NOISE_GAIN_LIMIT: f64 = 0.1;

/// A bound `-factor e/((1+e) T)` that the roots of `poly` must clear: Remark 4 (`factor = k`,
/// `T = T_o`, the observer's `A_o`) or Corollary 1 (`factor = 1`, `T = T_c`, the surface `C_a`).
pub(crate) struct Target<'a> {
    /// Characteristic polynomial (exact).
    pub poly: &'a Poly,
    /// `k` or 1.
    pub factor: usize,
    /// The time constant as given.
    pub t: f64,
    /// Its exact value.
    pub t_exact: &'a Q,
    /// `max Re` of the roots (floating).
    pub max_real: f64,
    /// How the roots were given.
    pub gains: &'a GainSource,
    /// `"observer"` or `"controller"`.
    pub table: &'a str,
}

/// `v` rounded up to 3 significant digits, as the `(mantissa, exponent)` of `m 10^e`,
/// `100 <= m <= 1000`.
fn up3(v: f64) -> (i64, i32) {
    let e = v.abs().log10().floor() as i32 - 2;
    let mut m = (v / 10f64.powi(e) - 1e-9).ceil() as i64;
    while decimal(m, e) < v {
        m += 1;
    }
    (m, e)
}

/// The `f64` of the decimal `m 10^e` (parsed, so it is what the user would type).
fn decimal(m: i64, e: i32) -> f64 {
    format!("{m}e{e}").parse().unwrap_or(f64::INFINITY)
}

/// The smallest 3-digit decimal `>= estimate` (then one unit in the last digit at a time) that
/// `passes`; `None` when none of [`MAX_TRIES`] does.
fn first_passing(estimate: f64, passes: impl Fn(&Q) -> bool) -> Option<f64> {
    if !(estimate.is_finite() && estimate > 0.0) {
        return None;
    }
    let (mut m, e) = up3(estimate);
    for _ in 0..MAX_TRIES {
        let v = decimal(m, e);
        if passes(&from_decimal_f64(v)?) {
            return Some(v);
        }
        m += 1;
    }
    None
}

/// `v` rounded down to 3 significant digits, as `(m, e)` of `m 10^e`, `100 <= m < 1000`.
fn down3(v: f64) -> (i64, i32) {
    let e = v.abs().log10().floor() as i32 - 2;
    let mut m = (v / 10f64.powi(e) + 1e-9).floor() as i64;
    while decimal(m, e) > v {
        m -= 1;
    }
    (m, e)
}

/// One unit less in the last of 3 significant digits (`100 10^e` steps down to `999 10^(e-1)`).
fn step_down((m, e): (i64, i32)) -> (i64, i32) {
    if m > 100 {
        (m - 1, e)
    } else {
        (999, e - 1)
    }
}

/// The largest 3-digit decimal `<= estimate` (then one unit in the last digit lower at a time)
/// that `passes`; `None` when none of [`MAX_TRIES`] does.
fn last_passing(estimate: f64, passes: impl Fn(f64) -> bool) -> Option<f64> {
    if !(estimate.is_finite() && estimate > 0.0) {
        return None;
    }
    let mut d = down3(estimate);
    for _ in 0..MAX_TRIES {
        let v = decimal(d.0, d.1);
        if passes(v) {
            return Some(v);
        }
        d = step_down(d);
    }
    None
}

/// The observer of a design as the pole-scale hints need it: every pole times `s` is
/// `L_i -> s^i L_i`, with the gain schedule re-derived for the same `T_o`.
pub(crate) struct Observer<'a> {
    /// Relative degree `p`.
    pub p: usize,
    /// Observer exponent `k = p + m + 1`.
    pub k: usize,
    /// `T_o`, exact and as given.
    pub t_o: &'a Q,
    /// `T_o` as given.
    pub t_o_value: f64,
    /// The exact gains `L`.
    pub l: &'a [Q],
    /// How the gains were given (a bandwidth is hinted as a bandwidth, otherwise as a scale).
    pub gains: &'a GainSource,
}

/// Scaled observer gains `s^i L_i` as floats, and the float coefficients of their schedule.
pub(crate) struct ScaledGains {
    /// The floats of `s^i L_i`.
    pub values: Vec<f64>,
    /// The re-derived gain polynomials' float coefficients.
    pub coeffs: Vec<Vec<f64>>,
}

impl Observer<'_> {
    /// The gains with every pole times `s`.
    pub(crate) fn scaled(&self, s: &Q) -> ScaledGains {
        let mut f = q_int(1);
        let exact: Vec<Q> = self
            .l
            .iter()
            .map(|li| {
                f = &f * s;
                li * &f
            })
            .collect();
        let values = exact.iter().map(crate::rational::to_f64).collect();
        let coeffs = crate::gains::derive(self.p, self.k, self.t_o, &exact).coefficients_f64();
        ScaledGains { values, coeffs }
    }

    /// The bandwidth the spec gives (`None` for poles or coefficients).
    fn bandwidth(&self) -> Option<&crate::spec::Num> {
        match self.gains {
            GainSource::Bandwidth(bw) => Some(bw),
            _ => None,
        }
    }

    /// The largest 3-digit pole scale `<= estimate` (a bandwidth when the spec gives one)
    /// for which `passes(s)` holds, phrased as the change to make; `None` when none does.
    fn largest_scale(&self, estimate: f64, passes: impl Fn(&Q) -> bool) -> Option<(f64, String)> {
        match self.bandwidth() {
            Some(bw) => {
                let b = last_passing(bw.value * estimate, |b| {
                    from_decimal_f64(b).is_some_and(|q| passes(&(q / &bw.exact)))
                })?;
                Some((
                    b / bw.value,
                    format!("observer.bandwidth = {b} (from {})", bw.value),
                ))
            }
            None => {
                let s = last_passing(estimate, |s| {
                    from_decimal_f64(s).is_some_and(|q| passes(&q))
                })?;
                Some((s, format!("every observer pole times s = {s}")))
            }
        }
    }
}

/// The largest `v` in `(0, hi)` seen to pass: `hi` halved until a value passes (at most 64
/// times), then 24 bisection steps in `log v` between it and the failing value above (a
/// relative width below `1e-7`); `None` when no halving passes. `passes` is taken to be
/// monotone (true below a threshold), which holds for the frozen radius in `dt` and in the
/// pole scale of every design tried; the value is re-decided after rounding anyway.
fn boundary_below(hi: f64, passes: impl Fn(f64) -> bool) -> Option<f64> {
    let (mut lo, mut top) = (hi / 2.0, hi);
    let mut halvings = 1;
    while !passes(lo) {
        if halvings == 64 {
            return None;
        }
        top = lo;
        lo /= 2.0;
        halvings += 1;
    }
    for _ in 0..24 {
        let mid = (lo * top).sqrt();
        if passes(mid) {
            lo = mid;
        } else {
            top = mid;
        }
    }
    Some(lo)
}

impl Target<'_> {
    /// Whether every root of `poly` scaled by `s` clears the bound with time constant `t`:
    /// the roots of `s poly` clear `-f e/((1+e) t)` exactly when those of `poly` clear
    /// `-f e/((1+e) t s)`.
    fn clears(&self, t: &Q, s: &Q) -> bool {
        let bound = Bound::EFactor(q_int(self.factor as i64) / (t * s));
        roots_left_of(self.poly, &bound) == Decision::Left
    }

    /// The hint of a failing bound check: the pole scale (or bandwidth) and the time constant
    /// that clear it, each verified exactly.
    pub(crate) fn hint(&self) -> Option<String> {
        let one = q_int(1);
        if self.max_real >= 0.0 || self.max_real.is_nan() {
            return Some(format!(
                "the {} polynomial has a root with Re >= 0: no scale or {}.T clears the bound; place every pole left of the imaginary axis first",
                self.table, self.table
            ));
        }
        let beta = self.factor as f64 * E_RATIO / self.t;
        let scale = beta / -self.max_real;
        let poles = match self.gains {
            GainSource::Bandwidth(bw) => first_passing(bw.value * scale, |b| {
                self.clears(self.t_exact, &(b / &bw.exact))
            })
            .map(|b| format!("{}.bandwidth = {b} (from {})", self.table, bw.value)),
            _ => first_passing(scale, |s| self.clears(self.t_exact, s)).map(|s| {
                format!(
                    "multiply every {} pole by s >= {s} (each coefficient of s^j of the degree-n polynomial by s^(n-j))",
                    self.table
                )
            }),
        };
        let t_min = self.factor as f64 * E_RATIO / -self.max_real;
        let t = first_passing(t_min, |t| self.clears(t, &one))
            .map(|t| format!("{}.T >= {t} s (from {})", self.table, self.t));
        match (poles, t) {
            (Some(a), Some(b)) => Some(format!("{a}, or {b}; each clears the bound exactly")),
            (Some(a), None) | (None, Some(a)) => Some(format!("{a} clears the bound exactly")),
            (None, None) => None,
        }
    }
}

/// `e/(1+e)`.
const E_RATIO: f64 = std::f64::consts::E / (1.0 + std::f64::consts::E);

/// The hint of a failing theta bound: the smallest 3-digit `theta` above the certified
/// `bound` (the check is `theta > bound`).
pub(crate) fn theta_hint(bound: f64) -> Option<String> {
    let b = bound.max(f64::MIN_POSITIVE);
    let theta = first_passing(b, |q| crate::rational::to_f64(q) > bound)?;
    Some(format!(
        "controller.theta = {theta} (the smallest 3-digit value above the bound {bound:.6e})"
    ))
}

/// The noise gain of a design: `(G, N)` with `G` the change of the normalised control `v`
/// one sample after a unit step of the measurement `y` (the law's direct path plus the
/// observer's first update, with the saturated gains `g = L`, `rho_c = 0`, inside the boundary
/// layer `K = k2 + theta/phi`, `K = k2` for `phi = 0`, limits inactive; docs/TUNING.md), and
/// `N = G dt^p / p!`, the fraction of that step which this reaction moves `y` by within one
/// sample (`p` integrators from rest). `G / |b0|` is the same gain in plant input units.
///
/// ```
/// use ftofc_design_core::{design, hint::noise_gain, parse_spec, EXAMPLE1_SPEC};
/// let r = design(&parse_spec(EXAMPLE1_SPEC, "e.toml")?)?;
/// // p = 2, L = (9, 26, 24), a_1 = 1, k2 = 2, dt = 1e-4:
/// // G = K a_1 + (K + a_1) dt L_2 + dt L_3 = 2 + 3 * 26e-4 + 24e-4.
/// let (g, n) = noise_gain(&r);
/// assert!((g - (2.0 + 3.0 * 26e-4 + 24e-4)).abs() < 1e-12);
/// assert!((n - g * 1e-8 / 2.0).abs() < 1e-20);
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn noise_gain(r: &DesignReport) -> (f64, f64) {
    let (p, dt, c) = (r.p, r.dt, &r.controller);
    let l = &r.observer.l;
    let k = if c.phi > 0.0 {
        c.k2 + c.theta / c.phi
    } else {
        c.k2
    };
    // dv/dy and dv/dxih_j (j = 1..=p+1) of section 5's law.
    let mut dv = vec![0.0; p + 2];
    if p == 1 {
        dv[0] = -k;
    } else {
        let a = &c.a;
        dv[0] = -k * a[0];
        for j in 2..p {
            dv[j] = -k * a[j - 1] - a[j - 2];
        }
        dv[p] = -k - a[p - 2];
    }
    dv[p + 1] = -1.0;
    let g = dv[0] + (1..=p + 1).map(|j| dv[j] * dt * l[j - 1]).sum::<f64>();
    let fact: f64 = (1..=p).map(|i| i as f64).product();
    let g = g.abs();
    (g, g * dt.powi(p as i32) / fact)
}

/// The warning of a design whose noise figure `N` ([`noise_gain`]) exceeds
/// [`NOISE_GAIN_LIMIT`], with the figures; `None` below it.
pub fn noise_warning(r: &DesignReport) -> Option<String> {
    let (g, n) = noise_gain(r);
    (n > NOISE_GAIN_LIMIT).then(|| {
        format!(
            "noise gain: a unit step of y moves u_plant by {:.3e} one sample later (normalised v: {g:.3e}; L_{} = {:.3e}); N = G dt^p / p! = {n:.3} > {NOISE_GAIN_LIMIT}: measurement noise reaches the input almost unfiltered; lower observer.bandwidth or sample faster until N < {NOISE_GAIN_LIMIT} (docs/TUNING.md)",
            g / r.controller.b0.abs(),
            r.p + 1,
            r.observer.l[r.p],
        )
    })
}

#[cfg(test)]
#[path = "../tests/support/text.rs"]
mod text;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{design, parse_spec};

    fn spec_t(t_o: &str, observer: &str, controller: &str) -> String {
        format!(
            "name = \"h\"\np = 2\ndt = 1e-3\n[observer]\nT = {t_o}\n{observer}\n[controller]\nT = 1.0\n{controller}\nk2 = 1.0\ntheta = 1.0\nphi = 0.1\n"
        )
    }

    fn spec(observer: &str, controller: &str) -> String {
        spec_t("1.0", observer, controller)
    }

    fn check<'a>(r: &'a DesignReport, name: &str) -> &'a ftofc_document::Check {
        r.checks.iter().find(|c| c.name == name).unwrap()
    }

    use super::text::after;

    /// Remark 4 with all poles at -1 and T_o = 1 (k = 3): the exact bound is
    /// 3 e/(1+e) = 2.1932, so the bandwidth must exceed 2.1932 (hint 2.20) and T_o must exceed
    /// 2.1932 (hint 2.20 s); both hinted specs pass, and one digit less fails.
    #[test]
    fn remark4_hint_values_pass_and_are_the_smallest() {
        let r =
            design(&parse_spec(&spec("bandwidth = 1.0", "bandwidth = 5.0"), "h").unwrap()).unwrap();
        let c = check(&r, "Remark 4");
        assert!(!c.passed);
        let h = c.hint.as_deref().unwrap();
        assert_eq!(after(h, "observer.bandwidth = "), 2.2, "{h}");
        assert_eq!(after(h, "observer.T >= "), 2.2, "{h}");
        let ok = |o: &str, t: &str| {
            let r = design(&parse_spec(&spec_t(t, o, "bandwidth = 5.0"), "h").unwrap()).unwrap();
            check(&r, "Remark 4").passed
        };
        assert!(ok("bandwidth = 2.2", "1.0"));
        assert!(!ok("bandwidth = 2.19", "1.0"));
        assert!(ok("bandwidth = 1.0", "2.2"));
        assert!(!ok("bandwidth = 1.0", "2.19"));
    }

    /// Corollary 1 with surface poles at -0.1, T_c = 1: bound e/(1+e) = 0.7311; scale >= 7.32.
    #[test]
    fn corollary1_hint_scales_the_poles() {
        let r =
            design(&parse_spec(&spec("bandwidth = 10.0", "poles = [-0.1]"), "h").unwrap()).unwrap();
        let c = check(&r, "Corollary 1");
        assert!(!c.passed);
        let h = c.hint.as_deref().unwrap();
        assert_eq!(after(h, "pole by s >= "), 7.32, "{h}");
        assert_eq!(after(h, "controller.T >= "), 7.32, "{h}");
        let t = |s: &str| {
            let r = design(&parse_spec(&spec("bandwidth = 10.0", s), "h").unwrap()).unwrap();
            check(&r, "Corollary 1").passed
        };
        assert!(t("poles = [-0.732]"));
        assert!(!t("poles = [-0.731]"));
    }

    #[test]
    fn theta_hint_is_just_above_the_bound() {
        let h = theta_hint(20.934).unwrap();
        assert_eq!(after(&h, "theta = "), 21.0);
        assert_eq!(after(&theta_hint(21.0).unwrap(), "theta = "), 21.1);
    }

    /// Bandwidth 1000 at 1 kHz (the issue's case): L_3 = 1e9 and the warning fires;
    /// bandwidth 100 does not warn.
    #[test]
    fn noise_warning_at_bandwidth_1000_at_1khz() {
        let r = design(&parse_spec(&spec("bandwidth = 1000.0", "bandwidth = 5.0"), "h").unwrap())
            .unwrap();
        let (g, n) = noise_gain(&r);
        // K = k2 + theta/phi = 11, a_1 = 5: G = 55 + 16 * 1e-3 * 3e6 + 1e-3 * 1e9.
        assert!((g - (55.0 + 48_000.0 + 1e6)).abs() < 1e-6 * g, "{g}");
        assert!((n - g * 1e-6 / 2.0).abs() < 1e-12);
        assert!(noise_warning(&r).unwrap().contains("L_3 = 1.000e9"));
        let r = design(&parse_spec(&spec("bandwidth = 100.0", "bandwidth = 5.0"), "h").unwrap())
            .unwrap();
        assert!(noise_warning(&r).is_none());
    }

    /// docs/TUNING.md's worked example: K = 20 + 2/0.05 = 60, a_1 = 10, L = (300, 3e4, 1e6),
    /// dt = 1e-3: G = 600 + 70 * 30 + 1000 = 3700, N = 3700e-6 / 2 = 1.85e-3 (no warning).
    #[test]
    fn noise_figure_of_the_dc_motor_example() {
        let text = include_str!("../../../specs/examples/dc-motor.toml");
        let r = design(&parse_spec(text, "dc-motor.toml").unwrap()).unwrap();
        let (g, n) = noise_gain(&r);
        assert!((g - 3700.0).abs() < 1e-6, "{g}");
        assert!((n - 1.85e-3).abs() < 1e-12, "{n}");
        assert!(noise_warning(&r).is_none());
    }

    #[test]
    fn rounding_up_to_three_digits() {
        assert_eq!(up3(2.1932), (220, -2));
        assert_eq!(up3(2.2), (220, -2));
        assert_eq!(up3(1234.5), (124, 1));
        assert_eq!(decimal(124, 1), 1240.0);
    }
}
