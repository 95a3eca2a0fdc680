//! `#[ftofc(p = N)]` (placeholder until the macro lands).
use proc_macro::TokenStream;

/// Generates an observer/controller for relative degree `p` (placeholder).
#[proc_macro_attribute]
pub fn ftofc(_attr: TokenStream, item: TokenStream) -> TokenStream {
    item
}
