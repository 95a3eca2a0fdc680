//! The hypotheses the design's claims rest on (docs/MATH.md section 11), as the document's
//! `assumptions` list: each names what it is needed for, and, where the spec makes it false,
//! which claim no longer applies. Informational: derived from the spec alone.

use crate::spec::{DisturbanceSpec, Integrator, PlantModel, Spec};

/// What a violated hypothesis costs, appended to its line.
fn broken(why: &str, lost: &str) -> String {
    format!(" [does NOT hold for this spec: {why}; no longer applies: {lost}]")
}

/// `sup |d'|` of a `[plant]` disturbance, `None` for a jump (a step).
fn disturbance_rate(d: &DisturbanceSpec) -> Option<f64> {
    match d {
        DisturbanceSpec::None | DisturbanceSpec::Constant { .. } => Some(0.0),
        // (sin t + cos t)/2: |d'| <= sqrt(2)/2
        DisturbanceSpec::Example1 => Some(std::f64::consts::FRAC_1_SQRT_2),
        DisturbanceSpec::Example3 => Some(0.8 * std::f64::consts::PI),
        DisturbanceSpec::Sine {
            amplitude,
            frequency,
            ..
        } => Some((amplitude * frequency).abs()),
        DisturbanceSpec::Step { value, .. } => (*value == 0.0).then_some(0.0),
        DisturbanceSpec::Ramp { slope, .. } => Some(slope.abs()),
        DisturbanceSpec::Sum(parts) => parts.iter().map(disturbance_rate).sum(),
    }
}

/// The bounded-increment hypothesis, with what the `[plant]` table says about it.
fn increments(spec: &Spec) -> String {
    let s = crate::theta_check::sigma_s(spec);
    let mut line = String::from(
        "bounded increments of Delta: |Delta_(k+1) - Delta_k| <= h (sigma_S + rate_bounds[p]) for every period h (needed by the theta bounds and the bands; without observer.sigma_S none is claimed)",
    );
    let lost = "the theta bounds (continuous and sampled) and the sliding bands, for this [plant]";
    let Some(plant) = &spec.plant else {
        return line;
    };
    let b0 = spec.controller.b0.value;
    if let Some(b) = plant.b0.filter(|&b| b != b0) {
        line += &broken(
            &format!("plant.b0 = {b} differs from controller.b0 = {b0}, so Delta contains (b - b0) u, which jumps at every switch of sgn(sigmah)"),
            lost,
        );
    } else if let Some((lo, hi)) = spec
        .sweep
        .as_ref()
        .and_then(|w| w.gain_range)
        .filter(|&(lo, hi)| plant.model == PlantModel::Chain && (lo, hi) != (1.0, 1.0))
    {
        line += &broken(
            &format!("sweep.gain_range = [{lo}, {hi}] makes b != b0 in the sweep's runs, so Delta contains (b - b0) u"),
            "the theta bounds and the sliding bands, for those runs",
        );
    } else if plant.model == PlantModel::Chain {
        match (disturbance_rate(&plant.disturbance), s) {
            (None, _) => {
                line += &broken(
                    "the [plant] disturbance steps, a jump of Delta",
                    "the bounds at and after the step until the ISS ball is re-entered (geometrically, by r per step)",
                )
            }
            (Some(rate), Some(s)) if rate > s => {
                line += &broken(
                    &format!("the [plant] disturbance has sup |d'| = {rate:.6} > sigma_S + rate_bounds[p] = {s}"),
                    lost,
                )
            }
            _ => {}
        }
    }
    line
}

/// The assumptions list of a design (docs/MATH.md section 11).
pub(crate) fn assumptions(spec: &Spec) -> Vec<String> {
    let mut out = Vec::new();
    let mut euler = String::from(
        "Euler plant: the plant's chain is advanced like the observer, by explicit Euler at each sampling period (the exact error recursion of docs/MATH.md section 12; a continuous plant adds a defect of order h^2 |u + Delta| per step, not bounded here)",
    );
    if spec
        .plant
        .as_ref()
        .is_some_and(|p| p.integrator == Integrator::Rk4)
    {
        euler += &broken(
            "[plant] integrator = \"rk4\" (a continuous plant)",
            "the sampled theta bound and the sliding bands, for this simulation (the observer certificate's contraction holds; the defect is an input it does not bound)",
        );
    }
    out.push(euler);
    out.push(increments(spec));
    let mut b = String::from(
        "b = b0: the plant's input gain is controller.b0 (else Delta contains (b - b0) u)",
    );
    if let Some(pb) = spec.plant.as_ref().and_then(|p| p.b0) {
        if pb != spec.controller.b0.value {
            b += &broken(
                &format!("plant.b0 = {pb}"),
                "the theta bounds and the sliding bands, for this [plant]",
            );
        }
    }
    out.push(b);
    let c = &spec.controller;
    let mut limits = String::from(
        "no active output or slew limit: the law's v / b0 is applied (the sliding recursion of docs/MATH.md section 12 needs u = v)",
    );
    let mut named = Vec::new();
    if c.u_min.is_some() || c.u_max.is_some() {
        named.push("controller.u_min/u_max");
    }
    if c.du_max.is_some() {
        named.push("controller.du_max");
    }
    if !named.is_empty() {
        limits += &broken(
            &format!("{} given: a limit may be active", named.join(" and ")),
            "the sliding bands and the reaching argument while a limit is active (the observer is advanced with the applied input: its certificates and the theta bounds still hold)",
        );
    }
    out.push(limits);
    let mut noise = String::from(
        "noise-free samples: y is the plant's output (measurement noise enters the observer's innovation)",
    );
    if spec.plant.as_ref().is_some_and(|p| p.noise.is_some()) {
        noise += &broken(
            "plant.noise given",
            "the theta bounds and the sliding bands, for this simulation (noise is an input they do not bound)",
        );
    }
    out.push(noise);
    out.push("no skipped samples: every measurement is finite (a skipped sample holds the estimates; it is outside every argument)".into());
    out.push(match spec.dt_range {
        Some([lo, hi]) => format!("sampling periods in dt_range = [{lo:e}, {hi:e}] (the sampled checks are decided at its ends)"),
        None => format!("a fixed sampling period dt = {:e}", spec.dt.value),
    });
    out.push("exact arithmetic: the certificates are for the recursion with the document's f64 data in exact arithmetic; the generated code's rounding is bounded separately (certificates.sampled.roundoff, a derived bound)".into());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::parse_spec;

    const BASE: &str = "name = \"a\"\np = 2\ndt = 1e-3\n[observer]\nT = 1.0\nbandwidth = 5.0\nsigma_S = 1.0\n[controller]\nT = 1.0\na = [1.0]\nk2 = 2.0\ntheta = 25.0\n";

    fn lines(extra: &str) -> Vec<String> {
        assumptions(&parse_spec(&format!("{BASE}{extra}"), "a.toml").unwrap())
    }

    fn broken_count(v: &[String]) -> usize {
        v.iter().filter(|l| l.contains("does NOT hold")).count()
    }

    #[test]
    fn a_plain_spec_breaks_none() {
        assert_eq!(broken_count(&lines("")), 0);
    }

    #[test]
    fn limits_rk4_b0_and_fast_disturbances_are_named() {
        let v = lines("u_max = 5.0\n");
        assert!(
            v[3].contains("controller.u_min/u_max") && broken_count(&v) == 1,
            "{v:?}"
        );
        let plant = "[plant]\nmodel = \"chain\"\nx0 = [1.0, 0.0]\nt_final = 1.0\n";
        let v = lines(&format!("{plant}integrator = \"rk4\"\n"));
        assert!(v[0].contains("rk4") && broken_count(&v) == 1, "{v:?}");
        let v = lines(&format!("{plant}b0 = 2.0\n"));
        assert!(
            v[1].contains("plant.b0 = 2") && v[2].contains("plant.b0 = 2"),
            "{v:?}"
        );
        // |d'| = 3 * 2 = 6 > sigma_S = 1
        let v = lines(&format!(
            "{plant}disturbance = {{ kind = \"sine\", amplitude = 3.0, frequency = 2.0 }}\n"
        ));
        assert!(v[1].contains("sup |d'| = 6.0"), "{v:?}");
    }
}
