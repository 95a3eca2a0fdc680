//! The a-priori round-off bound of the generated observer (docs/MATH.md section 12, "Round-off"):
//! from the sampled certificate (`P >= I`, `A_d^T P A_d <= r^2 P` on the whole schedule), how
//! far the `f32` or `f64` generated observer can drift from the same recursion in exact
//! arithmetic.
//!
//! The float state is the exact map of itself plus a per-step error `w_k` (the forward error of
//! the operation sequence the macro emits, the computed gains' error times the innovation, the
//! inputs' conversion), so the difference `d_k` obeys `d_{k+1} = A_d(t_k) d_k + w_k` and
//! `||d_k||_P <= ||d_0||_P + sup ||w||_P / (1 - r)`. `|w_{k,i}| <= omega_i S` with
//! `S = max_k max(|xih_k|_inf, |y_k|, |b0 u_k|)`, so `|d_k|_inf <= K S` with
//! `K = max_i sqrt((P^{-1})_ii) (u sqrt(P_11) + sqrt(omega^T |P| omega) / (1 - r))`.

use ftofc_document::{Roundoff, SampledCertificate};

/// Unit round-off of `f32` (round to nearest).
pub const U_F32: f64 = 1.0 / 16_777_216.0; // 2^-24
/// Unit round-off of `f64` (round to nearest).
pub const U_F64: f64 = f64::EPSILON / 2.0; // 2^-53

/// The factor applied to the bound computed in `f64` (covers the evaluation's own rounding,
/// relative error below `1e-13`, with a wide margin).
const SAFETY: f64 = 1.001;

/// Roundings of the schedule variable `x = 1/mu_1` (the compensated `mu` recursion and
/// `1/(q + 1/2)`): `|x_float - x| <= gamma_8 x` (docs/MATH.md section 12).
const X_ROUNDINGS: f64 = 8.0;

/// The largest rounding count of a `dt`-term of the update (`dt` stored, the product, the sums).
const TERM_ROUNDINGS: f64 = 5.0;

/// `gamma_m = m u / (1 - m u)`.
fn gamma(m: f64, u: f64) -> f64 {
    m * u / (1.0 - m * u)
}

/// `omega_i`, the bound on `|w_i|` (the per-step error of component `i`) for unit round-off
/// `u` and the run's magnitudes `mags = [|xih_1|, ..., |xih_n|, |y|, |b0 u|]` (maxima over the
/// run).
///
/// `coeffs[i]` ascending in `x` (degree `i + 1`), `l` the saturated gains, `h` the step,
/// `p = n - 1` the relative degree.
fn omega(coeffs: &[Vec<f64>], l: &[f64], h: f64, u: f64, mags: &[f64]) -> Vec<f64> {
    let n = l.len();
    let p = n - 1;
    let (my, mu) = (mags[n], mags[n + 1]);
    let ex = gamma(X_ROUNDINGS, u);
    // |e_float| <= (|y| (1 + u) + |xih_1|) (1 + u), |e_float - (y - xih_1)| <= gamma_1 (|y| + |e_float|)
    let e_mag = (my * (1.0 + u) + mags[0]) * (1.0 + u);
    let e_err = gamma(1.0, u) * (my + e_mag);
    let g5 = gamma(TERM_ROUNDINGS, u);
    (0..n)
        .map(|i| {
            let c = coeffs.get(i).map_or(&[][..], |c| &c[..]);
            let d = c.len().saturating_sub(1) as f64;
            // sum |c_j| (1 + ex)^j bounds sum |c_j| |x_float|^j (x <= 1)
            let (mut a, mut shift, mut g) = (0.0, 0.0, 0.0);
            for (j, cj) in c.iter().enumerate() {
                let grow = (1.0 + ex).powi(j as i32);
                a += cj.abs() * grow;
                shift += cj.abs() * (grow - 1.0);
                g += cj.abs();
            }
            // Horner with stored coefficients on x_float, plus x_float - x
            let err = (gamma(2.0 * d + 1.0, u) * a + shift).max(u * l[i].abs());
            let g = g.max(l[i].abs());
            let g_float = g + err;
            let carried = if i < p { mags[i + 1] } else { 0.0 };
            let (vb, vb_err) = if i + 1 == p {
                (mu * (1.0 + gamma(3.0, u)), mu * gamma(3.0, u))
            } else {
                (0.0, 0.0)
            };
            gamma(1.0, u) * mags[i]
                + h * (g5 * (carried + vb + g_float * e_mag) + vb_err + err * e_mag + g * e_err)
        })
        .collect()
}

/// `max_i sqrt((P^{-1})_ii)`: `|v|_inf <= max_i sqrt((P^{-1})_ii) ||v||_P` (the largest `v_i`
/// on the ellipsoid `v^T P v <= 1`). At most 1 since `P >= I`; 1 when the `f64` Cholesky
/// factorization fails. Computed with `L^{-1}` of `P = L L^T`, `(P^{-1})_ii = sum_k L^{-1}_{ki}^2`,
/// raised by `1e-6` relative for its own rounding.
fn inf_factor(p: &[Vec<f64>]) -> f64 {
    let n = p.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s = p[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return 1.0;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    // columns of L^{-1}: forward substitution L z = e_c
    let mut diag = vec![0.0; n];
    for (c, dc) in diag.iter_mut().enumerate() {
        let mut z = vec![0.0; n];
        for i in c..n {
            let rhs = if i == c { 1.0 } else { 0.0 };
            z[i] = (rhs - (c..i).map(|k| l[i][k] * z[k]).sum::<f64>()) / l[i][i];
        }
        // (P^{-1})_cc = sum_k (L^{-1})_{kc}^2 = |z|^2
        *dc = z.iter().map(|v| v * v).sum::<f64>();
    }
    let m = diag.iter().copied().fold(0.0, f64::max);
    (m.sqrt() * (1.0 + 1e-6)).min(1.0)
}

/// `sqrt(omega^T |P| omega)`: the `P`-norm bound of a per-step error in the box `|w_i| <= omega_i`.
fn box_norm(p: &[Vec<f64>], omega: &[f64]) -> f64 {
    let quad: f64 = p
        .iter()
        .zip(omega)
        .map(|(row, wi)| {
            wi * row
                .iter()
                .zip(omega)
                .map(|(a, wj)| a.abs() * wj)
                .sum::<f64>()
        })
        .sum();
    quad.sqrt()
}

/// The `P`-norm bound `u |y| sqrt(P_11) + sqrt(omega^T |P| omega) / (1 - r_h)` on the drift
/// (`my` the largest `|y|`: the start `reset_to(y_0)` rounds `y_0`).
fn p_norm_bound(p: &[Vec<f64>], one_minus_r: f64, omega: &[f64], u: f64, my: f64) -> f64 {
    let p11 = p.first().and_then(|r| r.first()).copied().unwrap_or(0.0);
    u * my * p11.abs().sqrt() + box_norm(p, omega) / one_minus_r
}

/// The bound on `|d|_inf` for unit round-off `u`:
/// `max_i sqrt((P^{-1})_ii) (u |y| sqrt(P_11) + sqrt(omega^T |P| omega) / (1 - r_h))`.
fn coefficient(p: &[Vec<f64>], one_minus_r: f64, omega: &[f64], u: f64, my: f64) -> f64 {
    SAFETY * inf_factor(p) * p_norm_bound(p, one_minus_r, omega, u, my)
}

/// [`coefficient`] for a two-phase certificate: `B_1` as there in the curve's `P`-norm; after
/// the switch `||d||_{P_sat} <= sqrt(kappa) B_1 + sqrt(omega^T |P_sat| omega) / (1 - r_sat,h)`
/// (`e^T P_sat e <= kappa e^T P e`); the larger component bound of the two phases.
fn coefficient_two_phase(
    (p, one_minus_r): (&[Vec<f64>], f64),
    (ps, one_minus_rs, kappa): (&[Vec<f64>], f64, f64),
    omega: &[f64],
    u: f64,
    my: f64,
) -> f64 {
    let b1 = p_norm_bound(p, one_minus_r, omega, u, my);
    let b2 = kappa.sqrt() * b1 + box_norm(ps, omega) / one_minus_rs;
    SAFETY * (inf_factor(p) * b1).max(inf_factor(ps) * b2)
}

/// `1 - r_h` at the step `h` (at most the certificate's `dt`): the same `P` certifies the decay
/// rate `beta = (1 - r^2) / (2 dt)` at every shorter step, so `r_h = sqrt(1 - 2 h beta)`
/// (docs/MATH.md section 12). `None` when the certificate is not verified or `h` is outside
/// `(0, dt]`.
fn contraction(sc: &SampledCertificate, h: f64) -> Option<(&[Vec<f64>], f64)> {
    let (p, r) = (sc.p.as_ref()?, sc.r?);
    if !(sc.verified && h > 0.0 && h <= sc.dt && r < 1.0) {
        return None;
    }
    Some((p, one_minus_r_at(r, sc.dt, h)))
}

/// `1 - r_h` for a factor `r` certified at `dt` (see [`contraction`]).
fn one_minus_r_at(r: f64, dt: f64, h: f64) -> f64 {
    if h == dt {
        1.0 - r
    } else {
        let beta = (1.0 - r * r) / (2.0 * dt);
        1.0 - (1.0 - 2.0 * h * beta).sqrt()
    }
}

/// The bound on `max_k |xih_float,k - xih_exact,k|_inf` of the generated observer stepping at
/// `h` with unit round-off `u` (`2^-24` for `f32`, `2^-53` for `f64`), for a run whose
/// magnitudes are `mags = [max |xih_1|, ..., max |xih_{p+1}|, max |y|, max |b0 u|]`, from a
/// verified sampled certificate for the gain polynomials `coeffs` (ascending in `x`) and the
/// saturated gains `l`. `None` when the certificate is not verified, `h` is outside `(0, dt]`
/// or `mags` has not `p + 3` entries. Homogeneous in `mags`: with every entry `S` it is
/// `K S` of [`roundoff_bound`].
pub fn drift_bound(
    sc: &SampledCertificate,
    coeffs: &[Vec<f64>],
    l: &[f64],
    h: f64,
    u: f64,
    mags: &[f64],
) -> Option<f64> {
    let (p, one_minus_r) = contraction(sc, h)?;
    let n = l.len();
    if n == 0 || mags.len() != n + 2 || p.len() != n {
        return None;
    }
    let w = omega(coeffs, l, h, u, mags);
    let k = match &sc.saturated {
        None => coefficient(p, one_minus_r, &w, u, mags[n]),
        Some(sat) => {
            if sat.p.len() != n || sat.r.is_nan() || sat.r >= 1.0 {
                return None;
            }
            let sat_phase = (&sat.p[..], one_minus_r_at(sat.r, sc.dt, h), sat.jump);
            coefficient_two_phase((p, one_minus_r), sat_phase, &w, u, mags[n])
        }
    };
    Some(k).filter(|k| k.is_finite())
}

/// The round-off coefficients `K` (`f32` and `f64`) of the generated observer stepping at `h`
/// (the design `dt`): `|xih_float - xih_exact|_inf <= K S` for a run with every `|xih_i|`,
/// `|y|` and `|b0 u|` at most `S` ([`drift_bound`] with every magnitude 1); `None` as there.
///
/// ```
/// use ftofc_design_core::roundoff_bound;
/// use ftofc_document::SampledCertificate;
/// // p = 1: identity P, r = 0.9 at dt = 0.01
/// let sc = SampledCertificate {
///     p: Some(vec![vec![1.0, 0.0], vec![0.0, 1.0]]),
///     r: Some(0.9),
///     dt: 0.01,
///     verified: true,
///     ..SampledCertificate::default()
/// };
/// let b = roundoff_bound(&sc, &[vec![3.0, 1.0], vec![2.0, 0.5, 0.1]], &[3.0, 2.0], 0.01).unwrap();
/// assert!(b.single > b.double && b.single < 1e-4);
/// ```
pub fn roundoff_bound(
    sc: &SampledCertificate,
    coeffs: &[Vec<f64>],
    l: &[f64],
    h: f64,
) -> Option<Roundoff> {
    let ones = vec![1.0; l.len() + 2];
    let single = drift_bound(sc, coeffs, l, h, U_F32, &ones)?;
    let double = drift_bound(sc, coeffs, l, h, U_F64, &ones)?;
    let one_minus_r = contraction(sc, h)?.1;
    let phases = sc.saturated.as_ref().map_or(String::new(), |s| {
        format!(
            " on the gain curve, then 1 - r_sat = {:.3e} after the switch (kappa = {:.3e})",
            one_minus_r_at(s.r, sc.dt, h),
            s.jump
        )
    });
    // K >= 1 allows a drift as large as the states themselves: say so (the f32 bound is the
    // larger one, its unit round-off being 2^29 times f64's)
    let warning = if double >= 1.0 {
        "; K >= 1 for f32 and f64: no useful round-off guarantee in either type (the bound does not exclude a drift as large as the states)"
    } else if single >= 1.0 {
        "; K >= 1 for f32: no useful guarantee in f32 (the bound does not exclude a drift as large as the states: measure it with simulate --float f32, or generate with float = f64)"
    } else {
        ""
    };
    Some(Roundoff {
        single,
        double,
        detail: format!(
            "|xih_float - xih_exact|_inf <= K S when every |xih_i|, |y|, |b0 u| of the run is <= S: K = {single:.3e} (f32), {double:.3e} (f64), at dt = {h:e} with 1 - r = {one_minus_r:.3e}{phases}; a derived a-priori bound (forward error of the generated update and gain schedule as an input to the certified contraction, computed in f64 times {SAFETY}), not an exact re-check{warning}"
        ),
    })
}

/// `sc` with its [`roundoff_bound`] at the design step `h` filled in (`None` when it has none).
pub(crate) fn with_roundoff(
    mut sc: SampledCertificate,
    coeffs: &[Vec<f64>],
    l: &[f64],
    h: f64,
) -> SampledCertificate {
    sc.roundoff = roundoff_bound(&sc, coeffs, l, h);
    sc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// p = 1 by hand: n = 2, gains c_1 = (3, 1) (degree 1), c_2 = (2, 0.5, 0.1) (degree 2),
    /// L = (3, 2), P = diag(2, 1), r = 0.9, dt = h = 0.01, magnitudes |xih| <= (2, 3),
    /// |y| <= 1.5, |b0 u| <= 4.
    #[test]
    fn p1_by_hand() {
        let u = U_F32;
        let g = |m: f64| m * u / (1.0 - m * u);
        let ex = g(8.0);
        let (m1, m2, my, mu) = (2.0, 3.0, 1.5, 4.0);
        let e_mag = (my * (1.0 + u) + m1) * (1.0 + u);
        let e_err = g(1.0) * (my + e_mag);
        let h = 0.01;
        // component 1 (i = 0 = p - 1): carries xih_2 and b0 u; |c| = 3 + 1 = 4 (>= |L_1| = 3)
        let err1 = g(3.0) * (3.0 + 1.0 * (1.0 + ex)) + 1.0 * ex;
        let w1 = g(1.0) * m1
            + h * (g(5.0) * (m2 + mu * (1.0 + g(3.0)) + (4.0 + err1) * e_mag)
                + mu * g(3.0)
                + err1 * e_mag
                + 4.0 * e_err);
        // component 2 (i = p): gain term only; |c| = 2.6 (>= |L_2| = 2)
        let a2 = 2.0 + 0.5 * (1.0 + ex) + 0.1 * (1.0 + ex) * (1.0 + ex);
        let err2 = g(5.0) * a2 + 0.5 * ex + 0.1 * ((1.0 + ex) * (1.0 + ex) - 1.0);
        let w2 = g(1.0) * m2 + h * (g(5.0) * ((2.6 + err2) * e_mag) + err2 * e_mag + 2.6 * e_err);
        // max_i sqrt((P^-1)_ii) = 1 for diag(2, 1)
        let k = 1.001 * (u * my * 2f64.sqrt() + (2.0 * w1 * w1 + w2 * w2).sqrt() / 0.1);
        let sc = SampledCertificate {
            p: Some(vec![vec![2.0, 0.0], vec![0.0, 1.0]]),
            r: Some(0.9),
            dt: h,
            verified: true,
            ..SampledCertificate::default()
        };
        let c = [vec![3.0, 1.0], vec![2.0, 0.5, 0.1]];
        let l = [3.0, 2.0];
        let b = drift_bound(&sc, &c, &l, h, u, &[m1, m2, my, mu]).unwrap();
        assert!((b - k).abs() <= 1e-12 * k, "{b} vs {k}");
        // rough magnitude: ~ u sqrt(2 * 2^2 + 3^2) / 0.1 from the stored states alone
        assert!(b > u * 17f64.sqrt() / 0.1 && b < 1e-4);
        // K: every magnitude 1; homogeneous
        let r = roundoff_bound(&sc, &c, &l, h).unwrap();
        let ones = drift_bound(&sc, &c, &l, h, u, &[1.0; 4]).unwrap();
        assert_eq!(r.single, ones);
        let twice = drift_bound(&sc, &c, &l, h, u, &[2.0; 4]).unwrap();
        assert!((twice - 2.0 * ones).abs() <= 1e-12 * ones);
        assert!(r.double < r.single * 1e-8);
        assert!(drift_bound(&sc, &c, &l, h, u, &[1.0; 3]).is_none());
    }

    /// A shorter step: `r_h = sqrt(1 - 2 h beta)`; absent when not verified or `h > dt`.
    #[test]
    fn shorter_step_and_absent() {
        let mut sc = SampledCertificate {
            p: Some(vec![vec![1.0]]),
            r: Some(0.8),
            dt: 0.1,
            verified: true,
            ..SampledCertificate::default()
        };
        let c = [vec![1.0, 0.0]];
        let at = |sc: &SampledCertificate, h| roundoff_bound(sc, &c, &[1.0], h).map(|b| b.single);
        // beta = (1 - 0.64) / 0.2 = 1.8; at h = 0.05: r_h = sqrt(1 - 0.18)
        let rh = (1.0f64 - 0.18).sqrt();
        let w = omega(&c, &[1.0], 0.05, U_F32, &[1.0; 3])[0];
        let want = 1.001 * (U_F32 + w / (1.0 - rh));
        assert!((at(&sc, 0.05).unwrap() - want).abs() <= 1e-12 * want);
        assert!(at(&sc, 0.2).is_none());
        sc.verified = false;
        assert!(at(&sc, 0.1).is_none());
    }

    /// Two phases by hand (n = 1): `P = 1`, `r = 0.8`; `P_sat = 4`, `r_sat = 0.5`, `kappa = 9`:
    /// `B_1 = u + w / 0.2`, `B_2 = 3 B_1 + 2 w / 0.5`, bound `1.001 max(B_1, B_2 / 2)` (the
    /// component factor of `P_sat = 4` is `1/2`, raised by `1e-6`).
    #[test]
    fn two_phases_by_hand() {
        let sc = SampledCertificate {
            p: Some(vec![vec![1.0]]),
            r: Some(0.8),
            dt: 0.1,
            verified: true,
            saturated: Some(ftofc_document::SaturatedPhase {
                p: vec![vec![4.0]],
                r: 0.5,
                jump: 9.0,
            }),
            ..SampledCertificate::default()
        };
        let c = [vec![1.0, 0.0]];
        let w = omega(&c, &[1.0], 0.1, U_F32, &[1.0; 3])[0];
        let b1 = U_F32 + w / 0.2;
        let b2 = 3.0 * b1 + 2.0 * w / 0.5;
        let want = 1.001 * b1.max(0.5 * (1.0 + 1e-6) * b2);
        let got = roundoff_bound(&sc, &c, &[1.0], 0.1).unwrap().single;
        assert!((got - want).abs() <= 1e-12 * want, "{got} {want}");
    }

    /// `K = 1.001 (u + w / (1 - r))` for `n = 1`, `P = 1`: at `1 - r = w / 2` it is about 2 in
    /// `f32` (the detail says the bound is useless there) and far below 1 in `f64`.
    #[test]
    fn a_useless_f32_bound_is_named() {
        let c = [vec![1.0, 0.0]];
        let w = omega(&c, &[1.0], 0.1, U_F32, &[1.0; 3])[0];
        let at = |r| {
            let sc = SampledCertificate {
                p: Some(vec![vec![1.0]]),
                r: Some(r),
                dt: 0.1,
                verified: true,
                ..SampledCertificate::default()
            };
            roundoff_bound(&sc, &c, &[1.0], 0.1).unwrap()
        };
        let tight = at(1.0 - 0.5 * w);
        assert!(
            tight.single > 1.9 && tight.double < 1e-6,
            "{}",
            tight.single
        );
        assert!(tight.detail.contains("K >= 1 for f32: no useful guarantee"));
        let loose = at(0.8);
        assert!(loose.single < 1e-4 && !loose.detail.contains("K >= 1"));
    }

    /// `max_i sqrt((P^{-1})_ii)` against inverses by hand.
    #[test]
    fn inf_factor_by_hand() {
        let close = |a: f64, b: f64| (a - b).abs() <= 2e-6 * b;
        assert!(close(inf_factor(&[vec![4.0, 0.0], vec![0.0, 9.0]]), 0.5));
        // [[2, 1], [1, 2]]^{-1} = [[2, -1], [-1, 2]] / 3
        assert!(close(
            inf_factor(&[vec![2.0, 1.0], vec![1.0, 2.0]]),
            (2.0f64 / 3.0).sqrt()
        ));
        assert_eq!(inf_factor(&[vec![1.0, 2.0], vec![2.0, 1.0]]), 1.0); // not positive definite
    }
}
