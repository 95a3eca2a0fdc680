//! The sample entry points: `step` (control then observe, one code path), `control` (the
//! control `step` would return, no state change) and `observe` (the observer with the
//! applied input).

use super::Ctx;
use proc_macro2::TokenStream;
use quote::quote;

/// `step`: the law, then the observer update with that control.
pub(super) fn step(cx: &Ctx) -> TokenStream {
    let Ctx { f, strict, .. } = cx;
    quote! {
        /// Processes one sample `y_k` (the measured output) and returns the control
        /// `u_k` to apply to the plant now.
        ///
        /// The control uses the estimates of sample `k`; then the observer is advanced
        /// by one explicit-Euler step `dt` with every right-hand side at sample `k`
        /// (`t_k`, `y_k`, `xih_k`, the applied `u_k`). `u_k = clamp(v / b0, u_min,
        /// u_max)` where `v` is the output-feedback law (docs/MATH.md section 5); the observer
        /// sees `b0 u_k`. `step(y)` is exactly [`Self::control`]`(y)` followed by
        /// [`Self::observe`]`(y, u_k)`, in one code path. A non-finite `y` (or a state
        /// that would overflow) skips the update: estimates held, last finite `u`
        /// returned, [`Self::nonfinite_count`] incremented; time advances either way.
        /// Never allocates, never panics.
        #[inline(always)]
        #strict
        pub fn step(&mut self, y: #f) -> #f {
            if !y.is_finite() {
                self.__skip();
                return self.__u_last;
            }
            let u = self.__law(y);
            self.__update(y, u)
        }
    }
}

/// `control`: what `step` would return, bit for bit, without changing any state.
pub(super) fn control(cx: &Ctx) -> TokenStream {
    let Ctx { f, strict, .. } = cx;
    quote! {
        /// The control `u_k` that [`Self::step`]`(y)` would return now, bit for bit,
        /// without changing any state: the law's output, or the last finite control
        /// when `step` would skip the sample (non-finite `y`, a law output or an
        /// observer update that is not finite). Never NaN or infinite.
        ///
        /// With [`Self::observe`] it splits `step` for an actuator that may not apply
        /// `u_k` exactly (saturation, rate limits, a manual override): compute
        /// `control(y)`, apply what the actuator can, then `observe(y, applied)`.
        #[inline]
        #strict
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
    }
}

/// `observe`: the observer update with the input actually applied.
pub(super) fn observe(cx: &Ctx) -> TokenStream {
    let Ctx { f, strict, .. } = cx;
    quote! {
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
        #strict
        pub fn observe(&mut self, y: #f, u: #f) {
            if !y.is_finite() {
                self.__skip();
                return;
            }
            self.__update(y, u);
        }
    }
}
