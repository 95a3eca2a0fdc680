//! `[sweep] dt_jitter` (issue 14): a jittered run steps the generated code with the drawn
//! periods, its gains follow the exact `mu(t_k) = (1 + e^{t_k / T}) / 2` at the *accumulated*
//! time (checked against the design library's dense gains and a hand-written law, both by
//! `exp`), and Example 1 with jitter stays within a stated tolerance of the fixed-period run.

use ftofc_design_core::{dense_gains, parse_spec, Spec};
use ftofc_sim::generated::{ClosedLoop, Ftofc2};
use ftofc_sim::scenario::{Overrides, Scenario};
use ftofc_sim::sweep::draw;
use ftofc_sim::{simulate, OutputFeedback};

/// Short transients (`T_o = 0.4`, `T_c = 0.3`), boundary layer `phi > 0` (no `sgn` ties),
/// periods jittered by +-40 % inside `dt_range`.
const SHORT: &str = "name = \"jitter\"\np = 2\nm = 0\ndt = 1e-3\ndt_range = [5e-4, 2e-3]\n\
    [observer]\nT = 0.4\nw = 1.0\npoles = [-4.0, -5.0, -6.0]\n\
    [controller]\nT = 0.3\nw = 1.0\na = [2.0]\nk2 = 2.0\ntheta = 0.5\nphi = 0.05\n\
    [plant]\nmodel = \"chain\"\nx0 = [1.0, -1.0]\nt_final = 1.5\ndisturbance = \"example1\"\n\
    [sweep]\ndt_jitter = 0.4\n";

/// One sample as the harness gave it to the controller.
struct Sample {
    y: f64,
    h: f64,
    xh: [f64; 3],
    u: f64,
}

/// The generated controller, recording what the harness passes it.
struct Recorder {
    inner: ClosedLoop<Ftofc2>,
    log: Vec<Sample>,
}

impl OutputFeedback for Recorder {
    fn step(&mut self, _y: f64) -> f64 {
        panic!("a jittered run must step with the sample's period")
    }
    fn step_with_period(&mut self, y: f64, h: f64) -> f64 {
        let mut xh = [0.0; 3];
        self.inner.estimates(&mut xh);
        let u = self.inner.step_with_period(y, h);
        self.log.push(Sample { y, h, xh, u });
        u
    }
    fn estimates(&self, out: &mut [f64]) {
        self.inner.estimates(out)
    }
    fn reset(&mut self) {
        self.inner.reset()
    }
}

fn scenario(spec: &Spec, ov: &Overrides) -> Scenario {
    Scenario::new(spec, ov).unwrap()
}

fn mu(t: f64, big_t: f64) -> f64 {
    (1.0 + (t / big_t).exp()) / 2.0
}

#[test]
fn jittered_run_steps_the_generated_code_with_mu_at_the_accumulated_time() {
    let spec = parse_spec(SHORT, "jitter.toml").unwrap();
    let ov = draw(&spec, 11, 2).unwrap();
    let j = ov.jitter.expect("dt_jitter draws a period stream");
    assert_eq!((j.lo, j.hi), (1e-3 * 0.6, 1e-3 * 1.4));
    let sc = scenario(&spec, &ov);
    let d = sc.design;
    let mut rec = Recorder {
        inner: ClosedLoop::new(&d, 1.0).unwrap(),
        log: Vec::new(),
    };
    let run = simulate(&*sc.plant, &mut rec, &sc.disturbance, &sc.x0, &sc.config).unwrap();
    let log = &rec.log;
    assert_eq!(log.len(), run.trajectory.len());
    let (lo, hi) = run.periods.unwrap();
    assert!(lo >= j.lo && hi < j.hi && hi - lo > 0.7e-3, "[{lo}, {hi}]");
    let (l, a1) = (d.l(), d.a()[0]);
    let mut t = 0.0;
    let (mut worst_u, mut worst_xh, mut transient) = (0.0f64, 0.0f64, 0);
    for (k, s) in log.iter().enumerate() {
        // The recorded time column is the accumulated one.
        assert!((run.trajectory.row(k)[0] - t).abs() <= 1e-12, "t at {k}");
        // The law (docs/MATH.md section 5) with rho_c from mu_c(t) by exp.
        let rho = if t < d.t_c() {
            (1.0 - 0.5 / mu(t, d.t_c())) / d.t_c()
        } else {
            0.0
        };
        let sigma = s.xh[1] + a1 * s.y;
        let sat = (sigma / d.phi()).clamp(-1.0, 1.0);
        let u = -(rho + d.k2()) * sigma - s.xh[2] - d.theta() * sat - a1 * s.xh[1];
        worst_u = worst_u.max((u - s.u).abs() / (1.0 + u.abs()));
        // The observer's Euler step over h_k with the dense gains at the accumulated t_k.
        if let Some(next) = log.get(k + 1) {
            let g = if t < d.t_o() {
                transient += 1;
                dense_gains(2, 0, d.t_o(), l, t)
            } else {
                l.to_vec()
            };
            let e = s.y - s.xh[0];
            let want = [
                s.xh[0] + s.h * (s.xh[1] + g[0] * e),
                s.xh[1] + s.h * (s.xh[2] + s.u + g[1] * e),
                s.xh[2] + s.h * (g[2] * e),
            ];
            for (w, got) in want.iter().zip(&next.xh) {
                worst_xh = worst_xh.max((w - got).abs() / (1.0 + w.abs()));
            }
        }
        t += s.h;
    }
    assert!(transient > 200, "{transient} samples in the transient");
    assert!(worst_u < 1e-9, "law vs the exact mu_c: {worst_u:e}");
    assert!(worst_xh < 1e-9, "observer vs the exact mu_o: {worst_xh:e}");
    // The generated clock is the accumulated time too.
    let gen_t = rec.inner.controller().time();
    assert!((gen_t - t).abs() < 1e-9, "{gen_t} vs {t}");
    assert!(t >= 1.5 - 0.5e-3 && t < 1.5 - 0.5e-3 + j.hi, "{t}");
}

/// Example 1 (`specs/example1-jitter.toml`, periods +-25 %): each drawn run converges and its
/// `J_x`, `J_u` are within 0.1 % of the same draw at the fixed `dt` (Euler's `O(dt)` error
/// averages out over a random period of mean `dt`; measured 4e-5).
#[test]
fn jittered_example1_stays_within_a_tenth_percent_of_the_fixed_run() {
    let spec = parse_spec(
        include_str!("../../../specs/example1-jitter.toml"),
        "example1-jitter.toml",
    )
    .unwrap();
    for i in 0..2 {
        let ov = draw(&spec, 3, i).unwrap();
        assert!(ov.jitter.is_some());
        let fixed = Overrides {
            jitter: None,
            ..ov.clone()
        };
        let mut a = scenario(&spec, &ov);
        let mut b = scenario(&spec, &fixed);
        a.config.record_every = 1000;
        b.config.record_every = 1000;
        let (ra, rb) = (a.run("j").unwrap(), b.run("f").unwrap());
        assert!(ra.periods.is_some() && rb.periods.is_none());
        let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
        assert!(
            rel(ra.metrics.j_x, rb.metrics.j_x) < 1e-3,
            "{:?}",
            (ra.metrics, rb.metrics)
        );
        assert!(rel(ra.metrics.j_u, rb.metrics.j_u) < 1e-3);
        // Converged from |x0| > 1 to the disturbance's residual level (Example 1's disturbance
        // does not vanish: the fixed run ends at |x| = 0.147), and to the fixed run's state.
        let last = |r: &ftofc_sim::SimResult| {
            let row = r.trajectory.row(r.trajectory.len() - 1);
            (
                row[0],
                row[3].hypot(row[4]),
                r.trajectory.row(0)[3].hypot(r.trajectory.row(0)[4]),
            )
        };
        let ((ta, xa, a0), (tb, xb, _)) = (last(&ra), last(&rb));
        assert!(a0 > 1.0 && xa < 0.2, "|x| = {a0} -> {xa}");
        assert!((xa - xb).abs() < 1e-2, "|x| = {xa} (jitter), {xb} (fixed)");
        assert!((ta - tb).abs() < 0.2, "{ta} {tb}");
    }
}
