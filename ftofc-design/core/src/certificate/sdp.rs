//! Linear matrix inequalities as Clarabel problems: what goes into the PSD cone and how it is
//! packed.
//!
//! A problem has scalar variables `x`, a linear objective `min c^T x`, LMI blocks
//! `F0 + sum_k x_k F_k >= 0` and scalar inequalities `g0 + g^T x >= 0`. Clarabel wants
//! `A x + s = b, s in K`, so each block contributes `b = svec(F0)`, `A[:, k] = -svec(F_k)`, with
//! `svec` the upper triangle column by column and off-diagonals scaled by `sqrt(2)`
//! (`PSDTriangleConeT`); the scaling keeps `<svec(X), svec(Y)> = trace(XY)`.

use super::dense::Mat;
use super::types::SolverOutcome;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, PSDTriangleConeT, SolverStatus,
    SupportedConeT,
};

/// Dense symmetric matrix.
pub(crate) type Dense = Mat<f64>;

/// One LMI block `F0 + sum_k x_k F_k >= 0` of order `dim`.
pub(crate) struct Block {
    pub dim: usize,
    pub f0: Dense,
    /// `(variable index, F_k)`; variables absent from the list have `F_k = 0`.
    pub terms: Vec<(usize, Dense)>,
}

/// A problem `min c^T x` subject to LMI blocks and scalar inequalities.
pub(crate) struct LmiProblem {
    pub nvar: usize,
    pub c: Vec<f64>,
    pub blocks: Vec<Block>,
    /// `(g0, [(k, g_k)])` meaning `g0 + sum g_k x_k >= 0`.
    pub scalars: Vec<(f64, Vec<(usize, f64)>)>,
}

/// What Clarabel returned.
pub(crate) struct SdpResult {
    pub status: SolverStatus,
    pub x: Vec<f64>,
    pub iterations: u32,
}

impl SdpResult {
    /// The report's account of this run.
    pub(crate) fn outcome(&self) -> SolverOutcome {
        SolverOutcome {
            status: format!("{:?}", self.status),
            iterations: self.iterations,
        }
    }

    /// `x` when Clarabel claims a solution (`Solved` or `AlmostSolved`) with finite entries.
    pub(crate) fn answer(&self) -> Option<&[f64]> {
        let claimed = matches!(
            self.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        );
        (claimed && self.x.iter().all(|x| x.is_finite())).then_some(&self.x[..])
    }
}

/// Whether `o` records a problem Clarabel proved primal infeasible (a certificate of
/// infeasibility, not a stall).
pub(crate) fn proven_infeasible(o: &SolverOutcome) -> bool {
    o.status == format!("{:?}", SolverStatus::PrimalInfeasible)
}

/// The report's solver entry when Clarabel was not run: `not run`, or `not run (why)`.
pub(crate) fn not_run(why: Option<&str>) -> SolverOutcome {
    SolverOutcome {
        status: match why {
            Some(why) => format!("not run ({why})"),
            None => "not run".into(),
        },
        iterations: 0,
    }
}

/// Packs the upper triangle of a symmetric `n x n` matrix, column by column, off-diagonals
/// times `sqrt(2)` (Clarabel's `PSDTriangleConeT` order).
pub(crate) fn svec(m: &Dense) -> Vec<f64> {
    let n = m.nrows();
    let s2 = std::f64::consts::SQRT_2;
    let mut v = Vec::with_capacity(n * (n + 1) / 2);
    for j in 0..n {
        for i in 0..=j {
            let x = 0.5 * (m[(i, j)] + m[(j, i)]);
            v.push(if i == j { x } else { s2 * x });
        }
    }
    v
}

/// Inverse of [`svec`]: a full symmetric matrix.
#[cfg(test)]
pub(crate) fn smat(v: &[f64], n: usize) -> Dense {
    let s2 = std::f64::consts::SQRT_2;
    let mut m = Mat::zeros(n, n);
    let mut k = 0;
    for j in 0..n {
        for i in 0..=j {
            let x = if i == j { v[k] } else { v[k] / s2 };
            m[(i, j)] = x;
            m[(j, i)] = x;
            k += 1;
        }
    }
    m
}

/// Solves the problem with Clarabel (quiet, default tolerances).
pub(crate) fn solve(prob: &LmiProblem) -> SdpResult {
    solve_with(prob, None, true)
}

/// Solves the problem with Clarabel (quiet); `tol` replaces the default `1e-8` of the gap and
/// feasibility tolerances (a looser one for problems whose answer is only a candidate for an
/// exact re-check); `refine: false` turns off Clarabel's iterative refinement of each KKT
/// solve (on by default). Without it the Newton directions are less accurate but the
/// termination tests are the same: the gap and residuals, and an infeasibility certificate's
/// residuals, are computed from the iterates themselves, not from the solves.
pub(crate) fn solve_with(prob: &LmiProblem, tol: Option<f64>, refine: bool) -> SdpResult {
    let nvar = prob.nvar;
    // Dense column lists, converted to CSC at the end (the problems are small).
    let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); nvar];
    let mut b = Vec::new();
    let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
    let mut row = 0;
    if !prob.scalars.is_empty() {
        for (g0, g) in &prob.scalars {
            b.push(*g0);
            for &(k, gk) in g {
                cols[k].push((row, -gk));
            }
            row += 1;
        }
        cones.push(NonnegativeConeT(prob.scalars.len()));
    }
    for blk in &prob.blocks {
        let b0 = svec(&blk.f0);
        let len = b0.len();
        b.extend_from_slice(&b0);
        for (k, fk) in &blk.terms {
            for (r, v) in svec(fk).into_iter().enumerate() {
                if v != 0.0 {
                    cols[*k].push((row + r, -v));
                }
            }
        }
        row += len;
        cones.push(PSDTriangleConeT(blk.dim));
    }
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for col in &mut cols {
        col.sort_by_key(|e| e.0);
        // merge duplicates (a variable may appear twice in one row through symmetry)
        let mut last: Option<usize> = None;
        for &(r, v) in col.iter() {
            if last == Some(r) {
                if let Some(z) = nzval.last_mut() {
                    *z += v;
                }
            } else {
                rowval.push(r);
                nzval.push(v);
                last = Some(r);
            }
        }
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(row, nvar, colptr, rowval, nzval);
    let p = CscMatrix::<f64>::zeros((nvar, nvar));
    let mut settings = DefaultSettings::<f64> {
        verbose: false,
        ..DefaultSettings::default()
    };
    if let Some(tol) = tol {
        settings.tol_gap_abs = tol;
        settings.tol_gap_rel = tol;
        settings.tol_feas = tol;
    }
    settings.iterative_refinement_enable = refine;
    match DefaultSolver::new(&p, &prob.c, &a, &b, &cones, settings) {
        Ok(mut solver) => {
            solver.solve();
            SdpResult {
                status: solver.solution.status,
                x: solver.solution.x.clone(),
                iterations: solver.solution.iterations,
            }
        }
        Err(_) => SdpResult {
            status: SolverStatus::NumericalError,
            x: vec![0.0; nvar],
            iterations: 0,
        },
    }
}

/// Index of the variable for entry `(i, j)`, `i <= j`, of a symmetric `n x n` matrix variable
/// stored first in `x` (upper triangle, column by column).
pub(crate) fn sym_index(i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    j * (j + 1) / 2 + i
}

/// Number of scalar variables of a symmetric `n x n` matrix variable.
pub(crate) fn sym_count(n: usize) -> usize {
    n * (n + 1) / 2
}

/// The basis matrix of variable `(i, j)`: `e_i e_j^T + e_j e_i^T` (`e_i e_i^T` on the diagonal).
pub(crate) fn sym_basis(i: usize, j: usize, n: usize) -> Dense {
    let mut m = Mat::zeros(n, n);
    m[(i, j)] = 1.0;
    m[(j, i)] = 1.0;
    m
}

/// The block `sum_k P_k F_k - t I >= 0` of a margin-maximising SDP (the `n x n` LMI of one
/// vertex or one end of a range, `t` the variable `margin`): `terms` the `(P variable, F_k)`
/// pairs, to which the margin's `-I` is appended.
pub(crate) fn margin_block(n: usize, mut terms: Vec<(usize, Dense)>, margin: usize) -> Block {
    terms.push((margin, super::dense::identity(n, -1.0)));
    Block {
        dim: n,
        f0: Mat::zeros(n, n),
        terms,
    }
}

/// The basis of the symmetric `n x n` matrix variable `P` (variable index, basis matrix) and
/// the two blocks `P - I >= 0` and `p_bound I - P >= 0` that every certificate SDP starts from.
pub(crate) fn bounded_p_blocks(n: usize, p_bound: f64) -> (Vec<(usize, Dense)>, Vec<Block>) {
    let basis: Vec<(usize, Dense)> = (0..n)
        .flat_map(|j| (0..=j).map(move |i| (i, j)))
        .map(|(i, j)| (sym_index(i, j), sym_basis(i, j, n)))
        .collect();
    let blocks = vec![
        Block {
            dim: n,
            f0: super::dense::identity(n, -1.0),
            terms: basis.clone(),
        },
        Block {
            dim: n,
            f0: super::dense::identity(n, p_bound),
            terms: basis
                .iter()
                .map(|(v, e)| (*v, Mat::from_fn(n, n, |i, j| -e[(i, j)])))
                .collect(),
        },
    ];
    (basis, blocks)
}

/// Reads the symmetric matrix variable back from `x`.
pub(crate) fn sym_value(x: &[f64], n: usize) -> Dense {
    let mut m = Mat::zeros(n, n);
    for j in 0..n {
        for i in 0..=j {
            let v = x[sym_index(i, j)];
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svec_round_trip_and_inner_product() {
        let x = faer::mat![[2.0, -1.0, 0.5], [-1.0, 3.0, 0.25], [0.5, 0.25, 1.0]];
        let y = faer::mat![[1.0, 0.3, -2.0], [0.3, 0.7, 1.5], [-2.0, 1.5, -0.4]];
        let (sx, sy) = (svec(&x), svec(&y));
        let tr: f64 = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| x[(i, j)] * y[(j, i)])
            .sum();
        let ip: f64 = sx.iter().zip(&sy).map(|(a, b)| a * b).sum();
        assert!((tr - ip).abs() < 1e-12);
        assert_eq!(smat(&sx, 3), x);
        // column-by-column upper triangle: (0,0), (0,1), (1,1), (0,2), ...
        assert_eq!(sx[0], 2.0);
        assert!((sx[1] + std::f64::consts::SQRT_2).abs() < 1e-15);
        assert_eq!(sx[2], 3.0);
    }

    /// min trace(C X) s.t. X >= 0, X_00 + X_11 = 1 (written as two inequalities) has the
    /// smallest eigenvalue of C as its value, attained at the eigenvector's projector.
    #[test]
    fn packing_on_a_problem_with_known_answer() {
        // C = [[2, 1], [1, 2]]: eigenvalues 1 and 3, minimizer X = v v^T, v = (1, -1)/sqrt 2.
        let n = 2;
        let nv = sym_count(n);
        let mut c = vec![0.0; nv];
        c[sym_index(0, 0)] = 2.0;
        c[sym_index(1, 1)] = 2.0;
        c[sym_index(0, 1)] = 2.0; // trace(C E_01) = 2 C_01
        let terms = (0..n)
            .flat_map(|j| (0..=j).map(move |i| (i, j)))
            .map(|(i, j)| (sym_index(i, j), sym_basis(i, j, n)))
            .collect();
        let prob = LmiProblem {
            nvar: nv,
            c,
            blocks: vec![Block {
                dim: n,
                f0: Mat::zeros(2, 2),
                terms,
            }],
            scalars: vec![
                (-1.0, vec![(sym_index(0, 0), 1.0), (sym_index(1, 1), 1.0)]),
                (1.0, vec![(sym_index(0, 0), -1.0), (sym_index(1, 1), -1.0)]),
            ],
        };
        let r = solve(&prob);
        assert_eq!(r.status, SolverStatus::Solved);
        let x = sym_value(&r.x, n);
        assert!((x[(0, 0)] - 0.5).abs() < 1e-6, "{x:?}");
        assert!((x[(0, 1)] + 0.5).abs() < 1e-6, "{x:?}");
        assert!((x[(1, 1)] - 0.5).abs() < 1e-6, "{x:?}");
    }
}
