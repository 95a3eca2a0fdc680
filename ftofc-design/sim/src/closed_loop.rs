//! The simulation harness: a plant against an output-feedback controller (closed loop) or an
//! observer fed a given input (open loop, Fig. 1), with recording and metrics.
//!
//! Step `k` (time `t_k = k dt`, never accumulated):
//! 1. `y_k = h(t_k, x_k) + n(t_k)` (noise only on the measurement),
//! 2. record `xih_k` (estimates *before* the controller consumes `y_k`), `e_k = xi_k - xih_k`,
//! 3. `u_k = controller.step(y_k)` (or the given input), `u_plant = u_k / b0`,
//! 4. metrics and (every `record_every` steps) a trajectory row for sample `k`,
//! 5. `x_{k+1}` by the chosen [`Integrator`] with `u_plant` held over the step.
//!
//! Samples `k = 0..N-1` with `N = round(t_final / dt)` are recorded; nothing allocates per step
//! except pushing rows into storage reserved up front. With [`SimConfig::jitter`] each sample
//! has its own period `h_k` ([`PeriodJitter`]): `t_{k+1} = t_k + h_k` (accumulated), samples
//! while `t_k < t_final - dt/2`, the controller stepped by its `*_with_period(.., h_k)`, the
//! disturbance evaluated at `t_k`, the plant integrated over `h_k`, the indices weighted by `h_k`.

use super::band::{Band, BandAccumulator, Surface};
use super::disturbance::{DisturbanceSampler, Signal};
use super::error::{positive, SimError};
use super::integrate::Integrate;
use super::jitter::{Clock, Fixed, Jittered, PeriodJitter};
use super::metrics::{sum_sq, Metrics, MetricsAccumulator, DEFAULT_TOL};
use super::noise::{BandLimitedWhite, NoiseSampler};
use super::plants::{Plant, MAX_ORDER, MAX_STATES};
use super::reference::ReferenceSignal;
use super::summary::{Summary, SummaryAccumulator};
use super::trajectory::Trajectory;
use super::watch::{Watch, WATCH_EVERY};
use ftofc_design_core::spec::{DisturbanceSpec, Integrator, ObserverStart};

/// An observer-based output-feedback controller stepped once per sample.
///
/// The macro-generated FT-OFC types and the [`baseline`](super::baseline) controllers
/// implement it. `step` must use the controller's own fixed `dt`, which must equal the
/// harness's [`SimConfig::dt`].
pub trait OutputFeedback {
    /// Consumes the measurement `y_k` (error coordinates), returns the normalised control
    /// `u_k` (so that `xi_p' = u + Delta`) and advances the internal observer to `k + 1`.
    fn step(&mut self, y: f64) -> f64;
    /// Writes the current estimates `(xih_1, ..., xih_{p+1})` into `out[..p+1]`.
    fn estimates(&self, out: &mut [f64]);
    /// Returns to the initial state (time 0, initial estimates).
    fn reset(&mut self);
    /// The control for the raw output `y` tracking `r = (y_r, y_r', ..., y_r^(p))`, where
    /// `y_err = y - y_r` is the tracking error. Default: `step(y_err)` (the derivatives of the
    /// reference left to the observer as disturbance, estimates of the error).
    fn step_trajectory(&mut self, y: f64, y_err: f64, r: &[f64]) -> f64 {
        let _ = (y, r);
        self.step(y_err)
    }
    /// [`Self::step`] for a sample period `h` (jittered runs). Default: `step(y)`, the period
    /// ignored (a controller with a fixed period).
    fn step_with_period(&mut self, y: f64, h: f64) -> f64 {
        let _ = h;
        self.step(y)
    }
    /// [`Self::step_trajectory`] for a sample period `h`. Default: the period ignored.
    fn step_trajectory_with_period(&mut self, y: f64, y_err: f64, r: &[f64], h: f64) -> f64 {
        let _ = h;
        self.step_trajectory(y, y_err, r)
    }
    /// Whether [`Self::step_trajectory`]'s estimates are of the plant's own output (`true`)
    /// or of the tracking error (`false`, the default).
    fn plant_coordinates(&self) -> bool {
        false
    }
}

/// An observer driven by a known input, for open-loop runs (Fig. 1).
pub trait StateObserver {
    /// Consumes `y_k` and the applied normalised input `u_k`; advances to `k + 1`.
    fn observe(&mut self, y: f64, u: f64);
    /// Writes the current estimates `(xih_1, ..., xih_{p+1})` into `out[..p+1]`.
    fn estimates(&self, out: &mut [f64]);
    /// Returns to the initial state.
    fn reset(&mut self);
}

/// Run settings.
///
/// ```
/// use ftofc_sim::SimConfig;
/// let c = SimConfig::new(1e-4, 10.0);
/// assert_eq!(c.steps().unwrap(), 100_000);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Step `dt` in s (`> 0`), also the controller's sampling period.
    pub dt: f64,
    /// Final time `t_f` in s (`> 0`); `N = round(t_f / dt)` samples.
    pub t_final: f64,
    /// Record one trajectory row every this many steps (`>= 1`; default 1).
    pub record_every: usize,
    /// Plant integrator (default explicit Euler, the paper's).
    pub integrator: Integrator,
    /// Optional measurement noise on `y`.
    pub noise: Option<BandLimitedWhite>,
    /// Tolerance of the observer convergence time (default 0.05).
    pub tol: f64,
    /// Input limits `(u_min, u_max)` of `u_plant`, for the [`Summary`]'s saturated fraction
    /// (default infinite: none; the harness does not clamp, the controller does).
    pub limits: (f64, f64),
    /// How the generated controller's observer starts (default zero; `Measured`: the
    /// generated `reset_to(y_0)` before the first sample).
    pub observer_start: ObserverStart,
    /// The reference the controller tracks (default none: regulation of `y` to zero). The
    /// plant's output is then the raw `y`; the harness feeds the controller
    /// [`OutputFeedback::step_trajectory`] and records the tracking error `y - y_r` as `y`.
    pub reference: Option<ReferenceSignal>,
    /// Per-sample period draw (default none: every period is `dt`). Closed loop only.
    pub jitter: Option<PeriodJitter>,
    /// `Some(b0)`: also run the `float = f32` generated observer beside the generated
    /// controller on the same `y` and `u` and report its drift ([`SimResult::drift`]; `b0` the
    /// design's input gain, for the magnitude `|b0 u|`). Only the generated controllers of
    /// [`simulate_generated`](crate::generated::simulate_generated) have one (default `None`).
    pub shadow_f32: Option<f64>,
    /// The design's sliding surface: measure the band of `sigma` and `sigmah` over the last
    /// 10 % of the run, per sample ([`SimResult::band`], [`crate::band`]; default `None`).
    pub surface: Option<Surface>,
    /// Progress and stop flags the harness looks at every [`WATCH_EVERY`] samples (default
    /// `None`): a set stop flag ends the run early with the result so far
    /// ([`SimResult::interrupted`]).
    pub watch: Option<Watch>,
}

/// Largest accepted number of steps (guards against `t_final / dt` typos).
pub const MAX_STEPS: usize = 1 << 32;

/// Largest number of trajectory values (rows times columns) a run records: 5e7 values, 400 MB
/// of `f64` (its CSV is about twice that). A longer recording is refused before the run with
/// [`SimError::TooManyRows`]; metrics need no recording (`record_every = usize::MAX`).
pub const MAX_RECORDED_VALUES: usize = 50_000_000;

impl SimConfig {
    /// Euler, no noise, every step recorded, `tol = 0.05`.
    pub fn new(dt: f64, t_final: f64) -> Self {
        Self {
            dt,
            t_final,
            record_every: 1,
            integrator: Integrator::Euler,
            noise: None,
            tol: DEFAULT_TOL,
            limits: (f64::NEG_INFINITY, f64::INFINITY),
            observer_start: ObserverStart::Zero,
            reference: None,
            jitter: None,
            shadow_f32: None,
            surface: None,
            watch: None,
        }
    }

    /// Validates the settings and returns `N`.
    pub fn steps(&self) -> Result<usize, SimError> {
        let dt = positive("dt", self.dt)?;
        let tf = positive("plant.t_final", self.t_final)?;
        positive("tol", self.tol)?;
        if self.record_every == 0 {
            return Err(SimError::Invalid {
                field: "every",
                value: 0.0,
                rule: "must be >= 1",
            });
        }
        if let Some(n) = &self.noise {
            n.validate()?;
        }
        let mut n = (tf / dt).round();
        if let Some(j) = &self.jitter {
            n = n.max(j.max_steps(tf)?);
        }
        if !(n >= 1.0 && n <= MAX_STEPS as f64) {
            return Err(SimError::Invalid {
                field: "plant.t_final",
                value: tf,
                rule: "t_final / dt must round to a step count in 1..=2^32",
            });
        }
        Ok(n as usize)
    }
}

/// Trajectory and metrics of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimResult {
    /// Recorded rows.
    pub trajectory: Trajectory,
    /// Indices over all samples.
    pub metrics: Metrics,
    /// The response in plant units.
    pub summary: Summary,
    /// `(min h_k, max h_k)` of a jittered run ([`SimConfig::jitter`]); `None` for a fixed `dt`.
    pub periods: Option<(f64, f64)>,
    /// What the `f32` observer beside the run measured ([`SimConfig::shadow_f32`]).
    pub drift: Option<crate::shadow::Drift>,
    /// The measured band ([`SimConfig::surface`]); `None` without a surface or for a run
    /// stopped before its last 10 %.
    pub band: Option<Band>,
    /// Whether [`SimConfig::watch`]'s stop flag ended the run early: everything above then
    /// covers the samples before the stop ([`Metrics::samples`]).
    pub interrupted: bool,
}

/// Runs `plant` in closed loop with `controller` from `x0` (calls `controller.reset()` first).
///
/// ```
/// use ftofc_sim::{simulate, Chain, DisturbanceSpec, OutputFeedback, SimConfig};
/// /// `u = -y` on `x' = u`: `x_k = (1 - dt)^k`.
/// struct P;
/// impl OutputFeedback for P {
///     fn step(&mut self, y: f64) -> f64 { -y }
///     fn estimates(&self, out: &mut [f64]) { out[..2].fill(0.0) }
///     fn reset(&mut self) {}
/// }
/// let plant = Chain::new(1, 1.0).unwrap();
/// let r = simulate(&plant, &mut P, &DisturbanceSpec::None, &[1.0], &SimConfig::new(0.1, 1.0)).unwrap();
/// assert!((r.trajectory.row(9)[3] - 0.9f64.powi(9)).abs() < 1e-15);
/// ```
pub fn simulate<P, C>(
    plant: &P,
    controller: &mut C,
    disturbance: &DisturbanceSpec,
    x0: &[f64],
    config: &SimConfig,
) -> Result<SimResult, SimError>
where
    P: Plant + ?Sized,
    C: OutputFeedback + ?Sized,
{
    controller.reset();
    run(
        plant,
        &mut ClosedDriver(controller),
        disturbance,
        x0,
        config,
    )
}

/// Runs `plant` open loop under the normalised input `input(t)` while `observer` watches
/// `(y, u)` (calls `observer.reset()` first). The plant receives `input(t) / b0`.
pub fn simulate_observer<P, O, F>(
    plant: &P,
    observer: &mut O,
    disturbance: &DisturbanceSpec,
    x0: &[f64],
    input: F,
    config: &SimConfig,
) -> Result<SimResult, SimError>
where
    P: Plant + ?Sized,
    O: StateObserver + ?Sized,
    F: FnMut(f64) -> f64,
{
    observer.reset();
    if config.jitter.is_some() {
        return Err(SimError::Invalid {
            field: "sweep.dt_jitter",
            value: f64::NAN,
            rule: "open-loop observer runs use the fixed dt",
        });
    }
    run(
        plant,
        &mut OpenDriver { observer, input },
        disturbance,
        x0,
        config,
    )
}

/// What produces `u_k` in the loop; lets closed and open loop share one implementation.
trait Driver {
    fn estimates(&self, out: &mut [f64]);
    /// `u_k` for `y_k`; `h` is the sample's period when it varies (`None`: the fixed `dt`).
    fn act(&mut self, t: f64, y: f64, h: Option<f64>) -> f64;
    /// With a reference: raw `y`, tracking error `y_err`, `r = (y_r, ..., y_r^(p))`.
    fn act_tracking(&mut self, t: f64, y: f64, y_err: f64, r: &[f64], h: Option<f64>) -> f64;
    /// Estimates of the plant's own output (`true`) or of the tracking error.
    fn plant_coordinates(&self) -> bool;
}

struct ClosedDriver<'a, C: ?Sized>(&'a mut C);

impl<C: OutputFeedback + ?Sized> Driver for ClosedDriver<'_, C> {
    #[inline]
    fn estimates(&self, out: &mut [f64]) {
        self.0.estimates(out)
    }
    #[inline]
    fn act(&mut self, _t: f64, y: f64, h: Option<f64>) -> f64 {
        match h {
            None => self.0.step(y),
            Some(h) => self.0.step_with_period(y, h),
        }
    }
    #[inline]
    fn act_tracking(&mut self, _t: f64, y: f64, y_err: f64, r: &[f64], h: Option<f64>) -> f64 {
        match h {
            None => self.0.step_trajectory(y, y_err, r),
            Some(h) => self.0.step_trajectory_with_period(y, y_err, r, h),
        }
    }
    fn plant_coordinates(&self) -> bool {
        self.0.plant_coordinates()
    }
}

struct OpenDriver<'a, O: ?Sized, F> {
    observer: &'a mut O,
    input: F,
}

impl<O: StateObserver + ?Sized, F: FnMut(f64) -> f64> Driver for OpenDriver<'_, O, F> {
    #[inline]
    fn estimates(&self, out: &mut [f64]) {
        self.observer.estimates(out)
    }
    #[inline]
    fn act(&mut self, t: f64, y: f64, _h: Option<f64>) -> f64 {
        let u = (self.input)(t);
        self.observer.observe(y, u);
        u
    }
    /// Open loop observes the tracking error (its estimates are the error's).
    fn act_tracking(&mut self, t: f64, _y: f64, y_err: f64, _r: &[f64], h: Option<f64>) -> f64 {
        self.act(t, y_err, h)
    }
    fn plant_coordinates(&self) -> bool {
        false
    }
}

fn run<P, D>(
    plant: &P,
    driver: &mut D,
    disturbance: &DisturbanceSpec,
    x0: &[f64],
    config: &SimConfig,
) -> Result<SimResult, SimError>
where
    P: Plant + ?Sized,
    D: Driver,
{
    let steps = config.steps()?;
    disturbance.validate()?;
    let nx = plant.state_dim();
    if x0.len() != nx {
        return Err(SimError::Length {
            field: "plant.x0",
            expected: nx,
            got: x0.len(),
        });
    }
    for &v in x0 {
        super::error::finite("plant.x0", v)?;
    }
    let dt = config.dt;
    match &config.jitter {
        None => {
            let clock = Fixed { k: 0, steps, dt };
            run_clocked(plant, driver, disturbance, x0, config, steps, clock)
        }
        Some(j) => {
            let clock = Jittered::new(j, config.t_final, dt);
            run_clocked(plant, driver, disturbance, x0, config, steps, clock)
        }
    }
}

/// The loop of [`run`] on the sample times of `clock` (at most `steps` samples).
fn run_clocked<P, D, K>(
    plant: &P,
    driver: &mut D,
    disturbance: &DisturbanceSpec,
    x0: &[f64],
    config: &SimConfig,
    steps: usize,
    mut clock: K,
) -> Result<SimResult, SimError>
where
    P: Plant + ?Sized,
    D: Driver,
    K: Clock,
{
    let nx = plant.state_dim();
    let n = plant.relative_degree() + 1;
    debug_assert!(nx <= MAX_STATES && n <= MAX_ORDER);
    let b0 = plant.nominal_gain();
    // `u / b0` is on the loop's critical path; for a power-of-two `b0` (Example 1's 1, the
    // manipulator's 1/32) multiplying by the exact reciprocal gives the same bits, and `b0 = 1`
    // needs nothing.
    let inv_b0 = exact_reciprocal(b0);
    let dt = config.dt;
    // The nominal sample count (the summary's final window), `steps` unless jittered.
    let nominal = ((config.t_final / dt).round() as usize).clamp(1, steps);
    let every = config.record_every;
    let mut x = [0.0; MAX_STATES];
    x[..nx].copy_from_slice(x0);
    let mut xh = [0.0; MAX_ORDER];
    let mut xi = [0.0; MAX_ORDER];
    let mut e = [0.0; MAX_ORDER];
    // The reference's derivatives at t_k, and whether the estimates are the plant's own.
    let mut rv = [0.0; MAX_ORDER];
    let plant_coords = driver.plant_coordinates();
    let mut noise = config.noise.map(NoiseSampler::new);
    let mut dist = DisturbanceSampler::new(disturbance, dt);
    let rows = steps.div_ceil(every);
    let row_len = Trajectory::width(nx, n);
    if rows.saturating_mul(row_len) > MAX_RECORDED_VALUES {
        return Err(SimError::TooManyRows { rows, row_len });
    }
    let mut traj = Trajectory::new(nx, n, rows);
    let mut acc = MetricsAccumulator::new(dt, config.tol);
    let mut summ = SummaryAccumulator::new(dt, nominal, config.limits);
    let mut band = config.surface.map(|s| BandAccumulator::new(s, nominal));
    // With a reference and estimates of the plant's own output, `xi` and `xih` are in plant
    // coordinates: the band subtracts the reference's derivatives (error coordinates, as the
    // law reads them); otherwise both are the error's already.
    let band_shift = config.reference.is_some() && plant_coords;
    let (mut poll, mut interrupted) = (Poll::default(), false);
    let mut until_record = 0usize;
    let bound = divergence_bound(x0);
    let bound_sq = bound * bound;
    // x_k^T x_k, computed where x_k is produced (x0 here, then after each integration step).
    let mut xx = sum_sq(&x[..nx]);
    while let Some((t, h)) = clock.next() {
        // d(t_k) by rotation, re-synchronised exactly every few samples (no sin/cos per step);
        // with a varying period evaluated directly.
        let d = if K::VARIABLE {
            disturbance.value(t)
        } else {
            dist.next_value()
        };
        let period = K::VARIABLE.then_some(h);
        // Euler asks for d(t) again; RK4 also for d(t + dt/2), d(t + dt), evaluated directly.
        let d_of = |s: f64| if s == t { d } else { disturbance.value(s) };
        let y_clean = plant.output(t, &x[..nx]);
        let n_t = noise.as_mut().map(|s| s.value(t));
        let with_noise = |v: f64| match n_t {
            Some(w) => v + w,
            None => v,
        };
        driver.estimates(&mut xh[..n]);
        // With a reference, `y` (recorded) is the tracking error `(y - y_r) + noise`.
        let (y, u) = match config.reference {
            None => {
                let y = with_noise(y_clean);
                (y, driver.act(t, y, period))
            }
            Some(signal) => {
                signal.write(t, &mut rv[..n]);
                let y_err = with_noise(y_clean - rv[0]);
                (
                    y_err,
                    driver.act_tracking(t, with_noise(y_clean), y_err, &rv[..n], period),
                )
            }
        };
        let u = finite(u, "control u", t)?;
        let u_plant = normalised(u, inv_b0, b0);
        plant.extended_state(t, &x[..nx], u_plant, d, &mut xi[..n]);
        if config.reference.is_some() && !plant_coords {
            // The controller's estimates are of the tracking error: xi - (y_r, ..., y_r^(p)).
            for (v, r) in xi[..n].iter_mut().zip(&rv[..n]) {
                *v -= r;
            }
        }
        let Some((ee, within)) = estimation_error(&mut e[..n], &xi[..n], &xh[..n], &acc) else {
            return Err(SimError::NonFinite {
                what: "estimates",
                t,
            });
        };
        if K::VARIABLE {
            acc.push_weighted(t, h, xx, u, ee, within);
        } else {
            acc.push_sums(t, xx, u, ee, within);
        }
        summ.push(t, y_clean, u_plant);
        if let Some(b) = &mut band {
            let shift = band_shift.then_some(&rv[..n]);
            b.push(y, &xi[..n], &xh[..n], shift);
        }
        // A countdown instead of `k % every`: a 64-bit division per step is measurable.
        if until_record == 0 {
            until_record = every;
            traj.push_row(&[t, y, u], &x[..nx], &xh[..n], &e[..n]);
        }
        until_record -= 1;
        config
            .integrator
            .step(plant, t, h, u_plant, d_of, &mut x[..nx]);
        // x^T x for the next sample's metrics; it decides divergence too (a NaN or infinite
        // entry makes `sq` NaN or infinite).
        let sq = sum_sq(&x[..nx]);
        if sq > bound_sq || sq.is_nan() {
            return Err(diverged_state(&x[..nx], bound, t + h));
        }
        xx = sq;
        if poll.stopped(config.watch.as_ref()) {
            interrupted = true;
            break;
        }
    }
    let metrics = acc.finish();
    if let Some(w) = &config.watch {
        w.look(metrics.samples);
    }
    finite_indices(&metrics, clock.end())?;
    Ok(SimResult {
        trajectory: traj,
        metrics,
        summary: summ.finish(),
        periods: clock.periods(),
        drift: None,
        band: band.and_then(|b| b.finish()),
        interrupted,
    })
}

/// `v` itself when finite, else the error naming `what` at time `t`.
#[inline(always)]
fn finite(v: f64, what: &'static str, t: f64) -> Result<f64, SimError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SimError::NonFinite { what, t })
    }
}

/// `u / b0` as the plant receives it: by the exact reciprocal `inv_b0` when there is one (the
/// same bits, without the division on the loop's critical path), nothing for `b0 = 1`.
#[inline(always)]
fn normalised(u: f64, inv_b0: Option<f64>, b0: f64) -> f64 {
    match inv_b0 {
        Some(1.0) => u,
        Some(r) => u * r,
        None => u / b0,
    }
}

/// The harness's look at its [`Watch`](crate::watch::Watch) every [`WATCH_EVERY`] samples: a
/// countdown (no division per step) and the samples done at the last look.
struct Poll {
    until: usize,
    looked: usize,
}

impl Default for Poll {
    fn default() -> Self {
        Poll {
            until: WATCH_EVERY,
            looked: 0,
        }
    }
}

impl Poll {
    /// Counts one sample; true when the watch says stop at this look.
    #[inline(always)]
    fn stopped(&mut self, watch: Option<&Watch>) -> bool {
        self.until -= 1;
        if self.until != 0 {
            return false;
        }
        self.until = WATCH_EVERY;
        self.looked += WATCH_EVERY;
        watch.is_some_and(|w| w.look(self.looked))
    }
}

/// One pass over the estimation error `e = xi - xh` (written into `e`): `e^T e` and whether
/// every `|e_i| <= tol`; `None` when an entry is not finite (`v * 0` is 0 for finite `v`, NaN
/// otherwise, so their sum tells in the same pass). Inlined into the harness loop.
#[inline(always)]
fn estimation_error(
    e: &mut [f64],
    xi: &[f64],
    xh: &[f64],
    acc: &MetricsAccumulator,
) -> Option<(f64, bool)> {
    let (mut ee, mut nan, mut within) = (0.0, 0.0, true);
    for ((ei, xii), xhi) in e.iter_mut().zip(xi).zip(xh) {
        *ei = xii - xhi;
        ee += *ei * *ei;
        nan += *ei * 0.0;
        within &= acc.within(*ei);
    }
    (nan == 0.0).then_some((ee, within))
}

/// The divergence bound of a run from `x0`: a run whose plant state reaches
/// `|x| > 1e6 (1 + |x0|)` (Euclidean norms) has diverged. Loops that settle stay orders of
/// magnitude below it; the check costs one comparison per step.
///
/// ```
/// assert_eq!(ftofc_sim::divergence_bound(&[3.0, 4.0]), 6e6);
/// ```
pub fn divergence_bound(x0: &[f64]) -> f64 {
    DIVERGENCE_FACTOR * (1.0 + sum_sq(x0).sqrt())
}

/// The factor of [`divergence_bound`].
const DIVERGENCE_FACTOR: f64 = 1e6;

/// The error for a state `x` at time `t` that left the bound: names the largest (or first
/// non-finite) entry.
fn diverged_state(x: &[f64], bound: f64, t: f64) -> SimError {
    let (mut i, mut worst) = (0, 0.0f64);
    for (j, v) in x.iter().enumerate() {
        if !v.is_finite() {
            return SimError::Diverged {
                what: format!("plant state x{} = {v} is not finite", j + 1),
                t,
            };
        }
        if v.abs() > worst.abs() {
            (i, worst) = (j, *v);
        }
    }
    SimError::Diverged {
        what: format!(
            "plant state x{} = {worst:.3e} left the divergence bound |x| <= 1e6 (1 + |x0|) = {bound:.3e}",
            i + 1
        ),
        t,
    }
}

/// A run whose indices overflowed (every sample finite, the sums not) diverged too.
fn finite_indices(m: &Metrics, t_end: f64) -> Result<(), SimError> {
    for (name, v) in [("J_x", m.j_x), ("J_u", m.j_u), ("J_e", m.j_e)] {
        if !v.is_finite() {
            return Err(SimError::Diverged {
                what: format!("the index {name} = {v} is not finite"),
                t: t_end,
            });
        }
    }
    Ok(())
}

/// `1 / b` when it is exact and `v * (1 / b) == v / b` for every `v`: `b` a power of two whose
/// reciprocal is a normal number.
fn exact_reciprocal(b: f64) -> Option<f64> {
    const MANTISSA: u64 = (1 << 52) - 1;
    let r = 1.0 / b;
    let pow2 = |v: f64| v.is_normal() && v.to_bits() & MANTISSA == 0;
    (pow2(b) && pow2(r)).then_some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `u = -g y` on `x' = u`: `x_k = (1 - g dt)^k`, so with `g dt = 1e8` the first step gives
    /// `x_1 = 1 - 1e8`, beyond the bound `1e6 (1 + |x0|) = 2e6`; with `g dt = 3` the state grows
    /// as `(-2)^k` and leaves the bound at the first `k` with `2^k > 2e6`, `k = 21`.
    #[test]
    fn a_state_beyond_the_bound_is_divergence_at_the_step_it_happens() {
        struct Gain(f64);
        impl OutputFeedback for Gain {
            fn step(&mut self, y: f64) -> f64 {
                -self.0 * y
            }
            fn estimates(&self, out: &mut [f64]) {
                out[..2].fill(0.0)
            }
            fn reset(&mut self) {}
        }
        let plant = crate::Chain::new(1, 1.0).unwrap();
        let cfg = SimConfig::new(0.1, 10.0);
        let none = DisturbanceSpec::None;
        let err = simulate(&plant, &mut Gain(1e9), &none, &[1.0], &cfg).unwrap_err();
        match err {
            SimError::Diverged { what, t } => {
                assert_eq!(t, 0.1);
                assert!(what.contains("x1 = -1.000e8"), "{what}");
                assert!(what.contains("2.000e6"), "{what}");
            }
            other => panic!("{other:?}"),
        }
        let err = simulate(&plant, &mut Gain(30.0), &none, &[1.0], &cfg).unwrap_err();
        let SimError::Diverged { t, .. } = err else {
            panic!("{err:?}")
        };
        assert!((t - 2.1).abs() < 1e-12, "t = {t}");
        // A stable gain stays far inside the bound.
        assert!(simulate(&plant, &mut Gain(5.0), &none, &[1.0], &cfg).is_ok());
    }

    #[test]
    fn exact_reciprocal_only_for_powers_of_two() {
        assert_eq!(exact_reciprocal(1.0), Some(1.0));
        assert_eq!(exact_reciprocal(1.0 / 32.0), Some(32.0));
        assert_eq!(exact_reciprocal(-4.0), Some(-0.25));
        assert_eq!(exact_reciprocal(3.0), None);
        assert_eq!(exact_reciprocal(f64::MIN_POSITIVE / 2.0), None); // b is subnormal
        assert_eq!(exact_reciprocal(2f64.powi(1023)), None); // 1/b is subnormal
        for b in [1.0, 0.5, 1.0 / 32.0, 8.0, -2.0] {
            let r = exact_reciprocal(b).unwrap();
            for v in [1.0, -3.7, 1e-300, 7.3e300, 0.1, 1.0 / 3.0] {
                assert_eq!((v * r).to_bits(), (v / b).to_bits(), "{v} / {b}");
            }
        }
    }
}
