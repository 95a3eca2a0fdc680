//! The hand-written reference `step` in `f32`: the same definition as the benches' `Scalar`
//! (`ftofc-runtime/benches/support/hand.rs`, instantiated here for `f32`), so that its Thumb-2
//! instruction count can be set beside the generated one's.
// The port reads like the equations on purpose (indices as in docs/MATH.md sections 4-5).
#![allow(clippy::needless_range_loop)]

use ftofc_runtime::Design;

include!("../../../ftofc-runtime/benches/support/hand.rs");
hand_written!(Hand, f32);
