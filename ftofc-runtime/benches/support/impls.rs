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

/// Hand-written scalar version: fixed arrays and plain loops (the compiler unrolls them).
pub struct Scalar<const N: usize> {
    xh: [f64; N],
    l: [f64; N],
    poly: [[f64; 10]; N],
    a: [f64; 8],
    dt: f64,
    k2: f64,
    theta: f64,
    inv_phi: f64,
    b0: f64,
    inv_b0: f64,
    u_min: f64,
    u_max: f64,
    inv_tc: f64,
    em1_o: f64,
    em1_c: f64,
    q_o: f64,
    c_o: f64,
    q_c: f64,
    c_c: f64,
    k: u64,
    n_o: u64,
    n_c: u64,
    u_last: f64,
}

impl<const N: usize> Scalar<N> {
    pub fn new(d: &Design) -> Self {
        let mut poly = [[0.0; 10]; N];
        let mut l = [0.0; N];
        for i in 0..N {
            l[i] = d.l()[i];
            poly[i][..i + 2].copy_from_slice(d.gain_polynomial(i));
        }
        let mut a = [0.0; 8];
        a[..N - 2].copy_from_slice(d.a());
        Scalar {
            xh: [0.0; N],
            l,
            poly,
            a,
            dt: d.dt(),
            k2: d.k2(),
            theta: d.theta(),
            inv_phi: if d.phi() > 0.0 { 1.0 / d.phi() } else { 0.0 },
            b0: d.b0(),
            inv_b0: 1.0 / d.b0(),
            u_min: d.u_min().unwrap_or(f64::NEG_INFINITY),
            u_max: d.u_max().unwrap_or(f64::INFINITY),
            inv_tc: 1.0 / d.t_c(),
            em1_o: d.growth_o(),
            em1_c: d.growth_c(),
            q_o: 0.5,
            c_o: 0.0,
            q_c: 0.5,
            c_c: 0.0,
            k: 0,
            n_o: d.observer_steps(),
            n_c: d.controller_steps(),
            u_last: 0.0,
        }
    }

    #[inline]
    pub fn step(&mut self, y: f64) -> f64 {
        let p = N - 1;
        if y.is_finite() {
            let xh = self.xh;
            let e = y - xh[0];
            let mut g = self.l;
            if self.k < self.n_o {
                let x = 1.0 / (self.q_o + 0.5);
                for i in 0..N {
                    let mut acc = 0.0;
                    for j in (0..i + 2).rev() {
                        acc = acc * x + self.poly[i][j];
                    }
                    g[i] = acc;
                }
            }
            let rho = if self.k < self.n_c {
                self.inv_tc * (1.0 - 0.5 / (self.q_c + 0.5))
            } else {
                0.0
            };
            let mut s = if p == 1 { y } else { xh[p - 1] + self.a[0] * y };
            for i in 2..p {
                s += self.a[i - 1] * xh[i - 1];
            }
            let sw = if self.inv_phi > 0.0 {
                (s * self.inv_phi).clamp(-1.0, 1.0)
            } else if s > 0.0 {
                1.0
            } else if s < 0.0 {
                -1.0
            } else {
                0.0
            };
            let mut v = -(rho + self.k2) * s;
            for i in 1..p {
                v -= self.a[i - 1] * xh[i];
            }
            v -= xh[p] + self.theta * sw;
            let u = (v * self.inv_b0).max(self.u_min).min(self.u_max);
            let mut next = xh;
            // 0 when u and every new estimate are finite, NaN otherwise (as the generated code).
            let mut bad = u * 0.0;
            for i in 0..N {
                let drift = if i + 1 < N { xh[i + 1] } else { 0.0 };
                let input = if i + 1 == p { self.b0 * u } else { 0.0 };
                next[i] = xh[i] + self.dt * (drift + input + g[i] * e);
                bad += next[i] * 0.0;
            }
            if bad == 0.0 {
                self.xh = next;
                self.u_last = u;
            }
        }
        if self.k < self.n_o {
            let inc = self.q_o * self.em1_o - self.c_o;
            let t = self.q_o + inc;
            self.c_o = (t - self.q_o) - inc;
            self.q_o = t;
        }
        if self.k < self.n_c {
            let inc = self.q_c * self.em1_c - self.c_c;
            let t = self.q_c + inc;
            self.c_c = (t - self.q_c) - inc;
            self.q_c = t;
        }
        self.k += 1;
        self.u_last
    }
}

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
