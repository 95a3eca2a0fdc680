//! The sample entry points, one template for every variant: `step*` (control then observe,
//! one code path), `control*` (the control `step*` would return, no state change),
//! `observe*` (the observer with the applied input) and their checked `try_*` forms.
//!
//! A variant is a reference kind ([`Ref`]: none, `r` whose derivatives count as
//! disturbance, or a known trajectory `(r, ..., r^(p))`) times a period kind ([`Period`]: the
//! design `dt` or a measured one). The bodies differ only in the tokens these choose.

use super::Ctx;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The reference a variant takes.
#[derive(Clone, Copy, PartialEq)]
enum Ref {
    /// Regulation of `y` to zero.
    None,
    /// `r` only: the observer and the law see `y - r` (its derivatives are disturbance).
    Tracking,
    /// `r: [F; p + 1]`: the observer sees `y`, the law the errors and `r^(p)`.
    Trajectory,
}

/// The period a variant advances by.
#[derive(Clone, Copy, PartialEq)]
enum Period {
    /// The design `dt`.
    Fixed,
    /// A measured `dt` argument.
    Measured,
}

/// The documentation of `step` itself (the other variants refer to it).
const STEP_DOC: &str = "Processes one sample `y_k` (the measured output) and returns the \
    control `u_k` to apply to the plant now.

The control uses the estimates of sample `k`; then the observer is advanced by one \
explicit-Euler step `dt` with every right-hand side at sample `k` (`t_k`, `y_k`, `xih_k`, the \
applied `u_k`). `u_k = clamp(v / b0, u_min, u_max)` where `v` is the output-feedback law \
(docs/MATH.md section 5), with a design slew limit `du_max` first limited to within \
`du_max dt` of [`Self::last_u`]; the observer sees `b0 u_k`. `step(y)` is exactly \
[`Self::control`]`(y)` followed by [`Self::observe`]`(y, u_k)`, in one code path. A \
non-finite `y` (or a state that would overflow) skips the update: estimates held, last \
finite `u` returned, [`Self::nonfinite_count`] incremented; time advances either way \
([`Self::try_step`] refuses such a sample instead). Never allocates, never panics.";

const REFS: [Ref; 3] = [Ref::None, Ref::Tracking, Ref::Trajectory];
const PERIODS: [Period; 2] = [Period::Fixed, Period::Measured];

/// The method name `base` + the variant's suffixes.
fn name(base: &str, r: Ref, per: Period) -> String {
    let r = match r {
        Ref::None => "",
        Ref::Tracking => "_tracking",
        Ref::Trajectory => "_trajectory",
    };
    let per = match per {
        Period::Fixed => "",
        Period::Measured => "_with_period",
    };
    format!("{base}{r}{per}")
}

/// The tokens one variant contributes.
struct Variant {
    /// `, r: F` / `, r: [F; n]` or nothing.
    r_arg: TokenStream,
    /// `, dt: F` or nothing.
    dt_arg: TokenStream,
    /// What the observer is fed: `y` or `y - r`.
    ym: TokenStream,
    /// The (limited) control for a finite `ym`, period `h`.
    law: TokenStream,
    /// The period of a plain method (`dt` clamped), and of a checked one (`?` on a refusal).
    h: TokenStream,
    h_checked: TokenStream,
    /// `true` for the design `dt` (a constant: the branch folds away).
    fixed: bool,
    /// The checked methods' test of `r`.
    r_check: TokenStream,
    /// One sentence on the variant for the docs.
    doc: String,
}

fn variant(cx: &Ctx, r: Ref, per: Period) -> Variant {
    let Ctx { f, n, private, .. } = cx;
    let nonfinite = |input: &str| quote!(return ::core::result::Result::Err(#private::StepError::NonFinite { input: #input }););
    let not_r = nonfinite("r");
    let (r_arg, ym, law, r_check, rdoc) = match r {
        Ref::None => (
            quote!(),
            quote!(y),
            quote!(self.__law(ym, h)),
            quote!(),
            String::new(),
        ),
        Ref::Tracking => (
            quote!(, r: #f),
            quote!(y - r),
            quote!(self.__law(ym, h)),
            quote!(if !r.is_finite() { #not_r }),
            " The setpoint `r` is tracked: observer and law run on the error `y - r`, so \
             the estimates are those of the error and the derivatives of `r` count as \
             disturbance (their bound adds to `sigma_S`, docs/MATH.md section 13)."
                .to_string(),
        ),
        Ref::Trajectory => (
            quote!(, r: [#f; #n]),
            quote!(y),
            quote!(self.__law_traj(y, r, h)),
            quote!(if !r.iter().all(|v| v.is_finite()) { #not_r }),
            " `r = [r, r', ..., r^(p)]` is a known trajectory: the observer runs on `y` \
             (the estimates are the plant's own), the law on the errors `xih_i - r^(i-1)` \
             with the feedforward `r^(p)`, so only the plant's uncertainty is left to the \
             observer (docs/MATH.md section 13)."
                .to_string(),
        ),
    };
    let (dt_arg, h, h_checked, fixed, pdoc) = match per {
        Period::Fixed => (
            quote!(),
            quote!(self.__dt),
            quote!(self.__dt),
            true,
            String::new(),
        ),
        Period::Measured => (
            quote!(, dt: #f),
            quote!(self.__period(dt)),
            quote!(self.__check_period(dt)?),
            false,
            " The sample period is the measured `dt` (seconds since the previous sample): \
             the observer's Euler step and `mu` advance exactly by it; the plain method \
             clamps it to the design's `dt_range` (NaN: the design `dt`), the checked one \
             refuses it. `dt` equal to the design `dt` is the fixed-period method, bit \
             for bit."
                .to_string(),
        ),
    };
    Variant {
        r_arg,
        dt_arg,
        ym,
        law,
        h,
        h_checked,
        fixed,
        r_check,
        doc: format!("{rdoc}{pdoc}"),
    }
}

/// `step*` and `try_step*` of one variant.
fn step(cx: &Ctx, r: Ref, per: Period) -> TokenStream {
    let Ctx {
        f, strict, private, ..
    } = cx;
    let v = variant(cx, r, per);
    let Variant {
        r_arg,
        dt_arg,
        ym,
        law,
        h,
        h_checked,
        fixed,
        r_check,
        ..
    } = &v;
    let plain = format_ident!("{}", name("step", r, per));
    let checked = format_ident!("try_{}", name("step", r, per));
    let control = name("control", r, per);
    let doc_plain = if r == Ref::None && per == Period::Fixed {
        STEP_DOC.to_string()
    } else {
        format!(
            "Processes one sample `y_k` (the measured output) and returns the control `u_k` \
             to apply to the plant now.{} See [`Self::step`] for the law, the limits and the \
             skip policy; this is [`Self::{control}`] followed by the observer update with \
             its `u_k`, in one code path. Never allocates, never panics.",
            v.doc
        )
    };
    let doc_checked = format!(
        "[`Self::{plain}`], checked: a non-finite input (`y`, an entry of `r`), a period \
         outside `dt_range` or an observer update that would overflow is an error and \
         commits nothing (state, time and counters unchanged). Never panics."
    );
    quote! {
        #[doc = #doc_plain]
        #[inline(always)]
        #strict
        pub fn #plain(&mut self, y: #f #r_arg #dt_arg) -> #f {
            let h = #h;
            let ym = #ym;
            if !ym.is_finite() {
                self.__skip(h, #fixed);
                return self.__u_last;
            }
            let u = #law;
            self.__update(ym, u, h, #fixed)
        }

        #[doc = #doc_checked]
        ///
        /// # Errors
        /// [`StepError`](::ftofc_runtime::StepError) naming the input or the period.
        #[inline]
        #strict
        pub fn #checked(
            &mut self,
            y: #f #r_arg #dt_arg
        ) -> ::core::result::Result<#f, #private::StepError> {
            if !y.is_finite() {
                return ::core::result::Result::Err(#private::StepError::NonFinite { input: "y" });
            }
            #r_check
            let h = #h_checked;
            let ym = #ym;
            let u = #law;
            match self.__next(ym, u, h) {
                ::core::option::Option::Some(xh) => {
                    self.__commit(xh, u, h, #fixed);
                    ::core::result::Result::Ok(u)
                }
                ::core::option::Option::None => {
                    ::core::result::Result::Err(#private::StepError::Overflow)
                }
            }
        }
    }
}

/// `control*` of one variant: what `step*` would return, bit for bit, changing nothing.
fn control(cx: &Ctx, r: Ref, per: Period) -> TokenStream {
    let Ctx { f, strict, .. } = cx;
    let v = variant(cx, r, per);
    let Variant {
        r_arg,
        dt_arg,
        ym,
        law,
        h,
        ..
    } = &v;
    let method = format_ident!("{}", name("control", r, per));
    let step = name("step", r, per);
    let doc = format!(
        "The control `u_k` that [`Self::{step}`] would return now, bit for bit, without \
         changing any state (the last finite control when it would skip the sample).{} \
         Apply what the actuator can, then observe the applied input.",
        v.doc
    );
    quote! {
        #[doc = #doc]
        #[inline]
        #strict
        pub fn #method(&self, y: #f #r_arg #dt_arg) -> #f {
            let h = #h;
            let ym = #ym;
            if !ym.is_finite() {
                return self.__u_last;
            }
            let u = #law;
            match self.__next(ym, u, h) {
                ::core::option::Option::Some(_) => u,
                ::core::option::Option::None => self.__u_last,
            }
        }
    }
}

/// `observe*` and `try_observe*` of one variant (not the trajectory ones: that observer runs
/// on `y` itself, so it is `observe*`).
fn observe(cx: &Ctx, r: Ref, per: Period) -> TokenStream {
    let Ctx {
        f, strict, private, ..
    } = cx;
    let v = variant(cx, r, per);
    let Variant {
        r_arg,
        dt_arg,
        ym,
        h,
        h_checked,
        fixed,
        r_check,
        ..
    } = &v;
    let plain = format_ident!("{}", name("observe", r, per));
    let checked = format_ident!("try_{}", name("observe", r, per));
    let doc_plain = format!(
        "Runs the observer on sample `y_k` with the input `u_k` actually applied (used as \
         given, not limited; it becomes [`Self::last_u`]), like [`Self::observe`]; a \
         non-finite input skips the sample.{} Never allocates, never panics.",
        v.doc
    );
    let doc_checked = format!(
        "[`Self::{plain}`], checked: a non-finite input (`y`, `r`, `u`), a period outside \
         `dt_range` or an update that would overflow is an error and commits nothing."
    );
    quote! {
        #[doc = #doc_plain]
        #[inline]
        #strict
        pub fn #plain(&mut self, y: #f #r_arg, u: #f #dt_arg) {
            let h = #h;
            let ym = #ym;
            if !ym.is_finite() {
                self.__skip(h, #fixed);
                return;
            }
            self.__update(ym, u, h, #fixed);
        }

        #[doc = #doc_checked]
        ///
        /// # Errors
        /// [`StepError`](::ftofc_runtime::StepError) naming the input or the period.
        #[inline]
        #strict
        pub fn #checked(
            &mut self,
            y: #f #r_arg,
            u: #f #dt_arg
        ) -> ::core::result::Result<(), #private::StepError> {
            if !y.is_finite() {
                return ::core::result::Result::Err(#private::StepError::NonFinite { input: "y" });
            }
            #r_check
            if !u.is_finite() {
                return ::core::result::Result::Err(#private::StepError::NonFinite { input: "u" });
            }
            let h = #h_checked;
            let ym = #ym;
            match self.__next(ym, u, h) {
                ::core::option::Option::Some(xh) => {
                    self.__commit(xh, u, h, #fixed);
                    ::core::result::Result::Ok(())
                }
                ::core::option::Option::None => {
                    ::core::result::Result::Err(#private::StepError::Overflow)
                }
            }
        }
    }
}

/// Every public sample method: `step*`, `try_step*`, `control*`, `observe*`, `try_observe*`.
pub(super) fn entry_points(cx: &Ctx) -> TokenStream {
    let mut out = TokenStream::new();
    for r in REFS {
        for per in PERIODS {
            out.extend(step(cx, r, per));
            out.extend(control(cx, r, per));
            if r != Ref::Trajectory {
                out.extend(observe(cx, r, per));
            }
        }
    }
    out
}
