//! The private observer helpers: `__skip` (a skipped sample), `__next` (the explicit-Euler
//! step with the time-varying or steady gains), `__commit`/`__update` (store it or skip),
//! `__advance`/`__advance_var` (time and the compensated `mu` recursions for the design `dt`
//! or a measured period) and `__period`/`__check_period` (the measured period clamped or
//! checked against `dt_range`).

use super::Ctx;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// `__skip`: a skipped sample is counted and time advances (by `h`, or `dt` when `fixed`).
pub(super) fn skip(cx: &Ctx) -> TokenStream {
    let f = &cx.f;
    quote! {
        /// A skipped sample: counted, time advances by `h`, nothing else changes.
        #[inline(always)]
        fn __skip(&mut self, h: #f, fixed: bool) {
            self.__nonfinite = self.__nonfinite.saturating_add(1);
            self.__advance_by(h, fixed);
        }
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

/// Gains during the transient: destructure each coefficient array, Horner in `x = 1/mu_1`.
fn gain_evals(cx: &Ctx) -> impl Iterator<Item = TokenStream> + '_ {
    let Ctx {
        n, gs, poly_fields, ..
    } = cx;
    (0..*n).map(move |i| {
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
    })
}

/// Observer: `xih_i' = xih_{i+1} + g_i e`; `xih_p'` also `+ b0 u`; `xih_{p+1}' = g_{p+1} e`.
fn updates(cx: &Ctx) -> impl Iterator<Item = TokenStream> + '_ {
    let Ctx {
        p, n, xs, gs, ns, ..
    } = cx;
    let (p, n) = (*p, *n);
    let x_n = &xs[n - 1];
    (0..n).map(move |i| {
        let (x, g, nn) = (&xs[i], &gs[i], &ns[i]);
        if i + 1 < p {
            let next = &xs[i + 1];
            quote!(let #nn = #x + dt * (#next + #g * e);)
        } else if i + 1 == p {
            quote!(let #nn = #x + dt * (#x_n + vb + #g * e);)
        } else {
            quote!(let #nn = #x + dt * (#g * e);)
        }
    })
}

/// `__next`: the new estimates, or `None` if one of them or `u` is not finite.
pub(super) fn next(cx: &Ctx) -> TokenStream {
    let Ctx {
        n,
        f,
        xs,
        gs,
        ls,
        strict,
        ns,
        ..
    } = cx;
    let gain_evals = gain_evals(cx);
    let updates = updates(cx);
    quote! {
        /// The observer's explicit-Euler step of length `h` at sample `k` for a finite `y`
        /// and the applied input `u`: the new estimates, or `None` if one of them or `u` is
        /// not finite (then the sample is skipped). Changes nothing.
        #[inline(always)]
        #strict
        fn __next(&self, y: #f, u: #f, h: #f) -> ::core::option::Option<[#f; #n]> {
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
            let dt = h;
            #(#updates)*
            // `v * 0` is 0 for a finite `v` and NaN otherwise: one test for all of
            // them that, unlike testing their sum, cannot overflow.
            if #(#ns * 0.0 +)* u * 0.0 == 0.0 {
                ::core::option::Option::Some([#(#ns),*])
            } else {
                ::core::option::Option::None
            }
        }
    }
}

/// `__commit` (store a computed step) and `__update` ([`next`]'s estimates stored, or the
/// sample skipped).
pub(super) fn update(cx: &Ctx) -> TokenStream {
    let Ctx { f, n, .. } = cx;
    quote! {
        /// Stores the new estimates and the applied `u`; time advances by `h`.
        #[inline(always)]
        fn __commit(&mut self, xh: [#f; #n], u: #f, h: #f, fixed: bool) {
            self.__xh = xh;
            self.__u_last = u;
            self.__advance_by(h, fixed);
        }

        /// [`Self::__next`] stored, or the sample skipped ([`Self::__skip`]); time
        /// advances by `h` either way. Returns the new [`Self::last_u`] (as a value, so
        /// `step` does not reload it from memory).
        #[inline(always)]
        fn __update(&mut self, y: #f, u: #f, h: #f, fixed: bool) -> #f {
            match self.__next(y, u, h) {
                ::core::option::Option::Some(xh) => {
                    self.__commit(xh, u, h, fixed);
                    u
                }
                ::core::option::Option::None => {
                    self.__skip(h, fixed);
                    self.__u_last
                }
            }
        }
    }
}

/// `q <- q (1 + em1)` with compensated summation (`comp` carries the lost low bits).
fn grow(q: &Ident, comp: &Ident, em1: TokenStream) -> TokenStream {
    quote! {
        let inc = self.#q * #em1 - self.#comp;
        let t = self.#q + inc;
        self.#comp = (t - self.#q) - inc;
        self.#q = t;
    }
}

/// `__advance` (one sample of the design `dt`), `__advance_var` (a measured period) and
/// `__advance_by` (either, chosen by a constant at each call site).
pub(super) fn advance(cx: &Ctx) -> TokenStream {
    let Ctx { f, private, .. } = cx;
    let (q_o, comp_o) = (format_ident!("__q_o"), format_ident!("__comp_o"));
    let (q_c, comp_c) = (format_ident!("__q_c"), format_ident!("__comp_c"));
    let grow_o = grow(&q_o, &comp_o, quote!(self.__em1_o));
    let grow_c = grow(&q_c, &comp_c, quote!(self.__em1_c));
    let grow_o_var = grow(&q_o, &comp_o, quote!(em1));
    let grow_c_var = grow(&q_c, &comp_c, quote!(em1));
    quote! {
        /// Advances time by one sample `dt`; `mu - 1/2` grows by `e^{dt/T}` (compensated
        /// summation keeps the recursion accurate over the whole transient).
        #[inline(always)]
        fn __advance(&mut self) {
            if self.__k < self.__n_o {
                #grow_o
            }
            if self.__k < self.__n_c {
                #grow_c
            }
            self.__k = self.__k.saturating_add(1);
        }

        /// Advances time by a measured period `h` (in `dt_range`): `mu - 1/2` grows by
        /// exactly `e^{h/T}`, and the sample counts that end the transients are moved so
        /// that a later sample `j` is in the transient iff its time `j dt + offset` is
        /// before `T` (docs/MATH.md section 13). `h == dt` is [`Self::__advance`].
        /// `e^x - 1` is the runtime's `Float::exp_m1`, named explicitly: with `std` in the
        /// graph the method call `x.exp_m1()` resolves to the inherent `f64::exp_m1` (libm),
        /// and a host build would round differently from the `no_std` firmware and the C.
        #[inline]
        fn __advance_var(&mut self, h: #f) {
            use #private::Float as _;
            if h == self.__dt {
                self.__advance();
                return;
            }
            self.__t_off += h - self.__dt;
            if self.__k < self.__n_o {
                let em1 = <#f as #private::Float>::exp_m1(h * self.__inv_to);
                #grow_o_var
                self.__n_o = ((self.__t_o - self.__t_off) / self.__dt).ceil_count();
            }
            if self.__k < self.__n_c {
                let em1 = <#f as #private::Float>::exp_m1(h * self.__inv_tc);
                #grow_c_var
                self.__n_c = ((self.__t_c - self.__t_off) / self.__dt).ceil_count();
            }
            self.__k = self.__k.saturating_add(1);
        }

        /// [`Self::__advance`] when `fixed` (a constant at every call site), else
        /// [`Self::__advance_var`].
        #[inline(always)]
        fn __advance_by(&mut self, h: #f, fixed: bool) {
            if fixed {
                self.__advance();
            } else {
                self.__advance_var(h);
            }
        }

        /// The period the plain `*_with_period` methods use: `dt` clamped to `dt_range`
        /// (`+inf` to `dt_max`, `-inf` to `dt_min`, NaN to the design `dt`).
        #[inline(always)]
        fn __period(&self, dt: #f) -> #f {
            if dt > self.__dt_max {
                self.__dt_max
            } else if dt < self.__dt_min {
                self.__dt_min
            } else if dt >= self.__dt_min {
                dt
            } else {
                self.__dt
            }
        }

        /// The period the checked `try_*_with_period` methods accept: `dt` in `dt_range`.
        #[inline(always)]
        fn __check_period(&self, dt: #f) -> ::core::result::Result<#f, #private::StepError> {
            use #private::Float as _;
            if dt >= self.__dt_min && dt <= self.__dt_max {
                ::core::result::Result::Ok(dt)
            } else {
                ::core::result::Result::Err(#private::StepError::Period {
                    dt: dt.to_f64(),
                    min: self.__dt_min.to_f64(),
                    max: self.__dt_max.to_f64(),
                })
            }
        }
    }
}
