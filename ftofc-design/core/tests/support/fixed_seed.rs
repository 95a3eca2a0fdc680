//! The proptest configuration of the spec property tests (`fuzz_spec.rs` here and the CLI's
//! `fuzz_cli.rs`): the same cases on every run, so a CI failure is reproducible.

use proptest::test_runner::{Config, RngSeed};

/// `cases` cases from a fixed seed, unless `PROPTEST_RNG_SEED` names another.
pub fn config(cases: u32) -> Config {
    let mut c = Config::with_cases(cases);
    if matches!(c.rng_seed, RngSeed::Random) {
        c.rng_seed = RngSeed::Fixed(0x5eed_f70f);
    }
    c
}
