// The hand-written reference `step` (docs/MATH.md sections 4-5): one definition, instantiated
// in `f64` by the criterion and callgrind benches (`impls.rs`, type `Scalar`) and in `f32` by
// the Cortex-M4F firmware example (`examples/cortex-m4f/src/hand.rs`, type `Hand`), which
// `include!`s this file: `hand_written!(Name, float)`. It reads like the equations on purpose
// (indices as in docs/MATH.md), hence `needless_range_loop` allowed where it is used.

/// Defines `pub struct $name<const N: usize>`, the hand-written scalar observer/controller in
/// the float type `$f` (`N = p + 1`), with `new(&Design)`, `estimates()` and `step(y)`.
macro_rules! hand_written {
    ($name:ident, $f:ident) => {
        /// Hand-written scalar observer/controller: fixed arrays and plain loops (the
        /// compiler unrolls them). `N = p + 1`.
        pub struct $name<const N: usize> {
            xh: [$f; N],
            l: [$f; N],
            poly: [[$f; 10]; N],
            a: [$f; 8],
            dt: $f,
            k2: $f,
            theta: $f,
            inv_phi: $f,
            b0: $f,
            inv_b0: $f,
            u_min: $f,
            u_max: $f,
            inv_tc: $f,
            em1_o: $f,
            em1_c: $f,
            q_o: $f,
            c_o: $f,
            q_c: $f,
            c_c: $f,
            k: u64,
            n_o: u64,
            n_c: u64,
            u_last: $f,
        }

        impl<const N: usize> $name<N> {
            /// The same design as the generated code (values converted like its `from_design`).
            #[allow(clippy::unnecessary_cast)] // a no-op in the `f64` instantiation
            pub fn new(d: &Design) -> Self {
                let mut poly = [[0.0; 10]; N];
                let mut l = [0.0; N];
                for i in 0..N {
                    l[i] = d.l()[i] as $f;
                    for (p, c) in poly[i].iter_mut().zip(d.gain_polynomial(i)) {
                        *p = *c as $f;
                    }
                }
                let mut a = [0.0; 8];
                for (x, c) in a.iter_mut().zip(d.a()) {
                    *x = *c as $f;
                }
                $name {
                    xh: [0.0; N],
                    l,
                    poly,
                    a,
                    dt: d.dt() as $f,
                    k2: d.k2() as $f,
                    theta: d.theta() as $f,
                    inv_phi: if d.phi() > 0.0 {
                        (1.0 / d.phi()) as $f
                    } else {
                        0.0
                    },
                    b0: d.b0() as $f,
                    inv_b0: (1.0 / d.b0()) as $f,
                    u_min: d.u_min().map_or($f::NEG_INFINITY, |v| v as $f),
                    u_max: d.u_max().map_or($f::INFINITY, |v| v as $f),
                    inv_tc: (1.0 / d.t_c()) as $f,
                    em1_o: d.growth_o() as $f,
                    em1_c: d.growth_c() as $f,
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
            pub fn estimates(&self) -> [$f; N] {
                self.xh
            }

            /// One sample: control `u_k` for `y_k`, then the observer's Euler step with that `u_k`.
            #[inline]
            pub fn step(&mut self, y: $f) -> $f {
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
    };
}
