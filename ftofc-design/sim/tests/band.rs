//! The band of `sigma` and `sigmah` the harness accumulates per sample, against a recomputation
//! from every recorded row (`sigma` from `xi = xih + e`, `sigmah` from `y` and `xih`, both in
//! error coordinates), and its independence of the recording.

use ftofc_sim::band::Surface;
use ftofc_sim::scenario::{Overrides, Scenario};
use ftofc_sim::{ReferenceSignal, SimResult};
use std::path::Path;

fn scenario(spec: &str, t_final: f64) -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join(spec)).unwrap();
    let spec = ftofc_design_core::parse_spec(&text, spec).unwrap();
    let mut sc = Scenario::new(&spec, &Overrides::default()).unwrap();
    sc.config.t_final = t_final;
    sc.config.surface = Surface::new(&sc.report.controller.a);
    sc
}

fn run(sc: &mut Scenario, every: usize) -> SimResult {
    sc.config.record_every = every;
    sc.run("test").unwrap()
}

/// `(max |sigma|, max |sigmah|)` over the last `ceil(N / 10)` of the `N` rows, recomputed from
/// the columns, the reference's derivatives `r` subtracted when given (estimates of the plant's
/// own output).
fn from_rows(r: &SimResult, a: &[f64], reference: Option<ReferenceSignal>) -> (f64, f64) {
    let tr = &r.trajectory;
    let (nx, n) = (tr.state_dim(), tr.order());
    let p = n - 1;
    let rows = tr.len();
    let first = rows - rows.div_ceil(10);
    let (mut s_max, mut sh_max) = (0.0f64, 0.0f64);
    for k in first..rows {
        let row = tr.row(k);
        let mut rv = vec![0.0; n];
        if let Some(sig) = reference {
            sig.write(row[0], &mut rv);
        }
        let xh: Vec<f64> = (0..n).map(|i| row[3 + nx + i] - rv[i]).collect();
        let xi: Vec<f64> = (0..n)
            .map(|i| row[3 + nx + i] + row[3 + nx + n + i] - rv[i])
            .collect();
        let surface = |first: f64, v: &[f64]| {
            if p == 1 {
                return first;
            }
            v[p - 1] + a[0] * first + (1..p - 1).map(|i| a[i] * v[i]).sum::<f64>()
        };
        s_max = s_max.max(surface(xi[0], &xi).abs());
        sh_max = sh_max.max(surface(row[1], &xh).abs());
    }
    (s_max, sh_max)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-12)
}

#[test]
fn the_band_is_the_rows_maxima_and_independent_of_the_recording() {
    for (spec, reference) in [
        ("specs/example1.toml", None),
        // The manipulator tracks cos t; the generated controller's estimates are the plant's own.
        ("specs/example2.toml", Some(ReferenceSignal::Cos)),
        ("specs/example3.toml", None),
    ] {
        let mut sc = scenario(spec, 3.0);
        let a = sc.report.controller.a.clone();
        let full = run(&mut sc, 1);
        let band = full.band.unwrap_or_else(|| panic!("{spec}: no band"));
        let (sigma, sigmah) = from_rows(&full, &a, reference);
        assert!(close(band.sigma, sigma), "{spec}: {band:?} vs {sigma}");
        assert!(close(band.sigmah, sigmah), "{spec}: {band:?} vs {sigmah}");
        assert_eq!(band.samples, full.trajectory.len().div_ceil(10), "{spec}");
        // With one row in 10^6 recorded (only t = 0), everything but the trajectory agrees.
        let sparse = run(&mut sc, 1_000_000);
        assert_eq!(sparse.trajectory.len(), 1);
        assert_eq!(sparse.band, full.band, "{spec}");
        assert_eq!(sparse.metrics, full.metrics, "{spec}");
        assert_eq!(sparse.summary, full.summary, "{spec}");
    }
}

/// Without a surface no band is measured (the sweep's runs pay nothing for it).
#[test]
fn no_surface_no_band() {
    let mut sc = scenario("specs/example1.toml", 0.1);
    sc.config.surface = None;
    assert!(run(&mut sc, 1).band.is_none());
}
