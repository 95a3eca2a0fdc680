//! Comparison implementations of the same equations as the generated `step` (docs/MATH.md sections 4-5),
//! shared by the criterion bench and the callgrind example.
// The scalar version reads like the equations on purpose (indices as in docs/MATH.md sections 4-5).
#![allow(dead_code, missing_docs, clippy::needless_range_loop)]

use ftofc_runtime::{ftofc, Design, DesignParts};
use nalgebra::{DMatrix, DVector};

#[ftofc(p = 2)]
pub struct Gen2;

#[ftofc(p = 4)]
pub struct Gen4;

/// A plausible p = 2 / p = 4 design (gain values only matter for finiteness).
pub fn design(p: usize) -> Design {
    const L2: [f64; 3] = [9.0, 26.0, 24.0];
    const L4: [f64; 5] = [15.0, 85.0, 225.0, 274.0, 120.0];
    let rows: [&[f64]; 5] = [
        &[10.0, -0.5],
        &[30.0, 1.0, -0.5],
        &[40.0, 2.0, -1.0, 0.25],
        &[280.0, 3.0, -1.0, 0.5, 0.1],
        &[125.0, 1.0, 1.0, -0.5, 0.2, 0.1],
    ];
    let parts = if p == 2 {
        DesignParts {
            p,
            l: &L2,
            gain_polynomials: &rows[..3],
            a: &[1.0],
            ..DesignParts::EMPTY
        }
    } else {
        DesignParts {
            p,
            l: &L4,
            gain_polynomials: &rows[..5],
            a: &[1.0, 3.0, 3.0],
            ..DesignParts::EMPTY
        }
    };
    match Design::from_parts(parts) {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    }
}

/// [`design`]`(p)` with `dt_range = [0.5 dt, 2 dt]` (for the measured-period variants).
pub fn ranged(p: usize) -> Design {
    let d = design(p);
    let polys: Vec<&[f64]> = (0..=p).map(|i| d.gain_polynomial(i)).collect();
    Design::from_parts(DesignParts {
        p,
        dt: d.dt(),
        t_o: d.t_o(),
        t_c: d.t_c(),
        l: d.l(),
        gain_polynomials: &polys,
        a: d.a(),
        k2: d.k2(),
        theta: d.theta(),
        phi: d.phi(),
        dt_range: Some([0.5 * d.dt(), 2.0 * d.dt()]),
        ..DesignParts::EMPTY
    })
    .unwrap()
}

include!("hand.rs");
hand_written!(Scalar, f64);

/// Generic `nalgebra::DMatrix` version: the observer as `xh += dt (A xh + b u + g e)` with
/// heap-allocated matrices, gains from `DVector` polynomial evaluation, direct `exp`.
pub struct Dense {
    p: usize,
    a_shift: DMatrix<f64>,
    b: DVector<f64>,
    l: DVector<f64>,
    poly: Vec<DVector<f64>>,
    a: DVector<f64>,
    xh: DVector<f64>,
    d: Design,
    k: u64,
}

impl Dense {
    pub fn new(d: &Design) -> Self {
        let p = d.p();
        let n = p + 1;
        Dense {
            p,
            a_shift: DMatrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 }),
            b: DVector::from_fn(n, |i, _| if i + 1 == p { 1.0 } else { 0.0 }),
            l: DVector::from_column_slice(d.l()),
            poly: (0..n)
                .map(|i| DVector::from_column_slice(d.gain_polynomial(i)))
                .collect(),
            a: DVector::from_column_slice(d.a()),
            xh: DVector::zeros(n),
            d: *d,
            k: 0,
        }
    }

    pub fn step(&mut self, y: f64) -> f64 {
        let d = &self.d;
        let t = self.k as f64 * d.dt();
        let p = self.p;
        let g = if t < d.t_o() {
            let x = 2.0 / (1.0 + (t / d.t_o()).exp());
            DVector::from_iterator(
                p + 1,
                self.poly.iter().map(|c| {
                    let powers = DVector::from_fn(c.len(), |j, _| x.powi(j as i32));
                    c.dot(&powers)
                }),
            )
        } else {
            self.l.clone()
        };
        let rho = if t < d.t_c() {
            (1.0 - 1.0 / (1.0 + (t / d.t_c()).exp())) / d.t_c()
        } else {
            0.0
        };
        let xh = &self.xh;
        let s = if p == 1 {
            y
        } else {
            xh[p - 1] + self.a[0] * y + self.a.rows(1, p - 2).dot(&xh.rows(1, p - 2))
        };
        let sw = if d.phi() > 0.0 {
            (s / d.phi()).clamp(-1.0, 1.0)
        } else {
            s.signum() * f64::from(s != 0.0)
        };
        let v = -(rho + d.k2()) * s - self.a.dot(&xh.rows(1, p - 1)) - xh[p] - d.theta() * sw;
        let u = (v / d.b0()).clamp(d.u_min().unwrap_or(f64::MIN), d.u_max().unwrap_or(f64::MAX));
        let e = y - xh[0];
        let rate = &self.a_shift * xh + &self.b * (d.b0() * u) + g * e;
        self.xh = xh + rate * d.dt();
        self.k += 1;
        u
    }
}
