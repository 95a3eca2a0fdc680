//! Separable CMA-ES (Ros and Hansen, "A simple modification in CMA-ES achieving linear time and
//! space complexity", PPSN 2008): the (mu/mu_w, lambda) evolution strategy with cumulative
//! step-size adaptation and a diagonal covariance, on the unit box `[0, 1]^n` (candidates are
//! reflected into it). With at most seven variables and a few hundred evaluations the
//! diagonal model learns as fast as the full one (its learning rates are `(n + 2) / 3` times
//! larger) and needs no eigendecomposition.
//!
//! Deterministic: every sample comes from one [`SplitMix64`] stream, and ties in the ranking
//! are broken by the candidate's position.

use crate::rng::SplitMix64;

/// The optimiser's state.
pub(super) struct SepCmaEs {
    n: usize,
    mean: Vec<f64>,
    sigma: f64,
    /// Diagonal of the covariance.
    c: Vec<f64>,
    ps: Vec<f64>,
    pc: Vec<f64>,
    weights: Vec<f64>,
    cs: f64,
    ds: f64,
    cc: f64,
    c1: f64,
    cmu: f64,
    chi_n: f64,
    generation: u32,
    rng: SplitMix64,
}

/// `v` reflected into `[0, 1]`.
fn reflect(v: f64) -> f64 {
    let r = v.rem_euclid(2.0);
    if r > 1.0 {
        2.0 - r
    } else {
        r
    }
}

impl SepCmaEs {
    /// Starts at `mean` (in the unit box) with step `sigma`, population `lambda` (>= 2).
    pub(super) fn new(mean: Vec<f64>, sigma: f64, lambda: usize, seed: u64) -> Self {
        let n = mean.len();
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..mu)
            .map(|i| (mu as f64 + 0.5).ln() - ((i + 1) as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mueff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let ds = 1.0 + 2.0 * (((mueff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let sep = (nf + 2.0) / 3.0;
        let c1 = (sep * 2.0 / ((nf + 1.3).powi(2) + mueff)).min(0.9);
        let cmu =
            (sep * 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0).powi(2) + mueff)).min(1.0 - c1);
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Self {
            n,
            mean,
            sigma,
            c: vec![1.0; n],
            ps: vec![0.0; n],
            pc: vec![0.0; n],
            weights,
            cs,
            ds,
            cc,
            c1,
            cmu,
            chi_n,
            generation: 0,
            rng: SplitMix64::new(seed),
        }
    }

    /// The default population size `4 + floor(3 ln n)`.
    pub(super) fn default_lambda(n: usize) -> usize {
        4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
    }

    /// The current step size.
    pub(super) fn sigma(&self) -> f64 {
        self.sigma
    }

    /// `count` new candidates in the unit box.
    pub(super) fn ask(&mut self, count: usize) -> Vec<Vec<f64>> {
        (0..count)
            .map(|_| {
                (0..self.n)
                    .map(|i| {
                        let z = self.rng.gaussian();
                        reflect(self.mean[i] + self.sigma * self.c[i].sqrt() * z)
                    })
                    .collect()
            })
            .collect()
    }

    /// Updates from the candidates `xs` and their objectives (`None`: rejected; ranked last).
    // Component-wise vector updates over several arrays: indexing reads as the formulas do.
    #[allow(clippy::needless_range_loop)]
    pub(super) fn tell(&mut self, xs: &[Vec<f64>], f: &[Option<f64>]) {
        let mut order: Vec<usize> = (0..xs.len()).filter(|&i| f[i].is_some()).collect();
        order.sort_by(|&a, &b| {
            f[a].unwrap_or(f64::INFINITY)
                .total_cmp(&f[b].unwrap_or(f64::INFINITY))
                .then(a.cmp(&b))
        });
        self.generation += 1;
        let take = order.len().min(self.weights.len());
        if take == 0 {
            // Nothing accepted: search closer to the mean.
            self.sigma *= 0.7;
            return;
        }
        let wsum: f64 = self.weights[..take].iter().sum();
        let w: Vec<f64> = self.weights[..take].iter().map(|w| w / wsum).collect();
        let ys: Vec<Vec<f64>> = order[..take]
            .iter()
            .map(|&k| {
                (0..self.n)
                    .map(|i| (xs[k][i] - self.mean[i]) / self.sigma)
                    .collect()
            })
            .collect();
        let yw: Vec<f64> = (0..self.n)
            .map(|i| w.iter().zip(&ys).map(|(w, y)| w * y[i]).sum())
            .collect();
        let mueff = 1.0 / w.iter().map(|w| w * w).sum::<f64>();
        let (cs, cc) = (self.cs, self.cc);
        for i in 0..self.n {
            self.mean[i] = reflect(self.mean[i] + self.sigma * yw[i]);
            self.ps[i] = (1.0 - cs) * self.ps[i]
                + (cs * (2.0 - cs) * mueff).sqrt() * yw[i] / self.c[i].sqrt();
        }
        let ps_norm = self.ps.iter().map(|v| v * v).sum::<f64>().sqrt();
        let decay = 1.0 - (1.0 - cs).powi(2 * self.generation as i32);
        let hsig = ps_norm / decay.sqrt() / self.chi_n < 1.4 + 2.0 / (self.n as f64 + 1.0);
        let h = if hsig { 1.0 } else { 0.0 };
        for i in 0..self.n {
            self.pc[i] = (1.0 - cc) * self.pc[i] + h * (cc * (2.0 - cc) * mueff).sqrt() * yw[i];
            let rank_mu: f64 = w.iter().zip(&ys).map(|(w, y)| w * y[i] * y[i]).sum();
            self.c[i] = (1.0 - self.c1 - self.cmu) * self.c[i]
                + self.c1 * (self.pc[i].powi(2) + (1.0 - h) * cc * (2.0 - cc) * self.c[i])
                + self.cmu * rank_mu;
        }
        self.sigma *= ((cs / self.ds) * (ps_norm / self.chi_n - 1.0)).exp();
        self.sigma = self.sigma.clamp(1e-8, 1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shifted ellipsoid with its minimum at `c`: the optimiser finds it (an analytic optimum).
    #[test]
    fn minimises_an_ellipsoid_in_the_box() {
        let c = [0.3, 0.7, 0.55];
        let f = |x: &[f64]| -> f64 {
            x.iter()
                .zip(c)
                .enumerate()
                .map(|(i, (x, c))| 10f64.powi(i as i32) * (x - c).powi(2))
                .sum()
        };
        let mut es = SepCmaEs::new(vec![0.9, 0.1, 0.9], 0.3, 8, 1);
        let mut best = f64::INFINITY;
        for _ in 0..60 {
            let xs = es.ask(8);
            let fs: Vec<Option<f64>> = xs.iter().map(|x| Some(f(x))).collect();
            best = fs.iter().flatten().fold(best, |b, &v| b.min(v));
            es.tell(&xs, &fs);
        }
        assert!(best < 1e-6, "best {best}");
        assert!(
            es.mean.iter().zip(c).all(|(m, c)| (m - c).abs() < 1e-2),
            "{:?}",
            es.mean
        );
    }

    #[test]
    fn reflection_stays_in_the_box() {
        for v in [-2.5, -0.2, 0.0, 0.4, 1.0, 1.3, 7.9] {
            let r = reflect(v);
            assert!((0.0..=1.0).contains(&r), "{v} -> {r}");
        }
        assert!((reflect(1.3) - 0.7).abs() < 1e-12);
        assert!((reflect(-0.2) - 0.2).abs() < 1e-12);
    }
}
