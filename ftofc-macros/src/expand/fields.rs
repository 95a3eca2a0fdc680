//! The generated struct definition: the user's attributes, visibility and name over the
//! fixed-size state.

use super::Ctx;
use proc_macro2::TokenStream;
use quote::quote;

/// The struct with its private fields (the user's attributes and visibility kept).
pub(super) fn struct_def(cx: &Ctx, item: &syn::ItemStruct) -> TokenStream {
    let Ctx {
        n,
        f,
        pv,
        poly_fields,
        poly_lens,
        ..
    } = cx;
    let attrs = &item.attrs;
    let vis = &item.vis;
    let name = &item.ident;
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
        __inv_to: #f,
        __t_o: #f,
        __t_c: #f,
        __rho_sat: #f,
        __dt_min: #f,
        __dt_max: #f,
        __du_max: #f,
        __t_off: #f,
        __q_o: #f,
        __comp_o: #f,
        __q_c: #f,
        __comp_c: #f,
        __k: u64,
        __n_o: u64,
        __n_c: u64,
        __n_o0: u64,
        __n_c0: u64,
        __u_last: #f,
        __nonfinite: u64,
        __unit_b0: bool,
        __limited: bool,
        __slew: bool,
    }
        }
}
