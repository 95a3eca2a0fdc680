//! The sampled theta bound (docs/MATH.md section 12, "The sampled theta bound"): what the
//! sampled observer certificate's ISS ball implies for the terms that drive the Euler-sampled
//! sliding loop.
//!
//! With `V = e^T P e` contracting by `r^2 = 1 - 2 dt beta` per step at the certificate's `dt`,
//! the same `P` gives `r_h^2 = 1 - 2 h beta` at every period `h <= dt`, and
//! `e_{k+1} = A_d e_k + (Delta_{k+1} - Delta_k) b` with `|Delta_{k+1} - Delta_k| <= h s`
//! (`s = sigma_S + rate_bounds[p]`) gives
//! `||e_{k+1}||_P <= (1 - h beta) ||e_k||_P + h s sqrt(P_nn)` (`sqrt(1 - 2x) <= 1 - x`), so
//! `limsup ||e_k||_P <= R = s sqrt(P_nn) / beta` for any sequence of periods in `(0, dt]`, and
//! `|c^T e| <= sqrt(c^T P^{-1} c) ||e||_P`. Three functionals `c`: `E` (over the `rho_c`
//! range's two ends; convex in `rho`), `Ehat = c_hat(L)^T e` and `d = sigma - sigmah`. Every
//! quantity is formed in exact rationals from the reported `f64` data; each bound is the
//! smallest `f64` whose square is at least the exact value.

use super::exact::{rational, upper_f64, RatMat};
use super::theta::error_functional_in;
use super::types::SampledCertificate;
use crate::rational::{q_int, to_f64, Q};
use crate::spec::Profile;
use ftofc_document::SampledTheta;
use num_traits::{Signed, Zero};

/// What the sampled theta bound is computed from (the design's values).
pub(crate) struct SampledThetaInput<'a> {
    /// The observer's gain profile (the bound needs the saturated gains `L`).
    pub profile: Profile,
    /// Observer gains `L` (`p + 1`).
    pub l: &'a [f64],
    /// Surface coefficients `a` (`p - 1`).
    pub a: &'a [f64],
    /// Linear gain `k2`.
    pub k2: f64,
    /// The exact `sup rho_c` as an `f64` (rounded up inside).
    pub rho_max: f64,
    /// `sigma_S + rate_bounds[p]`, exactly (the spec's decimals); `None` without `sigma_S`.
    pub rate: Option<Q>,
    /// `T_o` (s).
    pub t_o: f64,
}

/// The three functionals, exactly: `c_E` at `rho = 0` and at `rho_up`, `c_hat(L)`, `c_d`.
struct Functionals {
    e: Vec<Vec<Q>>,
    ehat: Vec<Q>,
    d: Vec<Q>,
}

/// `c_E(rho) = (rho + k2) c_d + c_f` (docs/MATH.md section 5), `c_d` the coefficients of
/// `d = sigma - sigmah`, and `c_hat(g) = c_f - A^T c_d + (c_d^T g) e_1`, the functional of the
/// sampled switching variable's drive `Ehat` (section 12; `A` the shift matrix, so
/// `(A^T c)_j = c_{j-1}`). `None` for a non-finite input.
fn functionals(l: &[f64], a: &[f64], k2: f64, rho_up: f64) -> Option<Functionals> {
    let aq = a.iter().map(|&x| rational(x)).collect::<Option<Vec<_>>>()?;
    let lq = l.iter().map(|&x| rational(x)).collect::<Option<Vec<_>>>()?;
    let (zero, one) = (q_int(0), q_int(1));
    let at = |k: Q, rho: Q| error_functional_in(&aq, k, rho, zero.clone(), one.clone());
    let c_f = at(zero.clone(), zero.clone());
    let d: Vec<Q> = at(one.clone(), zero.clone())
        .iter()
        .zip(&c_f)
        .map(|(x, y)| x - y)
        .collect();
    let k2q = rational(k2)?;
    let e = vec![at(k2q.clone(), zero.clone()), at(k2q, rational(rho_up)?)];
    let dg: Q = d.iter().zip(&lq).map(|(x, y)| x * y).sum();
    let mut ehat = c_f.clone();
    for j in 1..ehat.len() {
        ehat[j] -= &d[j - 1];
    }
    ehat[0] += dg;
    Some(Functionals { e, ehat, d })
}

/// `c^T P^{-1} c` exactly by the elimination `P = L D L^T` (`None` unless every pivot is
/// positive, i.e. `P > 0`).
fn inverse_form(p: &RatMat, c: &[Q]) -> Option<Q> {
    let n = p.n;
    let mut w = p.a.clone();
    let mut y: Vec<Q> = c.to_vec();
    let mut out = Q::zero();
    for k in 0..n {
        let d = w[k * n + k].clone();
        if !d.is_positive() {
            return None;
        }
        for i in k + 1..n {
            let lik = &w[i * n + k] / &d;
            if lik.is_zero() {
                continue;
            }
            let yk = &lik * &y[k];
            y[i] -= yk;
            for j in k + 1..=i {
                // (k, j) = (j, k): the lower triangle, final at this step
                let t = &lik * &w[j * n + k];
                w[i * n + j] -= t;
            }
        }
        out += &y[k] * &y[k] / &d;
    }
    Some(out)
}

/// The smallest `f64` `v >= 0` with `v^2 >= q` (`q >= 0`), found upward from the nearest
/// square root, so the bound is rounded outward.
fn sqrt_up(q: &Q) -> f64 {
    if !q.is_positive() {
        return 0.0;
    }
    let mut v = to_f64(q).sqrt();
    while let Some(vq) = rational(v) {
        if &vq * &vq >= *q {
            // one step down may still be enough when the nearest root was above
            let down = step(v, false);
            match rational(down) {
                Some(dq) if down >= 0.0 && &dq * &dq >= *q => v = down,
                _ => return v,
            }
        } else {
            v = step(v, true);
        }
    }
    f64::INFINITY
}

/// The adjacent `f64` above (`up`) or below a finite `v >= 0` (`f64::next_up` is newer than
/// the crate's MSRV).
fn step(v: f64, up: bool) -> f64 {
    let bits = v.to_bits();
    match (up, bits) {
        (false, 0) => 0.0,
        (true, _) => f64::from_bits(bits + 1),
        (false, _) => f64::from_bits(bits - 1),
    }
}

/// The `P`, `r` of the phase that holds from `T_o` on: the saturated phase of a two-phase
/// certificate, else the common one.
fn phase(sc: &SampledCertificate) -> Option<(&[Vec<f64>], f64)> {
    match &sc.saturated {
        Some(s) => Some((&s.p, s.r)),
        None => Some((sc.p.as_deref()?, sc.r?)),
    }
}

/// The sampled theta bound of a sampled certificate `sc` (docs/MATH.md section 12), with its
/// per-unit-rate factors in the detail when `rate` is `None`.
pub(crate) fn sampled_theta(sc: &SampledCertificate, x: &SampledThetaInput<'_>) -> SampledTheta {
    let fail = |detail: String| SampledTheta {
        detail,
        ..SampledTheta::default()
    };
    if x.profile == Profile::Unbounded {
        return fail(
            "observer profile unbounded, the gains never settle at L (docs/MATH.md section 14)"
                .into(),
        );
    }
    if !sc.verified {
        return fail(
            "no verified sampled observer certificate: no ISS ball to bound the error with".into(),
        );
    }
    let Some((p, r)) = phase(sc) else {
        return fail("the sampled certificate has no P or r".into());
    };
    let n = x.l.len();
    let rho_up = upper_f64(x.rho_max).unwrap_or(x.rho_max);
    let pm = (p.len() == n && p.iter().all(|row| row.len() == n))
        .then(|| {
            p.iter()
                .flatten()
                .map(|&v| rational(v))
                .collect::<Option<Vec<_>>>()
        })
        .flatten()
        .map(|a| RatMat { n, a });
    let (Some(pm), Some(f), Some(rq), Some(dtq)) = (
        pm,
        functionals(x.l, x.a, x.k2, rho_up),
        rational(r),
        rational(sc.dt),
    ) else {
        return fail("P, r, dt, L, a or k2 not finite".into());
    };
    // R / s = sqrt(P_nn) / beta, beta = (1 - r^2) / (2 dt) > 0
    let beta = (q_int(1) - &rq * &rq) / (q_int(2) * dtq);
    if !beta.is_positive() {
        return fail("r >= 1: no contraction".into());
    }
    let ball = pm.at(n - 1, n - 1) / (&beta * &beta);
    let per = |c: &[Q]| inverse_form(&pm, c).map(|g| g * &ball);
    let (Some(e0), Some(e1), Some(eh), Some(ed)) =
        (per(&f.e[0]), per(&f.e[1]), per(&f.ehat), per(&f.d))
    else {
        return fail("P is not positive definite".into());
    };
    let e_sq = if e0 > e1 { e0 } else { e1 };
    let after = match x.profile {
        Profile::Fixed => 0.0,
        _ => x.t_o,
    };
    let phase_text = if sc.saturated.is_some() {
        "saturated phase P_sat, r_sat"
    } else {
        "common P, r"
    };
    let scaled = |sq: &Q, s: &Q| sqrt_up(&(sq * s * s));
    let (bound_e, bound_ehat, eta, detail) = match &x.rate {
        Some(s) => {
            let (be, bh, et) = (scaled(&e_sq, s), scaled(&eh, s), scaled(&ed, s));
            let detail = format!(
                "limsup |E_k| <= {be:.4e}, |Ehat_k| <= {bh:.4e}, |sigma_k - sigmah_k| <= {et:.4e} from t = {after} s ({phase_text} of the sampled certificate: ||e_k||_P -> s sqrt(P_nn) / beta, beta = (1 - r^2)/(2 dt) = {:.6e} /s, |Delta_(k+1) - Delta_k| <= h s, s = {:.6e}; exact, rounded up)",
                to_f64(&beta),
                to_f64(s)
            );
            (Some(be), Some(bh), Some(et), detail)
        }
        None => {
            let one = q_int(1);
            let detail = format!(
                "per unit of s = sigma_S + rate_bounds[p]: limsup |E_k| <= {:.4e} s, |Ehat_k| <= {:.4e} s, |sigma_k - sigmah_k| <= {:.4e} s from t = {after} s (observer.sigma_S not given; {phase_text} of the sampled certificate, exact)",
                scaled(&e_sq, &one),
                scaled(&eh, &one),
                scaled(&ed, &one)
            );
            (None, None, None, detail)
        }
    };
    SampledTheta {
        bound_e,
        bound_ehat,
        eta,
        after: Some(after),
        verified: true,
        detail,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rational::q_frac;

    /// p = 2 by hand: `c_d = e_2`, `c_E(rho) = (a_1 + rho + k2) e_2 + e_3`,
    /// `c_hat(L) = L_2 e_1 + a_1 e_2` (docs/MATH.md section 12).
    #[test]
    fn functionals_p2_by_hand() {
        let f = functionals(&[9.0, 26.0, 24.0], &[1.5], 2.0, 0.25).unwrap();
        let q = |v: f64| rational(v).unwrap();
        assert_eq!(f.d, vec![q(0.0), q(1.0), q(0.0)]);
        assert_eq!(f.e[0], vec![q(0.0), q(3.5), q(1.0)]);
        assert_eq!(f.e[1], vec![q(0.0), q(3.75), q(1.0)]);
        assert_eq!(f.ehat, vec![q(26.0), q(1.5), q(0.0)]);
        // p = 3, a = (a1, a2): c_d = a2 e_2 + e_3, c_hat = (L_3 + a2 L_2) e_1 + a1 e_2
        let f = functionals(&[1.0, 2.0, 3.0, 4.0], &[0.5, 0.25], 0.0, 0.0).unwrap();
        assert_eq!(f.d, vec![q(0.0), q(0.25), q(1.0), q(0.0)]);
        assert_eq!(f.ehat, vec![q(3.5), q(0.5), q(0.0), q(0.0)]);
        // p = 1: sigmah = y, Ehat = E = e_2, d = 0
        let f = functionals(&[3.0, 2.0], &[], 5.0, 0.0).unwrap();
        assert_eq!(f.d, vec![q(0.0), q(0.0)]);
        assert_eq!(f.ehat, vec![q(0.0), q(1.0)]);
        assert_eq!(f.e[0], f.ehat);
    }

    /// `c^T P^{-1} c` against the inverse by hand: `P = [[2, 1], [1, 2]]`,
    /// `P^{-1} = [[2, -1], [-1, 2]] / 3`, `c = (1, 1)`: `2/3`.
    #[test]
    fn inverse_form_by_hand() {
        let p = RatMat {
            n: 2,
            a: vec![q_int(2), q_int(1), q_int(1), q_int(2)],
        };
        assert_eq!(inverse_form(&p, &[q_int(1), q_int(1)]), Some(q_frac(2, 3)));
        assert_eq!(inverse_form(&p, &[q_int(1), q_int(-1)]), Some(q_int(2)));
        let bad = RatMat {
            n: 2,
            a: vec![q_int(1), q_int(2), q_int(2), q_int(1)],
        };
        assert_eq!(inverse_form(&bad, &[q_int(1), q_int(0)]), None);
    }

    #[test]
    fn sqrt_up_is_the_smallest_upper_root() {
        for q in [q_int(2), q_frac(1, 3), q_int(4), q_frac(10, 7)] {
            let v = sqrt_up(&q);
            let vq = rational(v).unwrap();
            assert!(&vq * &vq >= q);
            let d = rational(step(v, false)).unwrap();
            assert!(&d * &d < q);
        }
        assert_eq!(sqrt_up(&q_int(0)), 0.0);
    }
}
