//! The exported C is bit-identical to the generated Rust: for p = 1..8, both floats and three
//! designs per p (profiles saturated/unbounded/fixed, output limits on one or both sides, a
//! slew limit or none, b0 = 1 or not, phi = 0 or not, measured periods inside, outside and at
//! the design dt, short and long enough for both branches of expm1_small), the exported C is
//! compiled with the host `cc` under the strict flags the header names, driven through 10^5
//! samples of every entry point (`tests/c/driver.c`), and every `u`, return code and estimate
//! is compared bit for bit with the `#[ftofc]` type on the same inputs. The object file
//! references no symbol at all (no malloc, free or libm).

use ftofc_cgen::{emit, export, CFiles, CFloat, Provenance};
use ftofc_design_core::design_str;
use ftofc_runtime::{ftofc, Design, StepError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The flags of the test, as the issue and the header state them.
const CFLAGS: &[&str] = &[
    "-std=c99",
    "-pedantic",
    "-Wall",
    "-Wextra",
    "-Wconversion",
    "-Wdouble-promotion",
    "-Werror",
    "-ffp-contract=off",
    "-O2",
];

const SAMPLES: usize = 100_000;

/// One sample of the driver's input, in f64 (converted to the float type once, for both).
#[derive(Clone, Copy)]
struct Sample {
    op: u8,
    y: f64,
    r: [f64; 9],
    dt: f64,
}

/// A deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn one_in(&mut self, n: u64) -> bool {
        self.next() % n == 0
    }
}

/// The inputs: segments of ~1000 samples per entry point, a smooth `y` and `r` with noise,
/// rare NaN, infinite and huge measurements, measured periods around `[dt_min, dt_max]`
/// (a third exactly `dt`, some outside, some NaN), a rare `reset_to`.
fn samples(dt: f64, range: [f64; 2], seed: u64) -> Vec<Sample> {
    let mut rng = Rng(seed | 1);
    let mut op = 0u8;
    let mut t = 0.0;
    (0..SAMPLES)
        .map(|k| {
            if k % 997 == 0 {
                op = (rng.next() % 12) as u8;
            }
            t += dt;
            let mut y = 0.8 * (1.3 * t).sin() + 0.2 * (7.0 * t).cos() + 1e-3 * (rng.unit() - 0.5);
            if rng.one_in(500) {
                y = f64::NAN;
            } else if rng.one_in(1500) {
                y = f64::NEG_INFINITY;
            } else if rng.one_in(5000) {
                y = 1e30;
            }
            let mut r = [0.0; 9];
            for (i, ri) in r.iter_mut().enumerate() {
                let w = 0.7_f64;
                *ri = 0.5 * w.powi(i as i32) * (w * t + 0.5 * i as f64).sin();
            }
            if rng.one_in(3000) {
                r[(rng.next() % 9) as usize] = f64::NAN;
            }
            let dt_k = if rng.one_in(3) {
                dt
            } else if rng.one_in(300) {
                f64::NAN
            } else if rng.one_in(700) {
                f64::INFINITY
            } else {
                range[0] * 0.8 + rng.unit() * (range[1] * 1.2 - range[0] * 0.8)
            };
            let this_op = if rng.one_in(20_000) { 12 } else { op };
            Sample {
                op: this_op,
                y,
                r,
                dt: dt_k,
            }
        })
        .collect()
}

/// What the C driver and the Rust reference write, for the float type `F`.
trait Wire: Copy {
    fn from_f64(v: f64) -> Self;
    fn put(self, out: &mut Vec<u8>);
}

impl Wire for f64 {
    fn from_f64(v: f64) -> Self {
        v
    }
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_ne_bytes());
    }
}

impl Wire for f32 {
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_ne_bytes());
    }
}

/// The driver's stdin for `n = p + 1` in the float type `F`.
fn wire_input<F: Wire>(input: &[Sample], n: usize) -> Vec<u8> {
    let mut out = (input.len() as u32).to_ne_bytes().to_vec();
    for s in input {
        out.push(s.op);
        F::from_f64(s.y).put(&mut out);
        for r in &s.r[..n] {
            F::from_f64(*r).put(&mut out);
        }
        F::from_f64(s.dt).put(&mut out);
    }
    out
}

fn code(e: StepError) -> i32 {
    match e {
        StepError::NonFinite { .. } => -1,
        StepError::Period { .. } => -2,
        StepError::Overflow => -3,
        _ => -100,
    }
}

/// One generated type per (p, float) and its run over the samples in the driver's layout.
macro_rules! references {
    ($f:ident, $run:ident; $($name:ident = $p:tt),*) => {
        $(
            #[ftofc(p = $p, float = $f)]
            struct $name;

            impl $name {
                fn run(design: &Design, input: &[Sample]) -> Vec<u8> {
                    const N: usize = $p + 1;
                    let mut c = $name::new(design).expect("the design fits");
                    let mut out = Vec::new();
                    let cv = |v: f64| <$f as Wire>::from_f64(v);
                    for s in input {
                        let (y, dt) = (cv(s.y), cv(s.dt));
                        let mut r = [<$f as Wire>::from_f64(0.0); N];
                        for (o, v) in r.iter_mut().zip(&s.r) {
                            *o = cv(*v);
                        }
                        let checked = |res: Result<$f, StepError>| -> (i32, $f) { match res {
                            Ok(u) => (0, u),
                            Err(e) => (code(e), 0.0),
                        } };
                        let (rc, u) = match s.op {
                            0 => (0, c.step(y)),
                            1 => (0, c.step_tracking(y, r[0])),
                            2 => (0, c.step_trajectory(y, r)),
                            3 => (0, c.step_with_period(y, dt)),
                            4 => (0, c.step_tracking_with_period(y, r[0], dt)),
                            5 => (0, c.step_trajectory_with_period(y, r, dt)),
                            6 => checked(c.try_step(y)),
                            7 => checked(c.try_step_tracking(y, r[0])),
                            8 => checked(c.try_step_trajectory(y, r)),
                            9 => checked(c.try_step_with_period(y, dt)),
                            10 => checked(c.try_step_tracking_with_period(y, r[0], dt)),
                            11 => checked(c.try_step_trajectory_with_period(y, r, dt)),
                            _ => {
                                c.reset_to(y);
                                (0, 0.0)
                            }
                        };
                        out.extend_from_slice(&rc.to_ne_bytes());
                        u.put(&mut out);
                        for v in c.estimates() {
                            v.put(&mut out);
                        }
                        // The rest of the state (the generated members, private to this
                        // module), in the C struct's order.
                        for v in [c.__q_o, c.__comp_o, c.__q_c, c.__comp_c, c.__t_off] {
                            v.put(&mut out);
                        }
                        for v in [c.__k, c.__n_o, c.__n_c] {
                            out.extend_from_slice(&v.to_ne_bytes());
                        }
                    }
                    out.extend_from_slice(&c.samples().to_ne_bytes());
                    out.extend_from_slice(&c.nonfinite_count().to_ne_bytes());
                    c.last_u().put(&mut out);
                    out
                }
            }
        )*

        pub(super) fn $run(design: &Design, input: &[Sample]) -> Vec<u8> {
            match design.p() {
                $($p => $name::run(design, input),)*
                p => panic!("p = {p}"),
            }
        }
    };
}

mod single {
    use super::*;
    references!(f32, run; S1 = 1, S2 = 2, S3 = 3, S4 = 4, S5 = 5, S6 = 6, S7 = 7, S8 = 8);
}

mod double {
    use super::*;
    references!(f64, run; D1 = 1, D2 = 2, D3 = 3, D4 = 4, D5 = 5, D6 = 6, D7 = 7, D8 = 8);
}

/// The three designs per `p` (module docs).
fn spec(p: usize, config: usize) -> String {
    let bw = 4 + p;
    match config {
        0 => format!(
            "name = \"sat-p{p}\"\np = {p}\ndt = 1e-3\ndt_range = [5e-4, 2e-3]\n\
             [observer]\nT = 1.0\nbandwidth = {bw}\n\
             [controller]\nT = 2.0\nbandwidth = 2.0\nk2 = 1.5\ntheta = 3.0\nphi = 0.01\n\
             u_min = -80.0\nu_max = 80.0\ndu_max = 1e4\n"
        ),
        1 => format!(
            "name = \"unb-p{p}\"\np = {p}\nm = 1\ndt = 1e-3\n\
             [observer]\nT = 1.0\nbandwidth = {bw}\nprofile = \"unbounded\"\n\
             [controller]\nT = 2.0\nbandwidth = 1.5\nk2 = 1.0\ntheta = 2.0\nphi = 0.0\n\
             b0 = 0.5\nu_max = 50.0\nprofile = \"fixed\"\n"
        ),
        _ => format!(
            "name = \"fix-p{p}\"\np = {p}\ndt = 1e-3\ndt_range = [5e-4, 0.02]\n\
             [observer]\nT = 0.5\nbandwidth = {bw}\nprofile = \"fixed\"\n\
             [controller]\nT = 0.2\nbandwidth = 2.0\nk2 = 2.0\ntheta = 1.0\nphi = 0.1\n\
             u_min = -30.0\ndu_max = 500.0\nprofile = \"unbounded\"\n"
        ),
    }
}

/// The exported C of `spec` (through [`export`] when it passes its checks).
fn exported(text: &str, float: CFloat) -> (Design, CFiles, bool) {
    let report = design_str(text, "test.toml").expect("the spec is well-formed");
    let json = report.to_json();
    let design = Design::from_json_allow_invalid(&json).expect("a runtime design");
    let files = if report.valid {
        export(&report, float, "ctl").expect("exports")
    } else {
        emit(&design, &Provenance::of(&report, float), float, "ctl").expect("emits")
    };
    (design, files, report.valid)
}

/// Compiles `files` with the driver; asserts that the object file needs no symbol.
fn build(files: &CFiles, dir: &Path) -> PathBuf {
    std::fs::write(dir.join("ctl.h"), &files.header).unwrap();
    std::fs::write(dir.join("ctl.c"), &files.source).unwrap();
    let cc = |args: &[&str]| {
        let out = Command::new("cc")
            .args(CFLAGS)
            .args(args)
            .current_dir(dir)
            .output()
            .expect("the host has `cc`");
        assert!(
            out.status.success(),
            "cc {args:?}:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    cc(&["-c", "ctl.c", "-o", "ctl.o"]);
    let nm = Command::new("nm")
        .args(["-u", "ctl.o"])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(nm.status.success());
    let undefined = String::from_utf8_lossy(&nm.stdout).trim().to_string();
    assert!(undefined.is_empty(), "ctl.o needs symbols: {undefined}");
    let driver = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/driver.c");
    cc(&["-I.", driver.to_str().unwrap(), "ctl.o", "-o", "run"]);
    dir.join("run")
}

fn run_c(bin: &Path, input: &[u8]) -> Vec<u8> {
    let mut child = Command::new(bin)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let data = input.to_vec();
    let writer = std::thread::spawn(move || stdin.write_all(&data));
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap().unwrap();
    assert!(out.status.success(), "driver failed");
    out.stdout
}

/// The first record where the two outputs differ, for the failure message.
fn first_difference(c: &[u8], rust: &[u8], record: usize) -> String {
    let at = c
        .iter()
        .zip(rust)
        .position(|(a, b)| a != b)
        .unwrap_or(c.len().min(rust.len()));
    let k = at / record;
    let show = |b: &[u8]| {
        let r = &b[(k * record).min(b.len())..((k + 1) * record).min(b.len())];
        r.iter().map(|x| format!("{x:02x}")).collect::<String>()
    };
    format!(
        "lengths {} / {}, first differing byte {at} (sample {k}): C {} Rust {}",
        c.len(),
        rust.len(),
        show(c),
        show(rust)
    )
}

fn check(p: usize, float: CFloat, tmp: &Path) -> bool {
    let mut any_valid = false;
    for config in 0..3 {
        let text = spec(p, config);
        let (design, files, valid) = exported(&text, float);
        any_valid |= valid;
        let dir = tmp.join(format!("p{p}-{}-{config}", float.rust_name()));
        std::fs::create_dir_all(&dir).unwrap();
        let bin = build(&files, &dir);
        let input = samples(design.dt(), design.dt_range(), (p * 10 + config) as u64);
        let n = p + 1;
        let (wire, rust, size) = match float {
            CFloat::F32 => (
                wire_input::<f32>(&input, n),
                single::run(&design, &input),
                4,
            ),
            CFloat::F64 => (
                wire_input::<f64>(&input, n),
                double::run(&design, &input),
                8,
            ),
        };
        let c = run_c(&bin, &wire);
        let record = 4 + size * (n + 6) + 24;
        assert!(
            c == rust,
            "p = {p}, {}, config {config}: C and Rust differ: {}\n{text}",
            float.rust_name(),
            first_difference(&c, &rust, record)
        );
        // The comparison is not vacuous: inputs were refused with each code, and the
        // estimates moved.
        let codes: Vec<i32> = rust[..SAMPLES * record]
            .chunks(record)
            .map(|r| i32::from_ne_bytes(r[..4].try_into().unwrap()))
            .collect();
        for code in [-1, -2] {
            assert!(
                codes.contains(&code),
                "p = {p}, config {config}: no rc {code}"
            );
        }
        let mid = &rust[SAMPLES / 2 * record + 4 + size..][..size * n];
        assert!(
            mid.iter().any(|b| *b != 0),
            "p = {p}: estimates stayed zero"
        );
    }
    any_valid
}

#[test]
fn exported_c_is_bit_identical_to_the_generated_rust() {
    let tmp = std::env::temp_dir().join(format!("ftofc-cgen-{}", std::process::id()));
    let mut valid = 0;
    for p in 1..=8 {
        for float in [CFloat::F32, CFloat::F64] {
            valid += usize::from(check(p, float, &tmp));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    // Most p have a design that passes every check, exported through `export`.
    assert!(valid >= 12, "{valid}");
}
