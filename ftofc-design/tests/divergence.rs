//! Issue 11 item 5: a finite blow-up is divergence. `simulate` and `sweep` exit 1 and name the
//! time and the state that left the bound `|x| <= 1e6 (1 + |x0|)`.

mod common;
use common::{run, text};

/// Example 1 with `k2 = 1e12`: the first input is about `-(rho_c + k2) sigmah = -1e12`
/// (`sigmah = a_1 y = 1` with the observer at zero), so one Euler step of `dt = 1e-4` moves
/// `x2` from -1 to about `-1e-4 * 1e12 = -1e8`, beyond the bound `1e6 (1 + sqrt 2)`.
fn k2_spec(dir: &std::path::Path) -> std::path::PathBuf {
    let base = std::fs::read_to_string(common::root().join("specs/example1.toml")).unwrap();
    let text = base.replace("k2 = 2.0", "k2 = 1e12");
    assert_ne!(text, base);
    let path = dir.join("k2-huge.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn huge_k2_diverges_with_exit_1_naming_time_and_state() {
    let dir = tempfile::tempdir().unwrap();
    let spec = k2_spec(dir.path());
    let o = run(&["simulate", spec.to_str().unwrap(), "--allow-invalid"]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}\n{err}");
    assert!(err.contains("diverged"), "{err}");
    assert!(err.contains("plant state x2 = -1.000e8"), "{err}");
    let bound = 1e6 * (1.0 + 2f64.sqrt());
    assert!(err.contains(&format!("{bound:.3e}")), "{err}");
    assert!(err.contains("at t = 0.0001 s"), "{err}");
    assert!(!out.contains("J_x"), "no metrics of a diverged run: {out}");

    let o = run(&[
        "sweep",
        spec.to_str().unwrap(),
        "--runs",
        "2",
        "--allow-invalid",
    ]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}\n{err}");
    assert!(out.contains("2 runs, 2 diverged"), "{out}");
}
