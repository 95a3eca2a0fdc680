//! References the harness supplies to the controller: the tracked output `y_r(t)` and its
//! derivatives, so that no plant model carries tracking logic (issue 14).

/// A reference signal `y_r(t)` with known derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceSignal {
    /// `y_r = cos t` (Example 2).
    Cos,
}

impl ReferenceSignal {
    /// Writes `(y_r, y_r', ..., y_r^(n-1))` at `t` into `out` (`n = out.len()`).
    ///
    /// ```
    /// use ftofc_sim::ReferenceSignal;
    /// let mut r = [0.0; 3];
    /// ReferenceSignal::Cos.write(0.5, &mut r);
    /// assert_eq!(r, [0.5f64.cos(), -0.5f64.sin(), -0.5f64.cos()]);
    /// ```
    #[inline]
    pub fn write(self, t: f64, out: &mut [f64]) {
        match self {
            ReferenceSignal::Cos => {
                let (s, c) = (t.sin(), t.cos());
                for (i, o) in out.iter_mut().enumerate() {
                    *o = match i % 4 {
                        0 => c,
                        1 => -s,
                        2 => -c,
                        _ => s,
                    };
                }
            }
        }
    }
}
