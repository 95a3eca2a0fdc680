//! Named pass/fail checks and the exact "all roots left of a bound" decision they share.
//!
//! Each stability decision is made exactly (Routh-Hurwitz on rationals; irrational bounds such as
//! `e/(1+e)` enter as rigorous rational enclosures) and cross-checked against floating-point
//! eigenvalues with a multiplicity-aware tolerance; a disagreement fails the check.

use crate::eig::{cross_check, max_real, Eigenvalue};
use crate::poly::Poly;
use crate::rational::{Enclosure, Q};
use crate::routh::routh_hurwitz;
use serde::Serialize;

/// One named check with its one-line detail.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Stable name, e.g. `"Remark 4"`.
    pub name: String,
    /// Outcome.
    pub passed: bool,
    /// One line: the numbers behind the outcome.
    pub detail: String,
}

impl Check {
    /// Builds a check.
    pub fn new(name: &str, passed: bool, detail: impl Into<String>) -> Check {
        Check { name: name.to_string(), passed, detail: detail.into() }
    }
}

/// Exact decision whether every root of a polynomial lies left of `-beta`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decision {
    /// Proven: all roots left of `-beta`.
    Left,
    /// Proven: some root on or right of `-beta`.
    NotLeft,
    /// `beta` is irrational and a root sits inside the enclosure's width (below 1e-30).
    Undecided,
}

/// Decides exactly whether all roots of `poly` are left of `-beta` for `beta` in `[lo, hi]`
/// (`lo == hi` for a rational bound).
pub fn roots_left_of(poly: &Poly, beta: &Enclosure) -> Decision {
    if routh_hurwitz(&poly.shift(&beta.hi)).hurwitz {
        Decision::Left
    } else if beta.lo == beta.hi || !routh_hurwitz(&poly.shift(&beta.lo)).hurwitz {
        Decision::NotLeft
    } else {
        Decision::Undecided
    }
}

/// A rational bound as a degenerate enclosure.
pub fn point(q: &Q) -> Enclosure {
    Enclosure { lo: q.clone(), hi: q.clone() }
}

/// Exact decision plus floating cross-check for "eigenvalues left of `-beta`".
#[derive(Clone, Debug, PartialEq)]
pub struct BoundCheck {
    /// The exact decision.
    pub decision: Decision,
    /// True when the floating eigenvalues agree (within the multiplicity tolerance).
    pub agrees: bool,
    /// `max Re(lambda)` in floating point.
    pub max_real: f64,
    /// Cross-check tolerance.
    pub tolerance: f64,
}

impl BoundCheck {
    /// Passed: proven left and not contradicted by the eigenvalues.
    pub fn passed(&self) -> bool {
        self.decision == Decision::Left && self.agrees
    }

    /// Appends the exact/float agreement to a detail line.
    pub fn annotate(&self, detail: String) -> String {
        let mut d = detail;
        if self.decision == Decision::Undecided {
            d.push_str("; exact test undecided within 1e-30 of the bound (counted as a failure)");
        }
        if !self.agrees {
            d.push_str(&format!(
                "; ERROR: exact Routh-Hurwitz and floating eigenvalues disagree (tolerance {:.1e})",
                self.tolerance
            ));
        }
        d
    }
}

/// Runs [`roots_left_of`] and cross-checks it against eigenvalues `ev` of a matrix with
/// characteristic polynomial `poly` (largest root multiplicity `mult`).
pub fn bound_check(poly: &Poly, beta: &Enclosure, ev: &[Eigenvalue], mult: usize) -> BoundCheck {
    let decision = roots_left_of(poly, beta);
    let cc = cross_check(decision == Decision::Left, ev, beta.to_f64(), mult);
    let agrees = decision == Decision::Undecided || cc.agrees;
    BoundCheck { decision, agrees, max_real: max_real(ev), tolerance: cc.tolerance }
}
