//! Control laws that act on ESO estimates; shared by every ESO baseline.

use crate::error::{non_negative, positive, SimError};
use crate::plants::MAX_STATES;

/// Binomial coefficient `C(n, k)` as `f64` (exact for the small `n` used here).
///
/// ```
/// assert_eq!(ftofc_sim::baseline::binomial(4, 2), 6.0);
/// ```
pub fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// `sgn` with `sgn(0) = 0`, or `sat(v / phi)` when the boundary layer `phi > 0`.
#[inline]
pub(crate) fn switch(v: f64, phi: f64) -> f64 {
    if phi > 0.0 {
        (v / phi).clamp(-1.0, 1.0)
    } else if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// docs/MATH.md section 5 output-feedback law with constant gains (`rho_c = 0`):
///
/// `sigmah = xih_p + a_1 y + sum_{i=2}^{p-1} a_i xih_i` (`p = 1`: `sigmah = y`),
/// `u = -k2 sigmah - sum_{i=1}^{p-1} a_i xih_{i+1} - xih_{p+1} - theta sw(sigmah)`,
/// `sw = sgn`, or `sat(./phi)` for a boundary layer `phi > 0`.
///
/// ```
/// use ftofc_sim::baseline::SlidingLaw;
/// let law = SlidingLaw::new(vec![1.0], 2.0, 25.0, 0.0).unwrap();
/// // p = 2, y = 1, xih = (0, 1, 0.5): sigmah = 1 + 1 = 2, u = -4 - 1 - 0.5 - 25
/// assert_eq!(law.control(1.0, &[0.0, 1.0, 0.5]), -30.5);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingLaw {
    a: Vec<f64>,
    /// `k2 >= 0`.
    pub k2: f64,
    /// Switching gain `theta >= 0`.
    pub theta: f64,
    /// Boundary layer `phi >= 0` (0 = pure `sgn`).
    pub phi: f64,
}

impl SlidingLaw {
    /// `a = (a_1, ..., a_{p-1})` (so `p = a.len() + 1`, `<= 8`), `k2, theta, phi >= 0`.
    pub fn new(a: Vec<f64>, k2: f64, theta: f64, phi: f64) -> Result<Self, SimError> {
        if a.len() >= MAX_STATES {
            return Err(SimError::Length {
                field: "controller.a",
                expected: MAX_STATES - 1,
                got: a.len(),
            });
        }
        for &ai in &a {
            crate::error::finite("controller.a", ai)?;
        }
        Ok(Self {
            a,
            k2: non_negative("controller.k2", k2)?,
            theta: non_negative("controller.theta", theta)?,
            phi: non_negative("controller.phi", phi)?,
        })
    }

    /// Sliding-surface coefficients `a_1..a_{p-1}`.
    pub fn a(&self) -> &[f64] {
        &self.a
    }

    /// Relative degree `p = a.len() + 1`.
    pub fn relative_degree(&self) -> usize {
        self.a.len() + 1
    }

    /// Estimated sliding variable `sigmah` from `y` and `xih` (length `>= p`).
    #[inline]
    pub fn sigma_hat(&self, y: f64, xh: &[f64]) -> f64 {
        let p = self.relative_degree();
        if p == 1 {
            return y;
        }
        let mut s = xh[p - 1] + self.a[0] * y;
        for i in 2..p {
            s += self.a[i - 1] * xh[i - 1];
        }
        s
    }

    /// Control `u` from measurement `y` and estimates `xih` (length `p + 1`).
    #[inline]
    pub fn control(&self, y: f64, xh: &[f64]) -> f64 {
        let p = self.relative_degree();
        let s = self.sigma_hat(y, xh);
        let mut u = -self.k2 * s - xh[p] - self.theta * switch(s, self.phi);
        for (ai, xi) in self.a.iter().zip(&xh[1..p]) {
            u -= ai * xi;
        }
        u
    }
}

/// Gao's ADRC state-feedback on estimates: `u = -sum_{i=1}^{p} k_i xih_i - xih_{p+1}`
/// (reference 0 in error coordinates; `p = 2`: `u = -kp xih_1 - kd xih_2 - xih_3`).
///
/// ```
/// use ftofc_sim::baseline::PdLaw;
/// let pd = PdLaw::bandwidth(2, 3.0).unwrap();
/// assert_eq!(pd.gains(), &[9.0, 6.0]); // kp = wc^2, kd = 2 wc
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PdLaw {
    k: Vec<f64>,
}

impl PdLaw {
    /// Gains from explicit `k_1..k_p` (finite).
    pub fn new(k: Vec<f64>) -> Result<Self, SimError> {
        if k.is_empty() || k.len() > MAX_STATES {
            return Err(SimError::Length {
                field: "controller.k",
                expected: 2,
                got: k.len(),
            });
        }
        for &v in &k {
            crate::error::finite("controller.k", v)?;
        }
        Ok(Self { k })
    }

    /// Gains placing all closed-loop poles at `-wc`: `k_i = binom(p, i-1) wc^{p-i+1}`.
    pub fn bandwidth(p: usize, wc: f64) -> Result<Self, SimError> {
        if !(1..=MAX_STATES).contains(&p) {
            return Err(SimError::Invalid {
                field: "p",
                value: p as f64,
                rule: "must be an integer in 1..=8",
            });
        }
        let wc = positive("controller.wc", wc)?;
        Self::new(
            (1..=p)
                .map(|i| binomial(p, i - 1) * wc.powi((p - i + 1) as i32))
                .collect(),
        )
    }

    /// `k_1..k_p`.
    pub fn gains(&self) -> &[f64] {
        &self.k
    }

    /// Control from estimates `xih` (length `p + 1`).
    #[inline]
    pub fn control(&self, xh: &[f64]) -> f64 {
        let p = self.k.len();
        -self.k.iter().zip(xh).map(|(k, x)| k * x).sum::<f64>() - xh[p]
    }
}

/// The control laws an [`EsoController`](super::EsoController) can use.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlLaw {
    /// docs/MATH.md section 5 law, constant gains.
    Sliding(SlidingLaw),
    /// ADRC PD law.
    Pd(PdLaw),
}

impl ControlLaw {
    /// Relative degree the law is built for.
    pub fn relative_degree(&self) -> usize {
        match self {
            ControlLaw::Sliding(l) => l.relative_degree(),
            ControlLaw::Pd(l) => l.gains().len(),
        }
    }

    /// Control from `y` and estimates `xih` (length `p + 1`).
    #[inline]
    pub fn control(&self, y: f64, xh: &[f64]) -> f64 {
        match self {
            ControlLaw::Sliding(l) => l.control(y, xh),
            ControlLaw::Pd(l) => l.control(xh),
        }
    }
}
