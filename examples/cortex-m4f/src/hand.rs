//! The hand-written reference `step`: `Scalar` of `ftofc-runtime/benches/support/impls.rs`
//! (the comparison implementation of the criterion and callgrind benches) ported to `f32`
//! line for line (`f64` -> `f32`, `u64` counters kept), so that its Thumb-2 instruction count
//! can be set beside the generated one's.
// The port reads like the equations on purpose (indices as in docs/MATH.md sections 4-5).
#![allow(clippy::needless_range_loop)]

use ftofc_runtime::Design;

/// Hand-written scalar observer/controller in `f32`: fixed arrays and plain loops (the
/// compiler unrolls them). `N = p + 1`.
pub struct Hand<const N: usize> {
    xh: [f32; N],
    l: [f32; N],
    poly: [[f32; 10]; N],
    a: [f32; 8],
    dt: f32,
    k2: f32,
    theta: f32,
    inv_phi: f32,
    b0: f32,
    inv_b0: f32,
    u_min: f32,
    u_max: f32,
    inv_tc: f32,
    em1_o: f32,
    em1_c: f32,
    q_o: f32,
    c_o: f32,
    q_c: f32,
    c_c: f32,
    k: u64,
    n_o: u64,
    n_c: u64,
    u_last: f32,
}

impl<const N: usize> Hand<N> {
    /// The same design as the generated code (values rounded to `f32` like its `from_design`).
    pub fn new(d: &Design) -> Self {
        let mut poly = [[0.0; 10]; N];
        let mut l = [0.0; N];
        for i in 0..N {
            l[i] = d.l()[i] as f32;
            for (p, c) in poly[i].iter_mut().zip(d.gain_polynomial(i)) {
                *p = *c as f32;
            }
        }
        let mut a = [0.0; 8];
        for (x, c) in a.iter_mut().zip(d.a()) {
            *x = *c as f32;
        }
        Hand {
            xh: [0.0; N],
            l,
            poly,
            a,
            dt: d.dt() as f32,
            k2: d.k2() as f32,
            theta: d.theta() as f32,
            inv_phi: if d.phi() > 0.0 {
                (1.0 / d.phi()) as f32
            } else {
                0.0
            },
            b0: d.b0() as f32,
            inv_b0: (1.0 / d.b0()) as f32,
            u_min: d.u_min().map_or(f32::NEG_INFINITY, |v| v as f32),
            u_max: d.u_max().map_or(f32::INFINITY, |v| v as f32),
            inv_tc: (1.0 / d.t_c()) as f32,
            em1_o: d.growth_o() as f32,
            em1_c: d.growth_c() as f32,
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

    /// The estimates `[xih_1, ..., xih_{p+1}]`.
    pub fn estimates(&self) -> [f32; N] {
        self.xh
    }

    /// One sample: control `u_k` for `y_k`, then the observer's Euler step with that `u_k`.
    #[inline]
    pub fn step(&mut self, y: f32) -> f32 {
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
