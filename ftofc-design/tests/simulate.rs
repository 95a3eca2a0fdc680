//! `ftofc-design simulate`: CSV layout against `p`, metrics against independent computations,
//! determinism of seeded noise, and clear errors (exit 2, nothing written).

mod common;
use common::{root, run, text};
use std::path::{Path, PathBuf};

/// A chain spec of relative degree `p` with all observer poles at -3 and a short horizon.
fn chain_spec(p: usize, plant: &str) -> String {
    let a = if p > 1 {
        "bandwidth = 1.0".to_string()
    } else {
        String::new()
    };
    format!(
        "name = \"chain{p}\"\np = {p}\ndt = 1e-3\n[observer]\nT = 2.0\nbandwidth = 3.0\n\
         [controller]\nT = 1.0\n{a}\nk2 = 1.0\ntheta = 0.5\nphi = 0.2\n[plant]\n{plant}\n"
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let s = std::fs::read_to_string(path).unwrap();
    let mut lines = s.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The value printed after `name = ` (first number).
fn printed(out: &str, name: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with(&format!("{name} = ")))
        .unwrap_or_else(|| panic!("no {name} in {out}"));
    line[name.len() + 3..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

fn sums_in(out: &str, name: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with(&format!("{name} = ")))
        .unwrap();
    let tail = line.split("sum over samples").nth(1).unwrap();
    tail.trim().trim_end_matches(')').parse().unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn csv_columns_follow_p_and_every() {
    let dir = tempfile::tempdir().unwrap();
    for p in [1usize, 2, 3] {
        let x0: Vec<String> = (0..p).map(|i| format!("{}.0", i + 1)).collect();
        let plant = format!(
            "model = \"chain\"\nx0 = [{}]\nt_final = 0.05\ndisturbance = \"example1\"",
            x0.join(", ")
        );
        let spec = write(dir.path(), &format!("p{p}.toml"), &chain_spec(p, &plant));
        let out = dir.path().join(format!("p{p}.csv"));
        let o = run(&[
            "simulate",
            spec.to_str().unwrap(),
            "--csv",
            out.to_str().unwrap(),
            "--every",
            "7",
        ]);
        let (so, se) = text(&o);
        assert_eq!(o.status.code(), Some(0), "{so}{se}");
        let (header, rows) = csv(&out);
        let mut want = vec!["t".to_string(), "y".into(), "u".into()];
        want.extend((1..=p).map(|i| format!("x{i}")));
        want.extend((1..=p + 1).map(|i| format!("xh{i}")));
        assert_eq!(&header[..want.len()], &want[..], "p = {p}");
        // 50 samples, one row every 7 steps: k = 0, 7, ..., 49.
        assert_eq!(rows.len(), 8, "p = {p}");
        assert!(rows.iter().all(|r| r.len() == header.len()));
        assert_eq!(rows[1][0], 7.0 * 1e-3);
        // Row 0: the plant state is x0, the observer starts at zero, y = x1.
        assert_eq!(rows[0][3], 1.0);
        assert_eq!(rows[0][1], 1.0);
        assert!(rows[0][3 + p..3 + 2 * p + 1].iter().all(|&v| v == 0.0));
    }
}

#[test]
fn zero_state_without_disturbance_is_the_analytic_zero_run() {
    // x0 = 0, d = 0, xih(0) = 0: y = 0, sigmah = 0, sgn(0) = 0, so u = 0 and nothing moves.
    let dir = tempfile::tempdir().unwrap();
    let spec = write(
        dir.path(),
        "z.toml",
        &chain_spec(2, "model = \"chain\"\nx0 = [0.0, 0.0]\nt_final = 0.1"),
    );
    let o = run(&["simulate", spec.to_str().unwrap()]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    for j in ["J_x", "J_u", "J_e"] {
        assert_eq!(printed(&out, j), 0.0, "{out}");
    }
    assert!(
        out.contains(
            "observer convergence time (|e_i| <= 0.05, held over the last 10 % of the run): 0.0000 s"
        ),
        "{out}"
    );
    // y(0) = 0: no step to settle from; nothing moves, so nothing saturates.
    assert!(out.contains("settling time (2 %): not applicable"), "{out}");
    assert!(out.contains("peak |u_plant|: 0.000000e0"), "{out}");
    assert!(out.contains("saturated: 0.00 %"), "{out}");
    assert!(out.contains("100 samples"), "{out}");
}

/// Example 1 equations written out from docs/MATH.md sections 2, 4, 5 (not the generated code), with the
/// gain polynomials of the design document; returns (J_x, J_u, J_e, x(t_f)).
fn reference_example1(
    doc: &serde_json::Value,
    x0: [f64; 2],
    steps: usize,
) -> (f64, f64, f64, [f64; 2]) {
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    let dt = f(&doc["dt"]);
    let (t_o, t_c) = (f(&doc["observer"]["T"]), f(&doc["controller"]["T"]));
    let l: Vec<f64> = doc["observer"]["L"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    let polys: Vec<Vec<f64>> = doc["observer"]["gain_polynomials"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_array().unwrap().iter().map(f).collect())
        .collect();
    let a1 = f(&doc["controller"]["a"][0]);
    let (k2, theta, phi) = (
        f(&doc["controller"]["k2"]),
        f(&doc["controller"]["theta"]),
        f(&doc["controller"]["phi"]),
    );
    let (mut x, mut xh) = (x0, [0.0f64; 3]);
    let (mut jx, mut ju, mut je) = (0.0, 0.0, 0.0);
    for k in 0..steps {
        let t = k as f64 * dt;
        let d = 0.5 * (t.sin() + t.cos());
        let y = x[0];
        let mu = |t: f64, tt: f64| 0.5 * (1.0 + (t / tt).exp());
        let g: Vec<f64> = if t < t_o {
            let xx = 1.0 / mu(t, t_o);
            polys
                .iter()
                .map(|c| c.iter().rev().fold(0.0, |acc, ci| acc * xx + ci))
                .collect()
        } else {
            l.clone()
        };
        let rho = if t < t_c {
            (1.0 - 0.5 / mu(t, t_c)) / t_c
        } else {
            0.0
        };
        let s = xh[1] + a1 * y;
        let sw = (s / phi).clamp(-1.0, 1.0);
        let u = -(rho + k2) * s - a1 * xh[1] - xh[2] - theta * sw;
        let e = [x[0] - xh[0], x[1] - xh[1], d - xh[2]];
        jx += (x[0] * x[0] + x[1] * x[1]) * dt;
        ju += u * u * dt;
        je += e.iter().map(|v| v * v).sum::<f64>() * dt;
        let ey = y - xh[0];
        xh = [
            xh[0] + dt * (xh[1] + g[0] * ey),
            xh[1] + dt * (xh[2] + u + g[1] * ey),
            xh[2] + dt * g[2] * ey,
        ];
        x = [x[0] + dt * x[1], x[1] + dt * (u + d)];
    }
    (jx, ju, je, x)
}

#[test]
fn metrics_and_trajectory_match_an_independent_loop_of_the_spec_equations() {
    let dir = tempfile::tempdir().unwrap();
    // Example 1 with a boundary layer (phi > 0) so the law is continuous and rounding
    // differences cannot flip a sign; t_f < T so both gain regimes are the transient one.
    let spec_text =
        "name = \"ex1-phi\"\np = 2\ndt = 1e-3\n[observer]\nT = 5.0\npoles = [-2.0, -3.0, -4.0]\n\
        [controller]\nT = 5.0\na = [1.0]\nk2 = 2.0\ntheta = 25.0\nphi = 0.5\n\
        [plant]\nmodel = \"chain\"\nx0 = [1.0, -1.0]\nt_final = 2.0\ndisturbance = \"example1\"\n";
    let spec = write(dir.path(), "e.toml", spec_text);
    let json = run(&["design", spec.to_str().unwrap(), "--json"]);
    assert_eq!(json.status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let (jx, ju, je, xf) = reference_example1(&doc, [1.0, -1.0], 2000);
    let out_csv = dir.path().join("e.csv");
    let o = run(&[
        "simulate",
        spec.to_str().unwrap(),
        "--csv",
        out_csv.to_str().unwrap(),
    ]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    assert!(rel(printed(&out, "J_x"), jx) < 1e-6, "{out} vs {jx}");
    assert!(rel(printed(&out, "J_u"), ju) < 1e-6, "{out} vs {ju}");
    assert!(rel(printed(&out, "J_e"), je) < 1e-6, "{out} vs {je}");
    // The plain sums are the integrals divided by dt.
    assert!(rel(sums_in(&out, "J_x"), jx / 1e-3) < 1e-6);
    let (_, rows) = csv(&out_csv);
    assert_eq!(rows.len(), 2000);
    // Last row is sample k = 1999: step the reference one sample less.
    let (_, _, _, x_last) = reference_example1(&doc, [1.0, -1.0], 1999);
    assert!((rows[1999][3] - x_last[0]).abs() < 1e-9 && (rows[1999][4] - x_last[1]).abs() < 1e-9);
    assert!(xf[0].is_finite());
    // J_x from the CSV rows (every sample recorded) agrees with the printed integral.
    let jx_csv: f64 = rows
        .iter()
        .map(|r| (r[3] * r[3] + r[4] * r[4]) * 1e-3)
        .sum();
    assert!(rel(jx_csv, jx) < 1e-9);
}

#[test]
fn seeded_noise_is_deterministic_and_the_seed_matters() {
    let dir = tempfile::tempdir().unwrap();
    let mk = |seed: u64| {
        let plant = format!(
            "model = \"chain\"\nx0 = [1.0, -1.0]\nt_final = 0.2\ndisturbance = \"example1\"\n\
             noise = {{ kind = \"band_limited_white\", power = 1e-6, sample_time = 1e-2, seed = {seed} }}"
        );
        write(dir.path(), &format!("n{seed}.toml"), &chain_spec(2, &plant))
    };
    let go = |spec: &Path, name: &str| {
        let out = dir.path().join(name);
        let o = run(&[
            "simulate",
            spec.to_str().unwrap(),
            "--csv",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{:?}", text(&o));
        (
            std::fs::read(&out).unwrap(),
            String::from_utf8(o.stdout).unwrap(),
        )
    };
    let s1 = mk(1);
    let (a, out_a) = go(&s1, "a.csv");
    let (b, out_b) = go(&s1, "b.csv");
    assert_eq!(a, b);
    let metrics = |o: &str| {
        o.lines()
            .filter(|l| !l.starts_with("wrote"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(metrics(&out_a), metrics(&out_b));
    let (c, _) = go(&mk(2), "c.csv");
    assert_ne!(a, c);
    // y = x1 + n: the noise is visible in y - x1, held for 10 samples, variance power / Ts = 1e-4.
    let (_, rows) = csv(&dir.path().join("a.csv"));
    let n: Vec<f64> = rows.iter().map(|r| r[1] - r[3]).collect();
    assert!(n.iter().any(|v| v.abs() > 0.0));
    assert_eq!(n[0], n[9]);
}

fn expect_bad(spec_text: &str, field: &str) {
    let dir = tempfile::tempdir().unwrap();
    let spec = write(dir.path(), "bad.toml", spec_text);
    let out = dir.path().join("out.csv");
    let o = run(&[
        "simulate",
        spec.to_str().unwrap(),
        "--csv",
        out.to_str().unwrap(),
    ]);
    let (so, se) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{so}{se}");
    assert!(se.contains(field), "expected `{field}` in: {se}");
    assert!(!out.exists(), "nothing may be written on error");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left"
    );
}

#[test]
fn clear_errors_name_the_field_and_exit_2() {
    expect_bad(
        &chain_spec(2, "model = \"pendulum\"\nx0 = [1.0, 0.0]\nt_final = 1.0"),
        "plant.model",
    );
    expect_bad(
        &chain_spec(
            2,
            "model = \"chain\"\nx0 = [1.0, 0.0]\nt_final = 1.0\ndisturbance = \"wind\"",
        ),
        "plant.disturbance",
    );
    expect_bad(
        &chain_spec(2, "model = \"chain\"\nx0 = [1.0, 0.0, 3.0]\nt_final = 1.0"),
        "plant.x0",
    );
    expect_bad(
        &chain_spec(2, "model = \"manipulator\"\nx0 = [1.0]\nt_final = 1.0"),
        "plant.x0",
    );
    let no_plant = chain_spec(2, "").replace("[plant]\n", "");
    expect_bad(&no_plant, "plant");
    let o = run(&["simulate", "specs/example1.toml", "--tol", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("--tol"));
    let o = run(&["simulate", "specs/example1.toml", "--every", "0"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn gains_failing_a_check_need_allow_invalid() {
    let dir = tempfile::tempdir().unwrap();
    let text_ = std::fs::read_to_string(root().join("specs/paper/example1-printed.toml"))
        .unwrap()
        .replace("t_final = 10.0", "t_final = 0.01");
    let spec = write(dir.path(), "printed.toml", &text_);
    let out = dir.path().join("p.csv");
    let o = run(&[
        "simulate",
        spec.to_str().unwrap(),
        "--csv",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{:?}", text(&o));
    assert!(text(&o).1.contains("Remark 4"));
    assert!(!out.exists());
    let o = run(&[
        "simulate",
        spec.to_str().unwrap(),
        "--csv",
        out.to_str().unwrap(),
        "--allow-invalid",
    ]);
    assert_eq!(o.status.code(), Some(0), "{:?}", text(&o));
    assert!(out.exists());
}

/// The sweep's gain draw scales the plant's true gain `plant.b0`, not the controller's
/// nominal `b0`: with `plant.b0 = 1.5`, factor 1 is the spec's own plant and factor 2 is
/// `b = 3`.
#[test]
fn sweep_gain_factor_scales_the_plants_true_gain() {
    use ftofc_sim::scenario::{Overrides, Scenario};
    use ftofc_sim::Chain;
    let text = chain_spec(
        2,
        "model = \"chain\"\nx0 = [1.0, 0.0]\nt_final = 0.01\nb0 = 1.5",
    );
    let spec = ftofc_design_core::parse_spec(&text, "b.toml").unwrap();
    let gain = |f: Option<f64>| {
        let ov = Overrides {
            uncertainty: f,
            ..Overrides::default()
        };
        let plant = Scenario::new(&spec, &ov).unwrap().plant;
        match plant.as_any().downcast_ref::<Chain>() {
            Some(c) => c.true_gain(),
            None => panic!("{plant:?}"),
        }
    };
    assert_eq!(gain(None), 1.5);
    assert_eq!(gain(Some(1.0)), 1.5);
    assert_eq!(gain(Some(2.0)), 3.0);
}

/// `--float f32`: the `f32` observer runs beside the run, so its line counts every sample
/// (`t_final / dt`), the measured drift is positive and within the printed bound, and it does
/// not depend on what is recorded (`--every`, `--csv`): nothing is re-run or replayed.
#[test]
fn float_f32_measures_beside_the_run_whatever_is_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("specs/example1.toml")).unwrap();
    let short = base.replace("t_final = 10.0", "t_final = 0.5");
    assert_ne!(short, base, "example1.toml's t_final moved");
    let spec = write(dir.path(), "short.toml", &short);
    let spec = spec.to_str().unwrap();
    let line = |args: &[&str]| {
        let o = run(&[&["simulate", spec, "--float", "f32"], args].concat());
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(0), "{err}");
        out.lines()
            .find(|l| l.starts_with("f32 deviation"))
            .unwrap_or_else(|| panic!("no f32 line in {out}"))
            .to_string()
    };
    let plain = line(&[]);
    let csv_path = dir.path().join("run.csv");
    let sparse = line(&["--every", "7", "--csv", csv_path.to_str().unwrap()]);
    assert_eq!(plain, sparse);
    assert!(plain.contains(", 5000 samples,"), "{plain}");
    let num = |key: &str| -> f64 {
        let tail = plain.split(key).nth(1).unwrap_or_else(|| panic!("{plain}"));
        let v: String = tail
            .chars()
            .take_while(|c| c.is_ascii_digit() || "+-.e".contains(*c))
            .collect();
        v.parse().unwrap()
    };
    let (measured, bound) = (num("measured "), num("(bound "));
    assert!(measured > 0.0 && measured <= bound, "{plain}");
}

/// Every printed line but `wrote ...` of `simulate SPEC --csv FILE --every N` (with `--float
/// f32`), and the CSV's rows.
fn simulate_lines(spec: &str, dir: &Path, every: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let path = dir.join(format!("every{every}.csv"));
    let o = run(&[
        "simulate",
        spec,
        "--float",
        "f32",
        "--csv",
        path.to_str().unwrap(),
        "--every",
        every,
    ]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{out}{err}");
    let lines = out
        .lines()
        .filter(|l| !l.starts_with("wrote "))
        .map(String::from)
        .collect();
    (lines, csv(&path).1)
}

/// The text after `prefix` in the line starting with it, up to `until`.
fn field<'a>(lines: &'a [String], prefix: &str, until: &str) -> &'a str {
    let line = lines
        .iter()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no `{prefix}` in {lines:#?}"));
    let tail = &line[prefix.len()..];
    &tail[..tail.find(until).unwrap_or(tail.len())]
}

/// The printed metrics accumulate per sample: `--every 100000` (one row, t = 0) prints the
/// same lines as `--every 1`; and they equal an independent computation from every recorded
/// row of the `--every 1` CSV (Example 1: a chain, `y = x1`, no noise, no limits, `a_1 = 1`,
/// `b0 = 1`, `dt = 1e-4`, 100 000 samples).
#[test]
fn printed_metrics_do_not_depend_on_every_and_match_the_full_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let spec = "specs/example1.toml";
    let (lines, rows) = simulate_lines(spec, dir.path(), "1");
    let (sparse, one) = simulate_lines(spec, dir.path(), "100000");
    assert_eq!(one.len(), 1);
    assert_eq!(lines, sparse);
    let (n, dt, tol) = (rows.len(), 1e-4, 0.05);
    assert_eq!(n, 100_000);
    let col = |j: usize| rows.iter().map(move |r| r[j]);
    let sum = |f: &dyn Fn(&[f64]) -> f64| rows.iter().map(|r| f(r)).sum::<f64>();
    // Columns: t, y, u, x1, x2, xh1, xh2, xh3, e1, e2, e3.
    let jx = sum(&|r| r[3] * r[3] + r[4] * r[4]) * dt;
    let ju = sum(&|r| r[2] * r[2]) * dt;
    let je = sum(&|r| r[8] * r[8] + r[9] * r[9] + r[10] * r[10]) * dt;
    let num = |s: &str| -> f64 { s.trim().parse().unwrap() };
    assert!(rel(num(field(&lines, "J_x = ", " ")), jx) < 1e-6, "{jx}");
    assert!(rel(num(field(&lines, "J_u = ", " ")), ju) < 1e-6, "{ju}");
    assert!(rel(num(field(&lines, "J_e = ", " ")), je) < 1e-6, "{je}");
    let peak_u = col(2).fold(0.0f64, |m, u| m.max(u.abs()));
    assert_eq!(
        num(field(&lines, "peak |u| = ", "\n")),
        peak_u_printed(peak_u)
    );
    // Convergence: the sample after the last one with some |e_i| > tol, held >= 10 % of N dt.
    let t_end = n as f64 * dt;
    let last_out = rows
        .iter()
        .rposition(|r| r[8..11].iter().any(|e| e.abs() > tol));
    let t0 = last_out.map_or(0.0, |k| rows.get(k + 1).map_or(t_end, |r| r[0]));
    let conv = if t_end - t0 >= 0.1 * t_end * (1.0 - 1e-12) {
        format!("{t0:.4} s")
    } else {
        "not reached".into()
    };
    assert_eq!(
        field(
            &lines,
            "observer convergence time (|e_i| <= 0.05, held over the last 10 % of the run): ",
            "\n"
        ),
        conv
    );
    // The last 10 % of the samples.
    let window = &rows[n - n.div_ceil(10)..];
    let max_abs = |f: &dyn Fn(&[f64]) -> f64| window.iter().fold(0.0f64, |m, r| m.max(f(r).abs()));
    let sigma = max_abs(&|r| r[4] + 1.0 * r[3]); // x2 + a1 x1 (the chain's xi = x)
    let sigmah = max_abs(&|r| r[6] + 1.0 * r[1]); // xih2 + a1 y
    assert_eq!(
        field(&lines, "band of sigma: measured ", " "),
        format!("{sigma:.3e}")
    );
    assert_eq!(
        field(&lines, "band of sigmah: measured ", " "),
        format!("{sigmah:.3e}")
    );
    assert!(
        sigmah < 1e-2,
        "the switching variable is in its band: {sigmah}"
    );
    // Response of y = x1: settling (2 % of |y(0)|, held over the last 10 %), overshoot, final.
    let y0 = rows[0][1];
    let band = 0.02 * y0.abs();
    let last_outside = rows.iter().rposition(|r| r[1].abs() > band);
    let ts = match last_outside {
        None => Some(0.0),
        Some(k) => rows.get(k + 1).map(|r| r[0]),
    };
    let settle = match ts.filter(|ts| t_end - ts >= 0.1 * t_end * (1.0 - 1e-12)) {
        Some(ts) => format!("{ts:.4} s"),
        None => "not reached".into(),
    };
    assert_eq!(field(&lines, "settling time (2 %): ", " ("), settle);
    let excursion = col(1).fold(0.0f64, |m, y| m.max(-y * y0.signum()));
    assert_eq!(
        field(&lines, "overshoot: ", " %"),
        format!("{:.2}", 100.0 * excursion / y0.abs())
    );
    let final_max = max_abs(&|r| r[1]);
    let final_mean = window.iter().map(|r| r[1]).sum::<f64>() / window.len() as f64;
    assert_eq!(
        field(&lines, "final error: ", " over"),
        format!("max |y| = {final_max:.3e}, mean y = {final_mean:.3e}")
    );
}

/// `peak |u|` as printed (`{:.6e}`), parsed back.
fn peak_u_printed(v: f64) -> f64 {
    format!("{v:.6e}").parse().unwrap()
}
