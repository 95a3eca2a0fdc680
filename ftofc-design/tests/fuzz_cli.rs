//! The CLI end of the spec property test (issue 11 item 1; the library end, with the spec
//! generator over extreme values, is `ftofc-design-core/tests/fuzz_spec.rs`): the committed
//! seeds in `tests/fuzz-seeds/` and a few generated specs through `ftofc-design check`, each
//! under a generous watchdog (a guard against unbounded work, not a speed assertion), must exit
//! 0, 1 or 2 and never panic.

mod common;
use proptest::prelude::*;
#[path = "../core/tests/support/fixed_seed.rs"]
mod fixed_seed;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const WATCHDOG: Duration = Duration::from_secs(120);

/// Runs `check SPEC` and returns its exit code; kills it and panics past the watchdog.
fn check(spec: &Path) -> i32 {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ftofc-design"))
        .arg("check")
        .arg(spec)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let err = std::io::read_to_string(child.stderr.take().unwrap()).unwrap();
            assert!(!err.contains("panicked"), "{}: {err}", spec.display());
            let code = status.code().expect("exited, not killed by a signal");
            assert!(
                (0..=2).contains(&code),
                "{}: exit {code}: {err}",
                spec.display()
            );
            return code;
        }
        if start.elapsed() > WATCHDOG {
            let _ = child.kill();
            panic!(
                "{}: check did not finish within {WATCHDOG:?}",
                spec.display()
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn committed_seeds_exit_2_through_the_cli() {
    let dir = common::root().join("tests/fuzz-seeds");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            assert_eq!(check(&p), 2, "{}", p.display());
            n += 1;
        }
    }
    assert!(n >= 10, "{n} seeds");
}

fn extreme() -> impl Strategy<Value = String> {
    prop_oneof![
        (-5.0f64..1.0).prop_map(|e| format!("{:e}", 10f64.powf(e))),
        prop::sample::select(vec!["1e-310", "1e-300", "1e300", "nan", "-1.0", "0.0"])
            .prop_map(str::to_string),
    ]
}

proptest! {
    #![proptest_config(fixed_seed::config(8))]

    #[test]
    fn generated_specs_keep_the_exit_contract(
        p in 1usize..=8, m in 0usize..=32, dt in extreme(), t in extreme(), bw in extreme()
    ) {
        let dir = tempfile::tempdir().unwrap();
        let spec = dir.path().join("fuzz.toml");
        std::fs::write(&spec, format!(
            "name = \"fuzz\"\np = {p}\nm = {m}\ndt = {dt}\n[observer]\nT = {t}\nbandwidth = {bw}\n\
             [controller]\nT = 1.0\nbandwidth = 2.0\nk2 = 1.5\ntheta = 30.0\nphi = 0.01\n"
        )).unwrap();
        check(&spec);
    }
}
