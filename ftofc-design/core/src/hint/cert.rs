//! Hints of the continuous certificates (Theorem 1 for the surface `C_a`, Remark 4 for the
//! observer `A_o`) and of a coefficient polynomial that is not Hurwitz. A certificate exists
//! only where its bound check clears, so the candidates start at the scale (or `T`) that
//! clears the bound and at most [`TRIES`] of them, each rounded up to 3 digits, are decided by
//! the certificate search and its exact re-check (default options); the first that verifies is
//! reported, otherwise the tried values are.

use super::{decimal, first_passing, up3, E_RATIO};
use crate::rational::{from_decimal_f64, to_f64, Q};
use crate::spec::GainSource;

/// The factors of the bound-clearing scale (and `T`) tried with the certificate.
const TRIES: [f64; 3] = [1.05, 1.5, 3.0];

/// A failing continuous certificate as a hint sees it.
pub(crate) struct CertTarget<'a> {
    /// `"observer"` or `"controller"`.
    pub table: &'a str,
    /// How the gains were given.
    pub gains: &'a GainSource,
    /// The exact coefficients (`L_1..L_k`, or `a_1..a_{p-1}`).
    pub exact: &'a [Q],
    /// The power of the pole scale each coefficient takes (`i` for `L_i`, `p - i` for `a_i`).
    pub powers: Vec<i32>,
    /// `max Re` of the roots.
    pub max_real: f64,
    /// `T` as given, and the bound's factor (`k` for `beta_o`, 1 for `rho_max`).
    pub t: f64,
    /// `k` or 1.
    pub factor: usize,
    /// Whether the certificate verifies for these coefficients and this `T`.
    pub certified: &'a dyn Fn(&[f64], f64) -> bool,
}

impl CertTarget<'_> {
    /// The coefficients with every root times `s` (exact, then rounded, as a fresh design).
    fn scaled(&self, s: &Q) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.exact.len());
        for (c, &k) in self.exact.iter().zip(&self.powers) {
            let mut v = c.clone();
            for _ in 0..k {
                v *= s;
            }
            out.push(to_f64(&v));
        }
        out
    }

    /// The first of the 3-digit candidates `estimate` times [`TRIES`] for which `ok` holds,
    /// or the tried values.
    fn first_verified(estimate: f64, ok: impl Fn(f64) -> bool) -> Result<f64, Vec<f64>> {
        let mut tried = Vec::new();
        for f in TRIES {
            let (m, e) = up3(estimate * f);
            let v = decimal(m, e);
            if ok(v) {
                return Ok(v);
            }
            tried.push(v);
        }
        Err(tried)
    }

    /// The hint: a pole scale (or bandwidth) and a `T` whose certificates verify.
    pub(crate) fn hint(&self) -> String {
        let table = self.table;
        if self.max_real >= 0.0 || self.max_real.is_nan() {
            return format!("the {table} polynomial has a root with Re >= 0: no scale or {table}.T has a certificate; place every pole left of the imaginary axis first");
        }
        let scale = self.factor as f64 * E_RATIO / self.t / -self.max_real;
        let at_scale = |s: Option<Q>| s.is_some_and(|s| (self.certified)(&self.scaled(&s), self.t));
        let poles = match self.gains {
            GainSource::Bandwidth(bw) => Self::first_verified(bw.value * scale, |b| {
                at_scale(from_decimal_f64(b).map(|q| q / &bw.exact))
            })
            .map(|b| format!("{table}.bandwidth = {b} (from {})", bw.value)),
            _ => Self::first_verified(scale, |s| at_scale(from_decimal_f64(s)))
                .map(|s| format!("every {table} pole times s = {s}")),
        };
        let values = self.scaled(&crate::rational::q_int(1));
        let t = Self::first_verified(self.t * scale, |t| (self.certified)(&values, t))
            .map(|t| format!("{table}.T = {t} s (from {})", self.t));
        let list = |v: Vec<f64>| {
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        };
        match (poles, t) {
            (Ok(a), Ok(b)) => format!("{a}, or {b}, has a verified certificate"),
            (Ok(a), Err(_)) | (Err(_), Ok(a)) => format!("{a} has a verified certificate"),
            (Err(a), Err(b)) => format!(
                "no certificate verified at the tried pole scales or bandwidths ({}) nor at {table}.T = {} s: change the {table} polynomial",
                list(a),
                list(b)
            ),
        }
    }
}

/// The hint of a coefficient polynomial (`L` or `a`) that is not Hurwitz: all `n` poles at
/// `-w` (`{table}.bandwidth = w`) with `w` the larger of `|c_n|^(1/n)` (the same constant
/// coefficient) and the bound the next check needs, rounded up to 3 digits past it.
pub(crate) fn hurwitz_hint(
    table: &str,
    constant: f64,
    n: usize,
    bound: f64,
    next: &str,
) -> Option<String> {
    let w0 = constant.abs().powf(1.0 / n as f64);
    let w = first_passing(w0.max(bound), |q| to_f64(q) > bound)?;
    Some(format!(
        "no pole scale fixes a right-half-plane root: {table}.bandwidth = {w} (all {n} poles at -{w}, instead of the coefficients) is Hurwitz and clears the {next} bound -{bound:.4}"
    ))
}
