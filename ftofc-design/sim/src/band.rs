//! The measured discrete sliding band (docs/MATH.md section 12), accumulated one sample at a
//! time in the harness: the largest `|sigma|` and `|sigmah|` over the last 10 % of a run
//! ([`FINAL_WINDOW`](crate::summary::FINAL_WINDOW), the window of the summary's final error).
//!
//! - `sigma = xi_p + a_1 xi_1 + a_2 xi_2 + ... + a_{p-1} xi_{p-1}`, the true sliding variable of
//!   the plant's extended state (`p = 1`: `xi_1`);
//! - `sigmah = xih_p + a_1 y + a_2 xih_2 + ... + a_{p-1} xih_{p-1}`, the switching variable the
//!   generated law computes from the measurement and the estimates (docs/MATH.md section 5;
//!   `p = 1`: `y`).
//!
//! Both are in error coordinates: with a reference whose estimates are the plant's own, the
//! reference's derivatives are subtracted first, as the law does. Being accumulated per sample,
//! the band does not depend on what is recorded (`--every`).

use crate::MAX_ORDER;
use ftofc_design_core::DesignReport;

/// The measured bands of a run beside their bounds: what `simulate` prints as
/// `band of sigma: measured X (bound Y)` and `band of sigmah: measured X (bound Y)`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SlidingBand {
    /// `max |sigma|` over the last 10 % of the run (`None`: the run stopped before it).
    pub sigma: Option<f64>,
    /// `max |sigmah|` over the same window.
    pub sigmah: Option<f64>,
    /// The bound on `|sigma|` after the reaching phase (docs/MATH.md section 12); `None` where
    /// no bound is proven (a boundary layer `phi > 0`, `dt k2 >= 2`).
    pub sigma_bound: Option<f64>,
    /// The bound on `|sigmah|`, likewise.
    pub sigmah_bound: Option<f64>,
    /// True when the bounds rest on the certified sampled theta bound; false when they assume
    /// `|E|, |Ehat| <= theta` ([`ftofc_design_core::BandBounds::certified`]).
    pub certified: bool,
    /// The controller's boundary layer `phi` (0: the sign function).
    pub phi: f64,
}

/// The [`SlidingBand`] of a run of the design `report` whose harness measured `band`.
pub fn sliding_band(report: &DesignReport, band: Option<&Band>) -> SlidingBand {
    let bounds = ftofc_design_core::band_bounds(report);
    SlidingBand {
        sigma: band.map(|b| b.sigma),
        sigmah: band.map(|b| b.sigmah),
        sigma_bound: bounds.sigma,
        sigmah_bound: bounds.sigmah,
        certified: bounds.certified,
        phi: report.controller.phi,
    }
}

/// The sliding surface `s^{p-1} + a_{p-1} s^{p-2} + ... + a_1` of a design: its coefficients
/// `a_1, ..., a_{p-1}` (`Copy`, so a [`SimConfig`](crate::SimConfig) can carry it).
///
/// ```
/// use ftofc_sim::band::Surface;
/// let s = Surface::new(&[2.0, 3.0]).unwrap(); // p = 3
/// assert_eq!(s.p(), 3);
/// // sigma = v_3 + 2 v_1 + 3 v_2 with v_1 replaced by `first`
/// assert_eq!(s.sigma(10.0, &[1.0, 2.0, 4.0, 100.0], None), 4.0 + 20.0 + 6.0);
/// assert!(Surface::new(&[0.0; 9]).is_none()); // p = 10 > 8
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    a: [f64; MAX_ORDER],
    p: usize,
}

impl Surface {
    /// The surface of relative degree `p = a.len() + 1`; `None` when `p` exceeds the largest
    /// supported one.
    pub fn new(a: &[f64]) -> Option<Self> {
        let p = a.len() + 1;
        if p + 1 > MAX_ORDER {
            return None;
        }
        let mut c = [0.0; MAX_ORDER];
        c[..a.len()].copy_from_slice(a);
        Some(Self { a: c, p })
    }

    /// Relative degree `p`.
    pub fn p(&self) -> usize {
        self.p
    }

    /// `v_p + a_1 first + sum_{i=2}^{p-1} a_i v_i` (`p = 1`: `first`), summed in the generated
    /// law's order, of `v - shift` when `shift` is given (`first` is already shifted). With
    /// `first = v_1` this is `sigma` of `v = xi`; with `first = y`, `sigmah` of `v = xih`.
    #[inline]
    pub fn sigma(&self, first: f64, v: &[f64], shift: Option<&[f64]>) -> f64 {
        let at = |i: usize| match shift {
            Some(r) => v[i] - r[i],
            None => v[i],
        };
        let p = self.p;
        if p == 1 {
            return first;
        }
        let mut s = at(p - 1) + self.a[0] * first;
        for i in 1..p - 1 {
            s += self.a[i] * at(i);
        }
        s
    }
}

/// The measured band of a run ([`SimResult::band`](crate::SimResult)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// `max |sigma|` over the window (the true sliding variable).
    pub sigma: f64,
    /// `max |sigmah|` over the window (the switching variable).
    pub sigmah: f64,
    /// Samples in the window.
    pub samples: usize,
}

/// Accumulates the [`Band`] of the samples `k >= final_k` (the summary's final window).
#[derive(Clone, Debug)]
pub(crate) struct BandAccumulator {
    surface: Surface,
    final_k: usize,
    k: usize,
    sigma: f64,
    sigmah: f64,
}

impl BandAccumulator {
    /// For a run of `steps` nominal samples.
    pub(crate) fn new(surface: Surface, steps: usize) -> Self {
        Self {
            surface,
            final_k: crate::summary::final_start(steps),
            k: 0,
            sigma: 0.0,
            sigmah: 0.0,
        }
    }

    /// Adds one sample: the measurement `y` the law saw (error coordinates), the true extended
    /// state `xi` and the estimates `xh` (`p + 1` entries each), both less `shift` when given.
    #[inline]
    pub(crate) fn push(&mut self, y: f64, xi: &[f64], xh: &[f64], shift: Option<&[f64]>) {
        if self.k >= self.final_k {
            let s = &self.surface;
            let xi1 = match shift {
                Some(r) => xi[0] - r[0],
                None => xi[0],
            };
            // `max` ignores a NaN; a non-finite sample ends the run before it gets here.
            self.sigma = self.sigma.max(s.sigma(xi1, xi, shift).abs());
            self.sigmah = self.sigmah.max(s.sigma(y, xh, shift).abs());
        }
        self.k += 1;
    }

    /// The band so far; `None` before the window (a run stopped early).
    pub(crate) fn finish(&self) -> Option<Band> {
        let samples = self.k.saturating_sub(self.final_k);
        (samples > 0).then_some(Band {
            sigma: self.sigma,
            sigmah: self.sigmah,
            samples,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `p = 2`, `a_1 = 3`: over 10 samples the window is the last one; `sigma` is of `xi`,
    /// `sigmah` of `y` and `xih_2`, both after the shift.
    #[test]
    fn the_window_is_the_last_tenth_and_the_shift_applies() {
        let s = Surface::new(&[3.0]).unwrap();
        let mut b = BandAccumulator::new(s, 10);
        for k in 0..9 {
            b.push(100.0, &[100.0, 100.0, 0.0], &[0.0, 100.0, 0.0], None);
            assert!(b.finish().is_none(), "k = {k}");
        }
        let r = [1.0, 2.0, 0.0];
        b.push(0.5, &[2.0, 1.0, 9.0], &[7.0, 4.0, 9.0], Some(&r));
        let band = b.finish().unwrap();
        // sigma = (1 - 2) + 3 (2 - 1) = 2; sigmah = (4 - 2) + 3 * 0.5 = 3.5.
        assert_eq!((band.sigma, band.sigmah, band.samples), (2.0, 3.5, 1));
    }

    #[test]
    fn p1_is_the_first_value() {
        let s = Surface::new(&[]).unwrap();
        assert_eq!(s.sigma(-0.25, &[7.0, 8.0], None), -0.25);
    }
}
