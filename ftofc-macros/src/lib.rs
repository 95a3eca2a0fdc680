//! `#[ftofc(p = N)]`: turns a unit struct into a specialized, allocation-free and panic-free
//! finite-time extended state observer plus output-feedback controller (docs/MATH.md sections 4-5).
//!
//! Use it through `ftofc_runtime::ftofc`; the generated code refers to
//! `::ftofc_runtime::__private` only. The pipeline is `attr` (parse the attribute) ->
//! `valid` (check it) -> `spec` (run the compile-time design for `spec = "..."`, feature
//! `spec`) -> `expand` (emit code).
//! Errors are spanned on the offending tokens; on error the struct is emitted unchanged next to
//! the `compile_error!`s so the user sees one clear message, not a cascade.

use proc_macro::TokenStream;

mod attr;
mod converted;
mod expand;
#[cfg(feature = "spec")]
mod spec;
#[cfg(all(test, feature = "spec"))]
mod spec_errors;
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
    let mut model = valid::validate(&args, item)?;
    if let Some(lit) = &args.spec {
        model.embedded = Some(load_spec(lit, model.p, model.float)?);
    }
    Ok(expand::expand(&model))
}

#[cfg(feature = "spec")]
fn load_spec(lit: &syn::LitStr, p: usize, float: attr::FloatTy) -> syn::Result<valid::Embedded> {
    spec::load(lit, p, float)
}

/// Without feature `spec` the design library is not linked: say which feature to enable.
#[cfg(not(feature = "spec"))]
fn load_spec(lit: &syn::LitStr, _p: usize, _float: attr::FloatTy) -> syn::Result<valid::Embedded> {
    Err(syn::Error::new_spanned(lit, MISSING_SPEC_FEATURE))
}

/// The error for `spec = "..."` without feature `spec`.
#[cfg(not(feature = "spec"))]
const MISSING_SPEC_FEATURE: &str = "`spec = ...` needs the `spec` feature of ftofc-runtime: \
     ftofc-runtime = { ..., features = [\"spec\"] } (it runs the design library at compile time)";

#[cfg(all(test, not(feature = "spec")))]
mod tests {
    #[test]
    fn spec_without_the_feature_names_the_feature() {
        let attr: proc_macro2::TokenStream = quote::quote!(p = 2, spec = "specs/example1.toml");
        let item = quote::quote!(
            struct Loop;
        );
        let msg = super::run(attr, item).err().unwrap().to_string();
        assert!(msg.contains("features = [\"spec\"]"), "{msg}");
    }
}
