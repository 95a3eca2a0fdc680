//! Code generation: a struct with fixed-size state and an `impl` whose `step` is unrolled for
//! `p`, with no indexing (arrays are destructured), no `unwrap`, no allocation.

use crate::attr::FloatTy;
use crate::valid::{Embedded, Model};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

fn idents(prefix: &str, n: usize) -> Vec<Ident> {
    (1..=n).map(|i| format_ident!("{}{}", prefix, i)).collect()
}

/// A float literal that is exact for `v` (Rust's `{:?}` prints the shortest round-trip form).
/// A float literal equal to `v` (finite: the spec loader refused anything else).
fn lit(v: f64) -> TokenStream {
    let l = proc_macro2::Literal::f64_suffixed(v.abs());
    if v.is_sign_negative() {
        quote!(-#l)
    } else {
        quote!(#l)
    }
}

fn lits(v: &[f64]) -> TokenStream {
    let items = v.iter().map(|x| lit(*x));
    quote!(&[#(#items),*])
}

fn opt(v: Option<f64>) -> TokenStream {
    match v {
        Some(x) => {
            let l = lit(x);
            quote!(::core::option::Option::Some(#l))
        }
        None => quote!(::core::option::Option::None),
    }
}

fn embedded_design(e: &Embedded, p: usize) -> TokenStream {
    let (m, dt, t_o, w_o, t_c, w_c) = (
        e.m,
        lit(e.dt),
        lit(e.t_o),
        lit(e.w_o),
        lit(e.t_c),
        lit(e.w_c),
    );
    let (k2, theta, phi, b0) = (lit(e.k2), lit(e.theta), lit(e.phi), lit(e.b0));
    let l = lits(&e.l);
    let a = lits(&e.a);
    let polys = e.polys.iter().map(|c| lits(c));
    let (u_min, u_max) = (opt(e.u_min), opt(e.u_max));
    let track = &e.path;
    let doc = format!(
        "The design of `{}`, verified at compile time by the design library.",
        e.shown
    );
    quote! {
        #[doc = #doc]
        pub const DESIGN: ::ftofc_runtime::__private::Design = {
            // Rebuild when the spec changes.
            const _: &[u8] = ::core::include_bytes!(#track);
            match ::ftofc_runtime::__private::Design::from_parts(
                ::ftofc_runtime::__private::DesignParts {
                    p: #p, m: #m, dt: #dt, t_o: #t_o, w_o: #w_o, l: #l,
                    gain_polynomials: &[#(#polys),*],
                    t_c: #t_c, w_c: #w_c, a: #a, k2: #k2, theta: #theta, phi: #phi, b0: #b0,
                    u_min: #u_min, u_max: #u_max, valid: true,
                },
            ) {
                ::core::result::Result::Ok(d) => d,
                // Const evaluation: a build error, never a runtime panic.
                ::core::result::Result::Err(_) => ::core::panic!("embedded design refused"),
            }
        };
    }
}

/// Horner evaluation `c_0 + x (c_1 + x (... + x c_d))` of destructured coefficients.
fn horner(cs: &[Ident]) -> TokenStream {
    let mut it = cs.iter().rev();
    let mut acc = match it.next() {
        Some(c) => quote!(#c),
        None => quote!(0.0),
    };
    for c in it {
        acc = quote!(#c + x * (#acc));
    }
    acc
}

/// Emits the struct and its `impl`.
pub fn expand(model: &Model) -> TokenStream {
    let p = model.p;
    let n = p + 1;
    let f = match model.float {
        FloatTy::F32 => quote!(f32),
        FloatTy::F64 => quote!(f64),
    };
    let item = &model.item;
    let attrs = &item.attrs;
    let vis = &item.vis;
    let name = &item.ident;
    let pv = ::syn::Index::from(p);
    let private = quote!(::ftofc_runtime::__private);

    let xs = idents("x", n);
    // The law never reads xih_1 (it uses y instead).
    let law_xs = &xs[1..];
    let gs = idents("g", n);
    let ls = idents("l", n);
    let ns = idents("n", n);
    let as_ = idents("a", p - 1);
    let poly_fields: Vec<Ident> = (0..n).map(|i| format_ident!("__g{}", i + 1)).collect();
    let poly_lens: Vec<usize> = (0..n).map(|i| i + 2).collect();
    let poly_idx: Vec<usize> = (0..n).collect();

    // Gains during the transient: destructure each coefficient array, Horner in x = 1/mu_1.
    let gain_evals = (0..n).map(|i| {
        let cs: Vec<Ident> = (0..i + 2)
            .map(|j| format_ident!("c{}_{}", i + 1, j))
            .collect();
        let field = &poly_fields[i];
        let g = &gs[i];
        let h = horner(&cs);
        quote! {
            let [#(#cs),*] = self.#field;
            let #g = #h;
        }
    });

    // sigmah = xih_p + a_1 y + sum_{i=2}^{p-1} a_i xih_i   (p = 1: sigmah = y)
    let x_p = &xs[p - 1];
    let x_n = &xs[n - 1];
    let sigma = if p == 1 {
        quote!(y)
    } else {
        let rest = (2..p).map(|i| {
            let a = &as_[i - 1];
            let x = &xs[i - 1];
            quote!(+ #a * #x)
        });
        let a1 = &as_[0];
        quote!(#x_p + #a1 * y #(#rest)*)
    };
    // sum_{i=1}^{p-1} a_i xih_{i+1}
    let a_terms = (1..p).map(|i| {
        let a = &as_[i - 1];
        let x = &xs[i];
        quote!(- #a * #x)
    });
    let destructure_a = if p > 1 {
        quote!(let [#(#as_),*] = self.__a;)
    } else {
        quote!()
    };
    // Observer: xih_i' = xih_{i+1} + g_i e; xih_p' also + b0 u; xih_{p+1}' = g_{p+1} e.
    let updates = (0..n).map(|i| {
        let (x, g, nn) = (&xs[i], &gs[i], &ns[i]);
        if i + 1 < p {
            let next = &xs[i + 1];
            quote!(let #nn = #x + dt * (#next + #g * e);)
        } else if i + 1 == p {
            quote!(let #nn = #x + dt * (#x_n + vb + #g * e);)
        } else {
            quote!(let #nn = #x + dt * (#g * e);)
        }
    });

    let (new_fn, design_const) = match &model.embedded {
        None => (
            quote! {
                /// Builds the controller from a validated design, state at zero, `t = 0`.
                ///
                /// # Errors
                /// [`DesignError::WrongP`](::ftofc_runtime::DesignError::WrongP) if the design
                /// has another `p`; `NonFinite` if a value overflows the float type.
                pub fn new(
                    design: &#private::Design,
                ) -> ::core::result::Result<Self, #private::Error> {
                    Self::from_design(design)
                }
            },
            quote!(),
        ),
        Some(e) => (
            quote! {
                /// Builds the controller with the gains designed and verified at compile
                /// time (see [`Self::DESIGN`]), state at zero, `t = 0`.
                pub fn new() -> Self {
                    match Self::from_design(&Self::DESIGN) {
                        ::core::result::Result::Ok(s) => s,
                        // Unreachable: the macro checked p and the float range at compile time.
                        ::core::result::Result::Err(_) => Self::__inert(),
                    }
                }
            },
            embedded_design(e, p),
        ),
    };
    let zero_polys = poly_fields
        .iter()
        .zip(&poly_lens)
        .map(|(fld, len)| quote!(#fld: [0.0; #len]));

    quote! {
        #(#attrs)*
        #vis struct #name {
            __xh: [#f; #n],
            __l: [#f; #n],
            #(#poly_fields: [#f; #poly_lens],)*
            __a: [#f; #pv - 1],
            __dt: #f,
            __k2: #f,
            __theta: #f,
            __inv_phi: #f,
            __b0: #f,
            __inv_b0: #f,
            __u_min: #f,
            __u_max: #f,
            __inv_tc: #f,
            __em1_o: #f,
            __em1_c: #f,
            __q_o: #f,
            __comp_o: #f,
            __q_c: #f,
            __comp_c: #f,
            __k: u64,
            __n_o: u64,
            __n_c: u64,
            __u_last: #f,
            __nonfinite: u64,
            __unit_b0: bool,
            __limited: bool,
        }

        const _: () = {
            impl #name {
                /// Relative degree `p` this type was generated for.
                pub const P: usize = #p;
                /// Observer order `n = p + 1` (length of [`Self::estimates`]).
                pub const N: usize = #n;

                #design_const

                #new_fn

                /// Builds the controller from any validated design with the same `p`.
                ///
                /// # Errors
                /// `WrongP` if `design.p() != P`; `NonFinite` naming the field if a value
                /// does not fit the generated float type.
                pub fn from_design(
                    design: &#private::Design,
                ) -> ::core::result::Result<Self, #private::Error> {
                    use #private::Float as _;
                    if design.p() != #p {
                        return ::core::result::Result::Err(#private::Error::WrongP {
                            expected: #p,
                            found: design.p(),
                        });
                    }
                    let cvt = |v: f64, field: &'static str| <#f as #private::Float>::from_design(v, field);
                    let inv_phi = if design.phi() > 0.0 {
                        cvt(1.0 / design.phi(), "controller.phi")?
                    } else {
                        0.0
                    };
                    ::core::result::Result::Ok(Self {
                        __xh: [0.0; #n],
                        __l: #private::convert::<#f, #n>(design.l(), "observer.L", ::core::option::Option::None)?,
                        #(#poly_fields: #private::convert::<#f, #poly_lens>(
                            design.gain_polynomial(#poly_idx),
                            "observer.gain_polynomials",
                            ::core::option::Option::Some(#poly_idx),
                        )?,)*
                        __a: #private::convert::<#f, { #pv - 1 }>(design.a(), "controller.a", ::core::option::Option::None)?,
                        __dt: cvt(design.dt(), "dt")?,
                        __k2: cvt(design.k2(), "controller.k2")?,
                        __theta: cvt(design.theta(), "controller.theta")?,
                        __inv_phi: inv_phi,
                        __b0: cvt(design.b0(), "controller.b0")?,
                        __inv_b0: cvt(1.0 / design.b0(), "controller.b0")?,
                        __u_min: <#f as #private::Float>::lossy(design.u_min().unwrap_or(f64::NEG_INFINITY)),
                        __u_max: <#f as #private::Float>::lossy(design.u_max().unwrap_or(f64::INFINITY)),
                        __inv_tc: cvt(1.0 / design.t_c(), "controller.T")?,
                        __em1_o: cvt(design.growth_o(), "observer.T")?,
                        __em1_c: cvt(design.growth_c(), "controller.T")?,
                        __q_o: 0.5,
                        __comp_o: 0.0,
                        __q_c: 0.5,
                        __comp_c: 0.0,
                        __k: 0,
                        __n_o: design.observer_steps(),
                        __n_c: design.controller_steps(),
                        __u_last: 0.0,
                        __nonfinite: 0,
                        __unit_b0: design.b0() == 1.0,
                        __limited: design.u_min().is_some() || design.u_max().is_some(),
                    })
                }

                #[allow(dead_code)]
                fn __inert() -> Self {
                    Self {
                        __xh: [0.0; #n],
                        __l: [0.0; #n],
                        #(#zero_polys,)*
                        __a: [0.0; #pv - 1],
                        __dt: 0.0, __k2: 0.0, __theta: 0.0, __inv_phi: 0.0, __b0: 1.0,
                        __inv_b0: 1.0, __u_min: 0.0, __u_max: 0.0, __inv_tc: 0.0,
                        __em1_o: 0.0, __em1_c: 0.0, __q_o: 0.5, __comp_o: 0.0, __q_c: 0.5,
                        __comp_c: 0.0, __k: 0, __n_o: 0, __n_c: 0, __u_last: 0.0,
                        __nonfinite: 0, __unit_b0: true, __limited: false,
                    }
                }

                /// Processes one sample `y_k` (the measured output) and returns the control
                /// `u_k` to apply to the plant now.
                ///
                /// The control uses the estimates of sample `k`; then the observer is advanced
                /// by one explicit-Euler step `dt` with every right-hand side at sample `k`
                /// (`t_k`, `y_k`, `xih_k`, the applied `u_k`). `u_k = clamp(v / b0, u_min,
                /// u_max)` where `v` is the output-feedback law (SPEC section 5); the observer
                /// sees `b0 u_k`. `step(y)` is exactly [`Self::control`]`(y)` followed by
                /// [`Self::observe`]`(y, u_k)`, in one code path. A non-finite `y` (or a state
                /// that would overflow) skips the update: estimates held, last finite `u`
                /// returned, [`Self::nonfinite_count`] incremented; time advances either way.
                /// Never allocates, never panics.
                #[inline(always)]
                #[deny(clippy::indexing_slicing, clippy::unwrap_used, clippy::expect_used, clippy::panic)]
                pub fn step(&mut self, y: #f) -> #f {
                    if !y.is_finite() {
                        self.__skip();
                        return self.__u_last;
                    }
                    let u = self.__law(y);
                    self.__update(y, u)
                }

                /// The control `u_k` that [`Self::step`]`(y)` would return now, bit for bit,
                /// without changing any state: the law's output, or the last finite control
                /// when `step` would skip the sample (non-finite `y`, a law output or an
                /// observer update that is not finite). Never NaN or infinite.
                ///
                /// With [`Self::observe`] it splits `step` for an actuator that may not apply
                /// `u_k` exactly (saturation, rate limits, a manual override): compute
                /// `control(y)`, apply what the actuator can, then `observe(y, applied)`.
                #[inline]
                #[deny(clippy::indexing_slicing, clippy::unwrap_used, clippy::expect_used, clippy::panic)]
                pub fn control(&self, y: #f) -> #f {
                    if !y.is_finite() {
                        return self.__u_last;
                    }
                    let u = self.__law(y);
                    match self.__next(y, u) {
                        ::core::option::Option::Some(_) => u,
                        ::core::option::Option::None => self.__u_last,
                    }
                }

                /// Runs the observer on sample `y_k` with the physical input `u_k` that was
                /// actually applied to the plant (open-loop observation, a saturated or
                /// overridden actuator), instead of the controller's own control.
                ///
                /// The same update as [`Self::step`]: one explicit-Euler step `dt` at sample
                /// `k`, the observer sees `b0 u_k`, gains `g(t_k)` on the same time schedule,
                /// time advances by `dt`. `u` is used as given (not clamped to `u_min..u_max`)
                /// and becomes [`Self::last_u`]. A non-finite `y` or `u` (or a state that
                /// would overflow) skips the update: estimates held, [`Self::nonfinite_count`]
                /// incremented, time advances. With `u` = the value `step(y)` would return, the
                /// state afterwards is bit-for-bit the state after `step(y)`. Never allocates,
                /// never panics.
                #[inline]
                #[deny(clippy::indexing_slicing, clippy::unwrap_used, clippy::expect_used, clippy::panic)]
                pub fn observe(&mut self, y: #f, u: #f) {
                    if !y.is_finite() {
                        self.__skip();
                        return;
                    }
                    self.__update(y, u);
                }

                /// A skipped sample: counted, time advances, nothing else changes.
                #[inline(always)]
                fn __skip(&mut self) {
                    self.__nonfinite = self.__nonfinite.saturating_add(1);
                    self.__advance();
                }

                /// The output-feedback law (SPEC section 5) at sample `k` for a finite `y`:
                /// `clamp(v / b0, u_min, u_max)`.
                #[inline(always)]
                #[deny(clippy::indexing_slicing, clippy::unwrap_used, clippy::expect_used, clippy::panic)]
                fn __law(&self, y: #f) -> #f {
                    let [_, #(#law_xs),*] = self.__xh;
                    let rho = if self.__k < self.__n_c {
                        self.__inv_tc * (1.0 - 0.5 / (self.__q_c + 0.5))
                    } else {
                        0.0
                    };
                    #destructure_a
                    let s = #sigma;
                    let sw = if self.__inv_phi > 0.0 {
                        let r = s * self.__inv_phi;
                        if r > 1.0 { 1.0 } else if r < -1.0 { -1.0 } else { r }
                    } else {
                        // sgn(s) (0 for s = 0 or NaN) as a difference of two selects: no branch
                        // on the sign, which chatters in sliding mode and mispredicts.
                        let pos: #f = if s > 0.0 { 1.0 } else { 0.0 };
                        let neg: #f = if s < 0.0 { 1.0 } else { 0.0 };
                        pos - neg
                    };
                    let v = -(rho + self.__k2) * s #(#a_terms)* - #x_n - self.__theta * sw;
                    // `v * 1` and a clamp to `(-inf, inf)` change no bit (NaN included): skip
                    // them when they are no-ops, they sit on the control loop's critical path.
                    let mut u = if self.__unit_b0 { v } else { v * self.__inv_b0 };
                    if self.__limited {
                        if u < self.__u_min {
                            u = self.__u_min;
                        }
                        if u > self.__u_max {
                            u = self.__u_max;
                        }
                    }
                    u
                }

                /// The observer's explicit-Euler step at sample `k` for a finite `y` and the
                /// applied input `u`: the new estimates, or `None` if one of them or `u` is not
                /// finite (then the sample is skipped). Changes nothing.
                #[inline(always)]
                #[deny(clippy::indexing_slicing, clippy::unwrap_used, clippy::expect_used, clippy::panic)]
                fn __next(&self, y: #f, u: #f) -> ::core::option::Option<[#f; #n]> {
                    let [#(#xs),*] = self.__xh;
                    let e = y - x1;
                    let (#(#gs),*,) = if self.__k < self.__n_o {
                        let x = 1.0 / (self.__q_o + 0.5);
                        #(#gain_evals)*
                        (#(#gs),*,)
                    } else {
                        let [#(#ls),*] = self.__l;
                        (#(#ls),*,)
                    };
                    let vb = if self.__unit_b0 { u } else { u * self.__b0 };
                    let dt = self.__dt;
                    #(#updates)*
                    // `v * 0` is 0 for a finite `v` and NaN otherwise: one test for all of
                    // them that, unlike testing their sum, cannot overflow.
                    if #(#ns * 0.0 +)* u * 0.0 == 0.0 {
                        ::core::option::Option::Some([#(#ns),*])
                    } else {
                        ::core::option::Option::None
                    }
                }

                /// [`Self::__next`] stored, or the sample skipped ([`Self::__skip`]); time
                /// advances either way. Returns the new [`Self::last_u`] (as a value, so
                /// `step` does not reload it from memory).
                #[inline(always)]
                fn __update(&mut self, y: #f, u: #f) -> #f {
                    match self.__next(y, u) {
                        ::core::option::Option::Some(xh) => {
                            self.__xh = xh;
                            self.__u_last = u;
                            self.__advance();
                            u
                        }
                        ::core::option::Option::None => {
                            self.__skip();
                            self.__u_last
                        }
                    }
                }

                /// Advances time by one sample; `mu - 1/2` grows by `e^{dt/T}` (compensated
                /// summation keeps the recursion accurate over the whole transient).
                #[inline(always)]
                fn __advance(&mut self) {
                    if self.__k < self.__n_o {
                        let inc = self.__q_o * self.__em1_o - self.__comp_o;
                        let t = self.__q_o + inc;
                        self.__comp_o = (t - self.__q_o) - inc;
                        self.__q_o = t;
                    }
                    if self.__k < self.__n_c {
                        let inc = self.__q_c * self.__em1_c - self.__comp_c;
                        let t = self.__q_c + inc;
                        self.__comp_c = (t - self.__q_c) - inc;
                        self.__q_c = t;
                    }
                    self.__k = self.__k.saturating_add(1);
                }

                /// Current estimates `[xih_1, ..., xih_{p+1}]` (for the next sample); the last
                /// entry estimates the generalized disturbance `Delta`.
                #[inline]
                pub fn estimates(&self) -> [#f; #n] {
                    self.__xh
                }

                /// Overrides the estimates (for example to start the observer at a known state).
                #[inline]
                pub fn set_estimates(&mut self, xh: [#f; #n]) {
                    self.__xh = xh;
                }

                /// Time `t_k = k dt` of the next sample, in seconds.
                #[inline]
                pub fn time(&self) -> #f {
                    self.__k as #f * self.__dt
                }

                /// Number of samples processed since the last reset.
                #[inline]
                pub fn samples(&self) -> u64 {
                    self.__k
                }

                /// Number of skipped samples (non-finite `y`, non-finite `u` given to
                /// [`Self::observe`], or overflowing state).
                #[inline]
                pub fn nonfinite_count(&self) -> u64 {
                    self.__nonfinite
                }

                /// The last finite control returned by [`Self::step`] or input accepted by
                /// [`Self::observe`]; `0` before the first sample.
                #[inline]
                pub fn last_u(&self) -> #f {
                    self.__u_last
                }

                /// Back to `t = 0`: estimates zero, time-varying gains restarted, counters cleared.
                pub fn reset(&mut self) {
                    self.__xh = [0.0; #n];
                    self.__q_o = 0.5;
                    self.__comp_o = 0.0;
                    self.__q_c = 0.5;
                    self.__comp_c = 0.0;
                    self.__k = 0;
                    self.__u_last = 0.0;
                    self.__nonfinite = 0;
                }
            }
        };
    }
}
