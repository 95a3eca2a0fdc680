//! Fixtures shared by the design benchmark, the timing examples and the certificate tests
//! (included with `#[path]`; each user takes what it needs).
#![allow(dead_code)]

/// The benchmark spec for relative degree `p`: observer poles -2, -2.5, ..., controller
/// bandwidth 1.5, `T_o = T_c = 5`, `dt = 1e-4`.
pub fn bench_spec(p: usize) -> String {
    let poles: Vec<String> = (0..=p)
        .map(|i| format!("{}", -(2.0 + i as f64 * 0.5)))
        .collect();
    let ctl = if p > 1 { "bandwidth = 1.5\n" } else { "" };
    format!(
        "name = \"bench\"\np = {p}\ndt = 1e-4\n[observer]\nT = 5.0\npoles = [{}]\n[controller]\nT = 5.0\n{ctl}k2 = 2.0\ntheta = 25.0\n",
        poles.join(", ")
    )
}

/// Coefficients `c_1..c_n` of `prod (s - r_i) = s^n + c_1 s^{n-1} + ... + c_n`, in floating
/// point (independent of the library's exact placement).
pub fn poly(roots: &[f64]) -> Vec<f64> {
    let mut c = vec![1.0];
    for &r in roots {
        let mut next = vec![0.0; c.len() + 1];
        for (i, ci) in c.iter().enumerate() {
            next[i] += ci;
            next[i + 1] -= r * ci;
        }
        c = next;
    }
    c[1..].to_vec()
}
