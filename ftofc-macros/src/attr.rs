//! Parsing `#[ftofc(p = N, float = f32, spec = "...")]` into raw, still unchecked arguments.

use proc_macro2::{Span, TokenStream};
use syn::punctuated::Punctuated;
use syn::{Expr, Lit, Meta, Token};

/// The float type of the generated state and arithmetic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FloatTy {
    /// `f32`, for single-precision FPUs.
    F32,
    /// `f64` (default).
    F64,
}

/// The attribute's arguments, each with the span of its value for later errors.
pub struct Args {
    /// `p = N` (value and span), unchecked range.
    pub p: Option<(u64, Span)>,
    /// `float = ...`.
    pub float: FloatTy,
    /// `spec = "..."`.
    pub spec: Option<syn::LitStr>,
    /// Span of the whole attribute, for errors that concern it as a whole.
    pub span: Span,
}

const KEYS: &str = "expected one of `p`, `float`, `spec`";

/// Parses the attribute, collecting every error (combined into one `syn::Error`).
pub fn parse(attr: TokenStream) -> syn::Result<Args> {
    let span = if attr.is_empty() {
        Span::call_site()
    } else {
        syn::spanned::Spanned::span(&attr)
    };
    let metas = syn::parse::Parser::parse2(Punctuated::<Meta, Token![,]>::parse_terminated, attr)?;
    let mut args = Args {
        p: None,
        float: FloatTy::F64,
        spec: None,
        span,
    };
    let mut errors: Option<syn::Error> = None;
    let mut push = |e: syn::Error| match &mut errors {
        Some(all) => all.combine(e),
        None => errors = Some(e),
    };
    let mut seen: Vec<String> = Vec::new();
    for meta in metas {
        let nv = match meta {
            Meta::NameValue(nv) => nv,
            other => {
                push(syn::Error::new_spanned(
                    &other,
                    format!("expected `key = value`; {KEYS}"),
                ));
                continue;
            }
        };
        let key = match nv.path.get_ident() {
            Some(k) => k.to_string(),
            None => {
                push(syn::Error::new_spanned(
                    &nv.path,
                    format!("unknown key; {KEYS}"),
                ));
                continue;
            }
        };
        if seen.contains(&key) {
            push(syn::Error::new_spanned(
                &nv.path,
                format!("duplicate key `{key}`"),
            ));
            continue;
        }
        seen.push(key.clone());
        match key.as_str() {
            "p" => match &nv.value {
                Expr::Lit(syn::ExprLit {
                    lit: Lit::Int(i), ..
                }) => match i.base10_parse::<u64>() {
                    Ok(v) => args.p = Some((v, i.span())),
                    Err(e) => push(e),
                },
                other => push(syn::Error::new_spanned(
                    other,
                    "`p` expects an integer literal in 1..=8, for example `p = 2`",
                )),
            },
            "float" => {
                let ok = match &nv.value {
                    Expr::Path(p) if p.path.is_ident("f32") => Some(FloatTy::F32),
                    Expr::Path(p) if p.path.is_ident("f64") => Some(FloatTy::F64),
                    _ => None,
                };
                match ok {
                    Some(f) => args.float = f,
                    None => push(syn::Error::new_spanned(
                        &nv.value,
                        "`float` expects `f32` or `f64`",
                    )),
                }
            }
            "spec" => match &nv.value {
                Expr::Lit(syn::ExprLit {
                    lit: Lit::Str(s), ..
                }) => args.spec = Some(s.clone()),
                other => push(syn::Error::new_spanned(
                    other,
                    "`spec` expects a string literal path, for example `spec = \"specs/example1.toml\"`",
                )),
            },
            _ => push(syn::Error::new_spanned(
                &nv.path,
                format!("unknown key `{key}`; {KEYS}"),
            )),
        }
    }
    match errors {
        Some(e) => Err(e),
        None => Ok(args),
    }
}
