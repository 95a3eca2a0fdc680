//! The gains a generated controller runs on, validated once so that `step` never has to check.

use crate::{DesignError, Profile};

/// Largest supported relative degree `p`.
pub const MAX_P: usize = 8;
/// Largest observer order `n = p + 1`.
pub const MAX_N: usize = MAX_P + 1;
/// Largest number of coefficients of one gain polynomial (`g_{p+1}` has `p + 2`).
pub const MAX_COEFFS: usize = MAX_P + 2;

/// A design as plain borrowed data, for building a [`Design`] without `std` or JSON.
///
/// Field names follow `docs/DESIGN-JSON.md`; times are in seconds.
///
/// ```
/// use ftofc_runtime::{Design, DesignParts};
/// // p = 1, L = (3, 2), T_o = 5, k = p + m + 1 = 2: g_1(x) = L_1 + (2 - x) k / T_o and
/// // g_2(x) = 3.36 - 0.8 x + 0.06 x^2, as `ftofc-design design` derives them.
/// const D: Design = match Design::from_parts(DesignParts {
///     l: &[3.0, 2.0],
///     gain_polynomials: &[&[3.8, -0.4], &[3.36, -0.8, 0.06]],
///     a: &[],
///     ..DesignParts::EMPTY
/// }) {
///     Ok(d) => d,
///     Err(_) => panic!("invalid design"), // evaluated at compile time: a build error, never a runtime panic
/// };
/// assert_eq!(D.p(), 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignParts<'a> {
    /// Relative degree `p`, `1..=8`.
    pub p: usize,
    /// Integer design parameter `m >= 0`, observer exponent `k = p + m + 1`.
    pub m: usize,
    /// Sample period `dt` in seconds, `0 < dt <= min(T_o, T_c)`.
    pub dt: f64,
    /// Observer settling-time parameter `T_o` in seconds.
    pub t_o: f64,
    /// Observer saturation weight `w_o > 0` (eq. 48).
    pub w_o: f64,
    /// Constant observer gains `L_1..L_{p+1}` (used for `t >= T_o`).
    pub l: &'a [f64],
    /// `gain_polynomials[i]` = coefficients `c_0..c_{i+1}` of `g_{i+1}(x)`, `x = 1/mu_1`.
    pub gain_polynomials: &'a [&'a [f64]],
    /// Controller settling-time parameter `T_c` in seconds.
    pub t_c: f64,
    /// Controller saturation weight `w_c > 0`.
    pub w_c: f64,
    /// Sliding-surface coefficients `a_1..a_{p-1}`.
    pub a: &'a [f64],
    /// Linear gain `k2 >= 0` (1/s).
    pub k2: f64,
    /// Switching gain `theta >= 0` (units of the control).
    pub theta: f64,
    /// Boundary layer `phi >= 0`; `0` means `sgn`, otherwise `sat(v / phi)`.
    pub phi: f64,
    /// Nominal input gain `b0 != 0`: the plant receives `u / b0`.
    pub b0: f64,
    /// Lower limit of the applied control, if any.
    pub u_min: Option<f64>,
    /// Upper limit of the applied control, if any.
    pub u_max: Option<f64>,
    /// Range `[dt_min, dt_max]` of the measured periods `step_with_period` accepts
    /// (`dt_min <= dt <= dt_max <= min(T_o, T_c)`); `None`: `dt` only.
    pub dt_range: Option<[f64; 2]>,
    /// Slew limit of the applied control in control units per second (`> 0`), if any.
    pub du_max: Option<f64>,
    /// Whether the design tool found every check passed.
    pub valid: bool,
    /// Gain profile of the observer (`observer.profile`).
    pub observer_profile: Profile,
    /// Gain profile of the controller (`controller.profile`).
    pub controller_profile: Profile,
}

impl DesignParts<'static> {
    /// Defaults to fill with struct-update syntax: `p` is taken from `l.len() - 1` when `p == 0`;
    /// Example 1 timing (`dt = 1e-4`, `T_o = T_c = 5`), `w = 1`, `k2 = 2`, `theta = 25`,
    /// `phi = 0`, `b0 = 1`, no limits, `valid = true`, empty arrays.
    pub const EMPTY: DesignParts<'static> = DesignParts {
        p: 0,
        m: 0,
        dt: 1e-4,
        t_o: 5.0,
        w_o: 1.0,
        l: &[],
        gain_polynomials: &[],
        t_c: 5.0,
        w_c: 1.0,
        a: &[],
        k2: 2.0,
        theta: 25.0,
        phi: 0.0,
        b0: 1.0,
        u_min: None,
        u_max: None,
        dt_range: None,
        du_max: None,
        valid: true,
        observer_profile: Profile::Saturated,
        controller_profile: Profile::Saturated,
    };
}

/// A validated design: everything the generated observer/controller needs, in fixed-size
/// storage (no allocation, usable without `std`).
///
/// Build it with [`Design::from_parts`] (`const`-evaluable) or, with feature `std`,
/// `Design::from_json` from the document `ftofc-design design --json` writes. Construction
/// enforces every rule the generated `step` relies on, so `step` never re-checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    p: usize,
    m: usize,
    dt: f64,
    t_o: f64,
    w_o: f64,
    l: [f64; MAX_N],
    poly: [[f64; MAX_COEFFS]; MAX_N],
    t_c: f64,
    w_c: f64,
    a: [f64; MAX_P - 1],
    k2: f64,
    theta: f64,
    phi: f64,
    b0: f64,
    u_min: Option<f64>,
    u_max: Option<f64>,
    dt_range: [f64; 2],
    du_max: Option<f64>,
    valid: bool,
    profile_o: Profile,
    profile_c: Profile,
    l_steady: [f64; MAX_N],
    em1_o: f64,
    em1_c: f64,
    n_o: u64,
    n_c: u64,
}

const fn finite_slice(
    field: &'static str,
    v: &[f64],
    expected: usize,
    index: Option<usize>,
) -> Result<(), DesignError> {
    if v.len() != expected {
        return Err(DesignError::Length {
            field,
            index,
            expected,
            found: v.len(),
        });
    }
    let mut i = 0;
    while i < v.len() {
        if !v[i].is_finite() {
            return Err(DesignError::NonFinite {
                field,
                index: match index {
                    Some(j) => Some(j),
                    None => Some(i),
                },
            });
        }
        i += 1;
    }
    Ok(())
}

const fn positive(field: &'static str, v: f64) -> Result<(), DesignError> {
    if !v.is_finite() {
        return Err(DesignError::NonFinite { field, index: None });
    }
    if v <= 0.0 {
        return Err(DesignError::Range {
            field,
            rule: "must be > 0",
            value: v,
        });
    }
    Ok(())
}

const fn non_negative(field: &'static str, v: f64) -> Result<(), DesignError> {
    if !v.is_finite() {
        return Err(DesignError::NonFinite { field, index: None });
    }
    if v < 0.0 {
        return Err(DesignError::Range {
            field,
            rule: "must be >= 0",
            value: v,
        });
    }
    Ok(())
}

macro_rules! tri {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(e) => return Err(e),
        }
    };
}

/// `e^x - 1` for `x >= 0`, accurate to a few ulp on `[0, 1]` (the domain used, `x = dt/T`),
/// also for tiny `x` where `exp(x) - 1` would cancel; each halving above 1 costs about a
/// factor 2 in relative error. `const` and `core`-only, because `f64::exp_m1` needs `std`.
#[inline]
pub(crate) const fn expm1(x: f64) -> f64 {
    let mut r = x;
    let mut halvings = 0;
    while r > 0.5 && halvings < 64 {
        r *= 0.5;
        halvings += 1;
    }
    // Taylor series nested as x (1 + x/2 (1 + x/3 (...))); 0.5^21 / 21! < 1e-26.
    let mut s = 1.0;
    let mut k = 21;
    while k >= 2 {
        s = 1.0 + r / (k as f64) * s;
        k -= 1;
    }
    let mut em = r * s;
    while halvings > 0 {
        // e^{2r} - 1 = (e^r - 1)(e^r + 1)
        em *= em + 2.0;
        halvings -= 1;
    }
    em
}

/// [`expm1`] with a short path for the small arguments of a measured period (`x <= 0.03`: the
/// Taylor polynomial to `x^7/7!`, truncation below `x^7/8! < 6e-16` relative), inlined into
/// the generated code so that the panic proof sees all of it.
#[inline]
pub(crate) fn expm1_small(x: f64) -> f64 {
    if x <= 0.03 {
        const C: [f64; 6] = [
            1.0 / 2.0,
            1.0 / 6.0,
            1.0 / 24.0,
            1.0 / 120.0,
            1.0 / 720.0,
            1.0 / 5040.0,
        ];
        let [c2, c3, c4, c5, c6, c7] = C;
        x * (1.0 + x * (c2 + x * (c3 + x * (c4 + x * (c5 + x * (c6 + x * c7))))))
    } else {
        expm1(x)
    }
}

/// Smallest sample index `k` with `k * dt >= t` (exactly as the floating-point product),
/// so that "`t_k < T`" is the integer test `k < steps(T, dt)`.
const fn steps(t: f64, dt: f64) -> u64 {
    let mut k = (t / dt) as u64; // saturating cast
    let mut guard = 0;
    while k > 0 && ((k - 1) as f64) * dt >= t && guard < 4 {
        k -= 1;
        guard += 1;
    }
    guard = 0;
    while (k as f64) * dt < t && k < u64::MAX && guard < 4 {
        k += 1;
        guard += 1;
    }
    k
}

/// Samples of the `mu` schedule for `profile` (none when fixed).
const fn schedule_steps(profile: Profile, t: f64, dt: f64) -> u64 {
    if profile.scheduled() {
        steps(profile.schedule_end(t), dt)
    } else {
        0
    }
}

impl Design {
    /// Validates `parts` and refuses a design whose `valid` is `false`.
    ///
    /// `const`, so a design embedded in firmware can be checked at compile time.
    ///
    /// # Errors
    /// [`DesignError`] naming the first bad field: `p` outside `1..=8`, wrong lengths of `L`
    /// (`p + 1`), `gain_polynomials` (`p + 1` arrays, entry `i` with `i + 2` coefficients) or
    /// `a` (`p - 1`), non-finite numbers, `dt`, `T_o`, `T_c`, `w_o`, `w_c` not `> 0`,
    /// `dt > min(T_o, T_c)`, negative `k2`, `theta`, `phi`, `b0 == 0`, `u_min >= u_max`,
    /// `valid == false`.
    ///
    /// ```
    /// use ftofc_runtime::{Design, DesignError, DesignParts};
    /// let e = Design::from_parts(DesignParts { l: &[1.0, 2.0], dt: -1.0, ..DesignParts::EMPTY });
    /// assert!(matches!(e, Err(DesignError::Range { field: "dt", .. })));
    /// ```
    pub const fn from_parts(parts: DesignParts<'_>) -> Result<Design, DesignError> {
        if !parts.valid {
            return Err(DesignError::Invalid);
        }
        Self::from_parts_allow_invalid(parts)
    }

    /// As [`Design::from_parts`], but accepts `valid == false` (every other rule still holds):
    /// the explicit opt-in for experiments with gains that fail the proofs.
    ///
    /// # Errors
    /// As [`Design::from_parts`], except [`DesignError::Invalid`].
    pub const fn from_parts_allow_invalid(parts: DesignParts<'_>) -> Result<Design, DesignError> {
        let p = if parts.p == 0 && !parts.l.is_empty() {
            parts.l.len() - 1
        } else {
            parts.p
        };
        if p < 1 || p > MAX_P {
            return Err(DesignError::Range {
                field: "p",
                rule: "must be in 1..=8",
                value: p as f64,
            });
        }
        let n = p + 1;
        tri!(positive("dt", parts.dt));
        tri!(positive("observer.T", parts.t_o));
        tri!(positive("observer.w", parts.w_o));
        tri!(positive("controller.T", parts.t_c));
        tri!(positive("controller.w", parts.w_c));
        if parts.dt > parts.t_o {
            return Err(DesignError::Range {
                field: "dt",
                rule: "must be <= observer.T",
                value: parts.dt,
            });
        }
        if parts.dt > parts.t_c {
            return Err(DesignError::Range {
                field: "dt",
                rule: "must be <= controller.T",
                value: parts.dt,
            });
        }
        tri!(finite_slice("observer.L", parts.l, n, None));
        if parts.gain_polynomials.len() != n {
            return Err(DesignError::Length {
                field: "observer.gain_polynomials",
                index: None,
                expected: n,
                found: parts.gain_polynomials.len(),
            });
        }
        let mut i = 0;
        while i < n {
            tri!(finite_slice(
                "observer.gain_polynomials",
                parts.gain_polynomials[i],
                i + 2,
                Some(i)
            ));
            i += 1;
        }
        tri!(finite_slice("controller.a", parts.a, p - 1, None));
        tri!(non_negative("controller.k2", parts.k2));
        tri!(non_negative("controller.theta", parts.theta));
        tri!(non_negative("controller.phi", parts.phi));
        if !parts.b0.is_finite() {
            return Err(DesignError::NonFinite {
                field: "controller.b0",
                index: None,
            });
        }
        if parts.b0 == 0.0 {
            return Err(DesignError::Range {
                field: "controller.b0",
                rule: "must be nonzero",
                value: parts.b0,
            });
        }
        if let Some(v) = parts.u_min {
            if !v.is_finite() {
                return Err(DesignError::NonFinite {
                    field: "controller.u_min",
                    index: None,
                });
            }
        }
        if let Some(v) = parts.u_max {
            if !v.is_finite() {
                return Err(DesignError::NonFinite {
                    field: "controller.u_max",
                    index: None,
                });
            }
        }
        if let (Some(lo), Some(hi)) = (parts.u_min, parts.u_max) {
            if lo >= hi {
                return Err(DesignError::Range {
                    field: "controller.u_min",
                    rule: "must be < controller.u_max",
                    value: lo,
                });
            }
        }
        let dt_range = tri!(crate::limits::dt_range(&parts));
        tri!(crate::limits::du_max(parts.du_max));
        let mut l = [0.0; MAX_N];
        let mut l_steady = [0.0; MAX_N];
        let mut poly = [[0.0; MAX_COEFFS]; MAX_N];
        let mut a = [0.0; MAX_P - 1];
        let mut i = 0;
        while i < n {
            l[i] = parts.l[i];
            l_steady[i] = match parts.observer_profile {
                Profile::Unbounded => parts.gain_polynomials[i][0],
                Profile::Saturated | Profile::Fixed => parts.l[i],
            };
            let mut j = 0;
            while j < i + 2 {
                poly[i][j] = parts.gain_polynomials[i][j];
                j += 1;
            }
            if i + 1 < p {
                a[i] = parts.a[i];
            }
            i += 1;
        }
        Ok(Design {
            p,
            m: parts.m,
            dt: parts.dt,
            t_o: parts.t_o,
            w_o: parts.w_o,
            l,
            poly,
            t_c: parts.t_c,
            w_c: parts.w_c,
            a,
            k2: parts.k2,
            theta: parts.theta,
            phi: parts.phi,
            b0: parts.b0,
            u_min: parts.u_min,
            u_max: parts.u_max,
            dt_range,
            du_max: parts.du_max,
            valid: parts.valid,
            profile_o: parts.observer_profile,
            profile_c: parts.controller_profile,
            l_steady,
            em1_o: expm1(parts.dt / parts.t_o),
            em1_c: expm1(parts.dt / parts.t_c),
            n_o: schedule_steps(parts.observer_profile, parts.t_o, parts.dt),
            n_c: schedule_steps(parts.controller_profile, parts.t_c, parts.dt),
        })
    }

    /// Relative degree `p`.
    pub const fn p(&self) -> usize {
        self.p
    }
    /// Design parameter `m` (observer exponent `k = p + m + 1`).
    pub const fn m(&self) -> usize {
        self.m
    }
    /// Sample period in seconds.
    pub const fn dt(&self) -> f64 {
        self.dt
    }
    /// Observer time parameter `T_o` in seconds.
    pub const fn t_o(&self) -> f64 {
        self.t_o
    }
    /// Observer saturation weight `w_o`.
    pub const fn w_o(&self) -> f64 {
        self.w_o
    }
    /// Controller time parameter `T_c` in seconds.
    pub const fn t_c(&self) -> f64 {
        self.t_c
    }
    /// Controller saturation weight `w_c`.
    pub const fn w_c(&self) -> f64 {
        self.w_c
    }
    /// Constant observer gains `L_1..L_{p+1}`.
    pub fn l(&self) -> &[f64] {
        self.l.get(..self.p + 1).unwrap_or(&[])
    }
    /// Coefficients `c_0..c_{i+1}` of `g_{i+1}(x)`, or an empty slice for `i > p`.
    pub fn gain_polynomial(&self, i: usize) -> &[f64] {
        match self.poly.get(i) {
            Some(c) if i <= self.p => c.get(..i + 2).unwrap_or(&[]),
            _ => &[],
        }
    }
    /// Sliding-surface coefficients `a_1..a_{p-1}`.
    pub fn a(&self) -> &[f64] {
        self.a.get(..self.p - 1).unwrap_or(&[])
    }
    /// Linear controller gain `k2` (1/s).
    pub const fn k2(&self) -> f64 {
        self.k2
    }
    /// Switching gain `theta`.
    pub const fn theta(&self) -> f64 {
        self.theta
    }
    /// Boundary layer `phi` (`0`: `sgn`).
    pub const fn phi(&self) -> f64 {
        self.phi
    }
    /// Nominal input gain `b0`.
    pub const fn b0(&self) -> f64 {
        self.b0
    }
    /// Lower output limit.
    pub const fn u_min(&self) -> Option<f64> {
        self.u_min
    }
    /// Upper output limit.
    pub const fn u_max(&self) -> Option<f64> {
        self.u_max
    }
    /// The measured periods accepted, `[dt_min, dt_max]` (`[dt, dt]` unless declared).
    pub const fn dt_range(&self) -> [f64; 2] {
        self.dt_range
    }
    /// Slew limit of the applied control (units per second), if any.
    pub const fn du_max(&self) -> Option<f64> {
        self.du_max
    }
    /// Whether the design tool reported every check passed.
    pub const fn valid(&self) -> bool {
        self.valid
    }
    /// `e^{dt/T_o} - 1`: the per-sample growth of `mu_1 - 1/2`.
    pub const fn growth_o(&self) -> f64 {
        self.em1_o
    }
    /// `e^{dt/T_c} - 1`: the per-sample growth of `mu_c - 1/2`.
    pub const fn growth_c(&self) -> f64 {
        self.em1_c
    }
    /// Number of samples before the observer gains saturate: sample `k` uses the
    /// polynomials iff `k * dt < T_o`, i.e. `k < observer_steps()`.
    pub const fn observer_steps(&self) -> u64 {
        self.n_o
    }
    /// Number of samples with `k * dt < T_c` (controller `rho_c > 0`).
    pub const fn controller_steps(&self) -> u64 {
        self.n_c
    }
    /// Gain profile of the observer.
    pub const fn observer_profile(&self) -> Profile {
        self.profile_o
    }
    /// Gain profile of the controller.
    pub const fn controller_profile(&self) -> Profile {
        self.profile_c
    }
    /// The time the observer's `mu_1` recursion ends ([`Profile`]): `T_o`, or `T_o ln 2^61`
    /// when unbounded.
    pub const fn observer_schedule_end(&self) -> f64 {
        self.profile_o.schedule_end(self.t_o)
    }
    /// The time the controller's `mu_c` recursion ends: `T_c`, or `T_c ln 2^61` when
    /// unbounded.
    pub const fn controller_schedule_end(&self) -> f64 {
        self.profile_c.schedule_end(self.t_c)
    }
    /// The observer gains after the schedule: `L`, or `g(0)` (each polynomial's constant
    /// coefficient) when unbounded.
    pub fn steady_gains(&self) -> &[f64] {
        self.l_steady.get(..self.p + 1).unwrap_or(&[])
    }
    /// `rho_c` after the schedule: 0, or `1/T_c` when unbounded.
    pub const fn steady_rate_c(&self) -> f64 {
        self.profile_c.steady_rate(self.t_c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expm1_matches_std() {
        // The domain used: x = dt / T in (0, 1] (validated by `from_parts`).
        for &x in &[
            0.0, 1e-300, 1e-12, 2e-5, 1e-3, 0.1, 0.49, 0.5, 0.51, 0.9, 1.0,
        ] {
            let (a, b) = (expm1(x), f64::exp_m1(x));
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b.abs(),
                "x = {x}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn expm1_small_matches_std() {
        for &x in &[0.0, 1e-9, 1e-4, 1e-3, 0.01, 0.0299, 0.03, 0.031, 0.2, 1.0] {
            let (a, b) = (expm1_small(x), f64::exp_m1(x));
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b.abs(),
                "x = {x}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn steps_is_exact_threshold() {
        for &(t, dt) in &[(5.0, 1e-4), (1.0, 0.1), (0.3, 0.1), (2.0, 1e-3), (1.0, 1.0)] {
            let k = steps(t, dt);
            assert!((k as f64) * dt >= t);
            assert!(k == 0 || ((k - 1) as f64) * dt < t);
        }
    }
}
