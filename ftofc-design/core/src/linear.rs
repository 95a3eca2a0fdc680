//! The linear parts of a design as state-space matrices, for linear-systems tools (the Python
//! package's `Design.observer_ss()` and `Design.loop_ss()` hand them to python-control).
//!
//! Both are the constant-gain regime after the transients: the observer gains equal `L`
//! (`t >= T_o`, docs/MATH.md section 4) and `rho_c = 0` (`t >= T_c`, section 2); the loop also
//! leaves out what is not linear, the switching term `theta sw(sigmah)` and the input limits,
//! and uses the normalised control `v = b0 u_plant` (section 5) with the nominal gain `b0`.
//! By the separation principle the loop's eigenvalues are those of `A_o`, `-k2` and the roots
//! of the surface polynomial `s^{p-1} + a_{p-1} s^{p-2} + ... + a_1`.

use crate::DesignReport;

/// `x' = A x + B u`, `y = C x + D u` with named signals (row-major matrices).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StateSpace {
    /// `A`, `states x states`.
    pub a: Vec<Vec<f64>>,
    /// `B`, `states x inputs`.
    pub b: Vec<Vec<f64>>,
    /// `C`, `outputs x states`.
    pub c: Vec<Vec<f64>>,
    /// `D`, `outputs x inputs`.
    pub d: Vec<Vec<f64>>,
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
}

fn zeros(rows: usize, cols: usize) -> Vec<Vec<f64>> {
    vec![vec![0.0; cols]; rows]
}

fn names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{i}")).collect()
}

/// The observer with constant gains `L`: states `xih_1..xih_{p+1}`, inputs the measurement `y`
/// and the normalised control `u`, outputs the estimates.
/// `xih' = (A - L c^T) xih + L y + b u` (docs/MATH.md section 4, `g = L`).
///
/// ```
/// let r = ftofc_design_core::design_str(ftofc_design_core::EXAMPLE1_SPEC, "e1.toml")?;
/// let ss = ftofc_design_core::linear::observer_ss(&r);
/// // A_o = [[-L1, 1, 0], [-L2, 0, 1], [-L3, 0, 0]]
/// assert_eq!(ss.a[2], vec![-r.observer.l[2], 0.0, 0.0]);
/// assert_eq!(ss.inputs, ["y", "u"]);
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn observer_ss(report: &DesignReport) -> StateSpace {
    let l = &report.observer.l;
    let (n, p) = (l.len(), report.p);
    let mut a = zeros(n, n);
    let mut b = zeros(n, 2);
    for i in 0..n {
        a[i][0] = -l[i];
        if i + 1 < n {
            a[i][i + 1] = 1.0;
        }
        b[i][0] = l[i];
    }
    b[p - 1][1] = 1.0;
    let mut c = zeros(n, n);
    for (i, row) in c.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    StateSpace {
        a,
        b,
        c,
        d: zeros(n, 2),
        states: names("xh", n),
        inputs: vec!["y".into(), "u".into()],
        outputs: names("xh", n),
    }
}

/// The row `K` of the linear law `v = K [xi; xih]` (`rho_c = 0`, `theta = 0`), over the plant
/// states `xi_1..xi_p` and then the estimates `xih_1..xih_{p+1}` (docs/MATH.md section 5):
/// `sigmah = a_1 y + a_2 xih_2 + ... + a_{p-1} xih_{p-1} + xih_p` (`p = 1`: `y`),
/// `v = -k2 sigmah - (a_1 xih_2 + ... + a_{p-1} xih_p) - xih_{p+1}`.
fn law_row(report: &DesignReport) -> Vec<f64> {
    let (p, c) = (report.p, &report.controller);
    let mut k = vec![0.0; 2 * p + 1];
    let xih = |i: usize| p + i - 1; // column of xih_i
    if p == 1 {
        k[0] = -c.k2;
    } else {
        k[0] = -c.k2 * c.a[0];
        for (i, &ai) in c.a.iter().enumerate().skip(1) {
            k[xih(i + 1)] -= c.k2 * ai;
        }
        k[xih(p)] -= c.k2;
        for (i, &ai) in c.a.iter().enumerate() {
            k[xih(i + 2)] -= ai;
        }
    }
    k[xih(p + 1)] -= 1.0;
    k
}

/// The closed loop's linear part: the integrator chain `xi_1..xi_p` (`xi_p' = v + Delta`) with
/// the constant-gain observer and the linear law (module docs); input the disturbance `Delta`,
/// outputs `y = xi_1` and the normalised control `v`.
///
/// ```
/// // p = 1, k2 = 2, L = (3, 2): eigenvalues -2 (the law) and -1, -2 (the observer).
/// let spec = "name = \"p1\"\np = 1\ndt = 1e-3\n[observer]\nT = 1.0\nL = [3.0, 2.0]\n\
///             [controller]\nT = 1.0\na = []\nk2 = 2.0\ntheta = 0.5";
/// let r = ftofc_design_core::design_str(spec, "p1.toml")?;
/// let ss = ftofc_design_core::linear::loop_ss(&r);
/// assert_eq!(ss.a, vec![vec![-2.0, 0.0, -1.0], vec![1.0, -3.0, 0.0], vec![2.0, -2.0, 0.0]]);
/// # Ok::<(), ftofc_design_core::Error>(())
/// ```
pub fn loop_ss(report: &DesignReport) -> StateSpace {
    let p = report.p;
    let l = &report.observer.l;
    let ns = 2 * p + 1;
    let k = law_row(report);
    let mut a = zeros(ns, ns);
    for i in 0..p - 1 {
        a[i][i + 1] = 1.0;
    }
    a[p - 1] = k.clone();
    for i in 0..=p {
        let row = &mut a[p + i];
        if i < p {
            row[p + i + 1] = 1.0;
        }
        row[0] += l[i];
        row[p] -= l[i];
        if i == p - 1 {
            for (r, ki) in row.iter_mut().zip(&k) {
                *r += ki;
            }
        }
    }
    let mut b = zeros(ns, 1);
    b[p - 1][0] = 1.0;
    let mut y = vec![0.0; ns];
    y[0] = 1.0;
    let mut states = names("x", p);
    states.extend(names("xh", p + 1));
    StateSpace {
        a,
        b,
        c: vec![y, k],
        d: zeros(2, 1),
        states,
        inputs: vec!["Delta".into()],
        outputs: vec!["y".into(), "u".into()],
    }
}
