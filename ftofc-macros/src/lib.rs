//! `#[ftofc(p = N)]`: turns a unit struct into a specialized, allocation-free and panic-free
//! finite-time extended state observer plus output-feedback controller (SPEC sections 4-5).
//!
//! Use it through `ftofc_runtime::ftofc`; the generated code refers to
//! `::ftofc_runtime::__private` only. The pipeline is `attr` (parse the attribute) ->
//! `valid` (check it, run the compile-time design for `spec = "..."`) -> `expand` (emit code).
//! Errors are spanned on the offending tokens; on error the struct is emitted unchanged next to
//! the `compile_error!`s so the user sees one clear message, not a cascade.

use proc_macro::TokenStream;

mod attr;
mod expand;
#[cfg(feature = "spec")]
mod spec;
mod valid;

/// Generates the observer/controller on a unit struct.
///
/// `#[ftofc(p = N)]` with `N` in `1..=8`; optional `float = f32 | f64` and
/// `spec = "path/to/spec.toml"` (feature `spec`). See `ftofc_runtime` for the generated API.
#[proc_macro_attribute]
pub fn ftofc(attr: TokenStream, item: TokenStream) -> TokenStream {
    let item2: proc_macro2::TokenStream = item.into();
    match run(attr.into(), item2.clone()) {
        Ok(ts) => ts.into(),
        Err(err) => {
            let errors = err.to_compile_error();
            quote::quote!(#item2 #errors).into()
        }
    }
}

fn run(
    attr: proc_macro2::TokenStream,
    item: proc_macro2::TokenStream,
) -> syn::Result<proc_macro2::TokenStream> {
    let args = attr::parse(attr)?;
    let item: syn::ItemStruct = syn::parse2(item).map_err(|e| {
        syn::Error::new(
            e.span(),
            "#[ftofc] goes on a unit struct, for example `pub struct Loop;`",
        )
    })?;
    let model = valid::validate(args, item)?;
    Ok(expand::expand(&model))
}
