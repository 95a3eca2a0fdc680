//! Performance indices of docs/MATH.md section 6: `J_x`, `J_u`, `J_e`, observer convergence time, peak `|u|`.

/// Summary of one run over the samples `t_k = k dt`, `k = 0..N-1`.
///
/// Integrals use the left rectangle rule `sum_k f(t_k) dt`; the `sum_*` fields are the plain
/// sums `sum_k f(t_k)` (the paper's printed magnitudes look like these), so `j = sum * dt`
/// (with jittered periods `h_k`, a `[sweep] dt_jitter` run: `j = sum_k f(t_k) h_k`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// `J_x = int x^T x dt` over the plant state.
    pub j_x: f64,
    /// `J_u = int u^2 dt` over the (normalised) control.
    pub j_u: f64,
    /// `J_e = int e^T e dt`, `e = (xi_1 - xih_1, ..., Delta - xih_{p+1})`.
    pub j_e: f64,
    /// `sum_k x_k^T x_k`.
    pub sum_x: f64,
    /// `sum_k u_k^2`.
    pub sum_u: f64,
    /// `sum_k e_k^T e_k`.
    pub sum_e: f64,
    /// `max_k |u_k|`.
    pub peak_u: f64,
    /// First sample time after which `|e_i| <= tol` for all `i` and all later samples, provided
    /// that held over at least the last 10 % of the run
    /// ([`FINAL_WINDOW`](crate::summary::FINAL_WINDOW)); `None` ("not reached") otherwise, so
    /// a noisy error that is inside the tolerance only at the last samples does not count.
    pub convergence_time: Option<f64>,
    /// Tolerance used for `convergence_time`.
    pub tol: f64,
    /// Number of samples `N`.
    pub samples: usize,
}

/// `v^T v`, summed left to right (`0 + v_1^2 + v_2^2 + ...`, the same bits as
/// `v.iter().map(|v| v * v).sum()`: squares are never `-0`).
#[inline]
pub(crate) fn sum_sq(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |acc, x| acc + x * x)
}

/// Default tolerance of the observer convergence time (docs/MATH.md section 6: 0.05).
pub const DEFAULT_TOL: f64 = 0.05;

/// Accumulates [`Metrics`] one sample at a time, without allocating.
///
/// ```
/// use ftofc_sim::MetricsAccumulator;
/// let mut m = MetricsAccumulator::new(0.5, 0.05);
/// m.push(0.0, &[1.0], 2.0, &[1.0]);
/// m.push(0.5, &[1.0], -3.0, &[0.0]);
/// let r = m.finish();
/// assert_eq!((r.j_x, r.sum_u, r.peak_u), (1.0, 13.0, 3.0));
/// assert_eq!(r.convergence_time, Some(0.5));
/// ```
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    dt: f64,
    tol: f64,
    sum_x: f64,
    sum_u: f64,
    sum_e: f64,
    peak_u: f64,
    samples: usize,
    /// Time of the first sample after the latest violating one (`Some(t0)` if none violated).
    settled_since: Option<f64>,
    last_violated: bool,
    /// With varying periods ([`Self::push_weighted`]): `sum_k f(t_k) h_k` of `x^T x`, `u^2`,
    /// `e^T e`, and the end of the run `t_{k+1}`.
    weighted: Option<([f64; 3], f64)>,
}

impl MetricsAccumulator {
    /// New accumulator for step `dt` (s) and convergence tolerance `tol`.
    pub fn new(dt: f64, tol: f64) -> Self {
        Self {
            dt,
            tol,
            sum_x: 0.0,
            sum_u: 0.0,
            sum_e: 0.0,
            peak_u: 0.0,
            samples: 0,
            settled_since: None,
            last_violated: true,
            weighted: None,
        }
    }

    /// Adds the sample at time `t` with state `x`, control `u` and estimation error `e`.
    #[inline]
    pub fn push(&mut self, t: f64, x: &[f64], u: f64, e: &[f64]) {
        let within = e.iter().fold(true, |ok, v| ok & self.within(*v));
        self.push_sums(t, sum_sq(x), u, sum_sq(e), within);
    }

    /// `|v| <= tol` (false for NaN): the per-entry test of the convergence time.
    #[inline]
    pub(crate) fn within(&self, v: f64) -> bool {
        v.abs() <= self.tol
    }

    /// [`MetricsAccumulator::push`] with `x^T x`, `e^T e` (as [`sum_sq`] sums them) and
    /// "every `|e_i| <= tol`" already computed, so the harness can fuse them into its own
    /// per-sample loops.
    #[inline]
    pub(crate) fn push_sums(&mut self, t: f64, xx: f64, u: f64, ee: f64, within: bool) {
        self.sum_x += xx;
        self.sum_u += u * u;
        self.sum_e += ee;
        self.peak_u = self.peak_u.max(u.abs());
        self.samples += 1;
        let violated = !within;
        if violated {
            self.settled_since = None;
        } else if self.last_violated {
            self.settled_since = Some(t);
        }
        self.last_violated = violated;
    }

    /// [`Self::push_sums`] for a sample of period `h` (jittered runs): the integrals become
    /// `sum_k f(t_k) h_k` and the run ends at `t + h` of the last sample.
    #[inline]
    pub(crate) fn push_weighted(&mut self, t: f64, h: f64, xx: f64, u: f64, ee: f64, within: bool) {
        self.push_sums(t, xx, u, ee, within);
        let (mut j, _) = self.weighted.unwrap_or(([0.0; 3], 0.0));
        j[0] += xx * h;
        j[1] += u * u * h;
        j[2] += ee * h;
        self.weighted = Some((j, t + h));
    }

    /// The indices so far.
    pub fn finish(&self) -> Metrics {
        let ([j_x, j_u, j_e], t_end) = self.weighted.unwrap_or((
            [
                self.sum_x * self.dt,
                self.sum_u * self.dt,
                self.sum_e * self.dt,
            ],
            self.samples as f64 * self.dt,
        ));
        Metrics {
            j_x,
            j_u,
            j_e,
            sum_x: self.sum_x,
            sum_u: self.sum_u,
            sum_e: self.sum_e,
            peak_u: self.peak_u,
            convergence_time: crate::summary::settled(self.settled_since, t_end),
            tol: self.tol,
            samples: self.samples,
        }
    }
}
