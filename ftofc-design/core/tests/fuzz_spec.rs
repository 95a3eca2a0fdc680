//! Property test over the spec space (issue 11 item 1): random `p`, `m`, `dt`, `T`, gains
//! (bandwidth, `L`/`a` coefficients or poles), `k2`, `theta`, `phi`, with extreme magnitudes
//! (denormals, 1e300, negatives, zero, `nan`/`inf` text), run through `parse_spec` + `design`.
//! Each case must terminate (a watchdog thread fails the test after a generous minute: a
//! guard against an unbounded iteration, not a speed assertion) and keep the error contract:
//! `Ok`, or an error of the bad-input class (exit code 2) whose `Invalid` form names a field.
//! The committed seeds in `tests/fuzz-seeds/` (specs that used to spin forever) are replayed
//! first, and those in `tests/fuzz-seeds/slow/` (valid specs that once took minutes).
//! The generated cases are the same on every run (a fixed proptest seed, so a CI failure is
//! reproducible); `PROPTEST_RNG_SEED=<u64>` draws others.

use ftofc_design_core::{design, parse_spec, Error};
use proptest::prelude::*;
#[path = "support/fixed_seed.rs"]
mod fixed_seed;
use std::sync::mpsc;
use std::time::Duration;

/// Far above any case's run time in a debug build; reaching it means a non-terminating case.
const WATCHDOG: Duration = Duration::from_secs(120);

/// Parses and designs `text` on a worker thread; panics if it does not finish under the
/// watchdog, or if the result breaks the contract. Returns a short outcome label.
fn run_case(text: String) -> &'static str {
    let (tx, rx) = mpsc::channel();
    let shown = text.clone();
    std::thread::spawn(move || {
        let outcome = parse_spec(&text, "<fuzz>").and_then(|s| design(&s));
        let _ = tx.send(outcome);
    });
    let outcome = rx
        .recv_timeout(WATCHDOG)
        .unwrap_or_else(|_| panic!("no result within {WATCHDOG:?} (unbounded work?) for\n{shown}"));
    match outcome {
        Ok(r) => {
            if r.valid {
                "valid"
            } else {
                "check failed"
            }
        }
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "{e}\n{shown}");
            let msg = e.to_string();
            assert!(msg.len() < 2000, "an error echoes too much: {msg}");
            if let Error::Invalid { field, rule, .. } = &e {
                assert!(!field.is_empty() && !rule.is_empty(), "{e}\n{shown}");
            }
            if let Error::Numeric { what, .. } = &e {
                // A numeric failure names the check it happened in.
                assert!(
                    ["A_o Hurwitz:", "A_t Hurwitz:", "Euler discretization:"]
                        .iter()
                        .any(|c| what.starts_with(c))
                        || !what.contains("eigenvalue computation failed"),
                    "{e}\n{shown}"
                );
            }
            "error"
        }
    }
}

/// A float as TOML text: ordinary, tiny, subnormal, huge, negative, zero and non-finite.
fn num() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-6.0f64..3.0).prop_map(|e| format!("{:e}", 10f64.powf(e))),
        1 => prop::sample::select(vec![
            "0.0", "-1.0", "1e-300", "1e-310", "5e-324", "1e300", "-1e300", "nan", "inf",
            "-inf", "1e-9", "1e-12", "4.9e-324",
        ])
        .prop_map(str::to_string),
    ]
}

/// A time: mostly small-but-sane, sometimes extreme.
fn time() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => (-4.0f64..1.0).prop_map(|e| format!("{:e}", 10f64.powf(e))),
        2 => (0.5f64..5.0).prop_map(|t| format!("{t}")),
        2 => num(),
    ]
}

/// The gains of a table with `count` coefficients named `coeff`.
fn gains(coeff: &'static str, count: usize) -> impl Strategy<Value = String> {
    prop_oneof![
        num().prop_map(|b| format!("bandwidth = {b}")),
        (1.0f64..20.0).prop_map(|b| format!("bandwidth = {b}")),
        prop::collection::vec(num(), count..=count)
            .prop_map(move |v| format!("{coeff} = [{}]", v.join(", "))),
        prop::collection::vec((-3.0f64..3.0).prop_map(|e| -(10f64.powf(e))), count..=count)
            .prop_map(|v| {
                let v: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
                format!("poles = [{}]", v.join(", "))
            }),
    ]
}

prop_compose! {
    /// A whole spec as TOML text (sometimes with `p` or `m` out of range).
    fn spec_text()(p in prop_oneof![9 => 1usize..=8, 1 => Just(9usize)], m in prop_oneof![3 => 0usize..=3, 1 => 0usize..=40])
        (p in Just(p), m in Just(m), dt in prop_oneof![2 => Just("1e-4".to_string()), 1 => time()], t_o in time(), t_c in time(),
         obs in gains("L", p + 1), ctl in gains("a", p.saturating_sub(1).max(1)),
         k2 in num(), theta in prop_oneof![2 => Just("30.0".to_string()), 1 => num()], phi in num()) -> String {
        format!(
            "name = \"fuzz\"\np = {p}\nm = {m}\ndt = {dt}\n[observer]\nT = {t_o}\n{obs}\n\
             [controller]\nT = {t_c}\n{ctl}\nk2 = {k2}\ntheta = {theta}\nphi = {phi}\n"
        )
    }
}

/// The `.toml` seeds in `tests/fuzz-seeds/` + `sub` (path, text), sorted.
fn seeds(sub: &str) -> Vec<(String, String)> {
    let dir = format!("{}/../../tests/fuzz-seeds{sub}", env!("CARGO_MANIFEST_DIR"));
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .expect("tests/fuzz-seeds exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn committed_seeds_terminate_with_a_named_error_or_a_report() {
    let seeds = seeds("");
    assert!(seeds.len() >= 10, "{} seeds", seeds.len());
    for (path, text) in seeds {
        let outcome = run_case(text);
        // Every committed seed is out of the meaningful range: refused naming a field.
        assert_eq!(outcome, "error", "{path}");
    }
}

#[test]
fn slow_seeds_terminate_with_a_verdict() {
    let seeds = seeds("/slow");
    assert!(seeds.len() >= 3, "{} seeds", seeds.len());
    for (path, text) in seeds {
        // In range, so a report; each fails some check (Remark 4 or Corollary 1 among them).
        assert_eq!(run_case(text), "check failed", "{path}");
    }
}

proptest! {
    #![proptest_config(fixed_seed::config(64))]

    #[test]
    fn any_spec_terminates_and_keeps_the_error_contract(text in spec_text()) {
        let o = run_case(text);
        if std::env::var_os("FUZZ_SHOW").is_some() {
            eprintln!("outcome: {o}");
        }
    }
}
