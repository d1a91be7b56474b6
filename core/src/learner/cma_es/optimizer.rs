//! The (μ/μ_w, λ)-CMA-ES of Hansen, "The CMA Evolution Strategy: A Tutorial" (2016,
//! arXiv:1604.00772), with positive recombination weights: eqs. (49)–(58) and the default
//! parameters of its Table 1. Ask/tell, minimising, with no objective inside. exp and ln come
//! from `libm`, so that native and wasm runs agree bit for bit.

use crate::error::{check_positive, invalid, Error, Result};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// The optimiser's whole state between generations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CmaEsOptimizer {
    /// m, the distribution mean.
    pub mean: DVector<f64>,
    /// σ, the overall step size.
    pub sigma: f64,
    /// C, the covariance matrix.
    pub covariance: DMatrix<f64>,
    /// p_σ, the conjugate evolution path.
    pub path_sigma: DVector<f64>,
    /// p_c, the evolution path of C.
    pub path_c: DVector<f64>,
    /// λ, candidates per generation.
    pub population: usize,
    /// Generations completed.
    pub generation: u64,
    pub rng: ChaCha8Rng,
}

/// The strategy parameters of Hansen's Table 1 for dimension n and population λ.
struct Strategy {
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    /// E‖N(0, I)‖.
    chi_n: f64,
}

impl Strategy {
    fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| libm::log((lambda as f64 + 1.0) / 2.0) - libm::log(i as f64))
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3) * (nf + 1.3) + mu_eff);
        let c_mu = (1.0 - c_1)
            .min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0) * (nf + 2.0) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Strategy {
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
        }
    }
}

/// Hansen's default population, 4 + ⌊3 ln n⌋.
pub fn default_population(dimension: usize) -> usize {
    4 + (3.0 * libm::log(dimension as f64)).floor() as usize
}

impl CmaEsOptimizer {
    /// A search around `mean` with step size `sigma` and λ = `population` (≥ 2), C = I.
    pub fn new(mean: DVector<f64>, sigma: f64, population: usize, seed: u64) -> Result<Self> {
        check_positive("sigma0", sigma)?;
        if population < 2 {
            return Err(invalid("population", "must be at least 2"));
        }
        if mean.is_empty() || mean.iter().any(|v| !v.is_finite()) {
            return Err(invalid("mean", "must be a non-empty finite vector"));
        }
        let n = mean.len();
        Ok(Self {
            sigma,
            covariance: DMatrix::identity(n, n),
            path_sigma: DVector::zeros(n),
            path_c: DVector::zeros(n),
            population,
            generation: 0,
            rng: ChaCha8Rng::seed_from_u64(seed),
            mean,
        })
    }

    pub fn dimension(&self) -> usize {
        self.mean.len()
    }

    /// B and D of C = B·D²·Bᵀ (eigenvalues floored at 0).
    fn decompose(&self) -> (DMatrix<f64>, DVector<f64>) {
        let eig = SymmetricEigen::new(self.covariance.clone());
        let d = eig.eigenvalues.map(|l| l.max(0.0).sqrt());
        (eig.eigenvectors, d)
    }

    /// The next generation's λ candidates x_k = m + σ·B·D·z_k, z_k ~ N(0, I) (eqs. 38–40).
    pub fn ask(&mut self) -> Vec<DVector<f64>> {
        let (b, d) = self.decompose();
        let n = self.dimension();
        (0..self.population)
            .map(|_| {
                let z = DVector::from_fn(n, |_, _| StandardNormal.sample(&mut self.rng));
                &self.mean + (&b * d.component_mul(&z)) * self.sigma
            })
            .collect()
    }

    /// Updates m, p_σ, p_c, C and σ from `candidates` (as [`Self::ask`] returned them) and
    /// their `fitness` (lower is better; ties keep the candidates' order).
    pub fn tell(&mut self, candidates: &[DVector<f64>], fitness: &[f64]) -> Result<()> {
        if candidates.len() != self.population || fitness.len() != self.population {
            return Err(invalid(
                "fitness",
                format!("expected {} candidates and values", self.population),
            ));
        }
        if fitness.iter().any(|f| f.is_nan()) {
            return Err(invalid("fitness", "must not be NaN"));
        }
        let n = self.dimension();
        let s = Strategy::new(n, self.population);
        let mut order: Vec<usize> = (0..self.population).collect();
        order.sort_by(|&a, &b| fitness[a].total_cmp(&fitness[b]));
        // y_i = (x_i:λ − m)/σ, and the weighted step y_w (eqs. 41–42).
        let steps: Vec<DVector<f64>> = order
            .iter()
            .take(s.weights.len())
            .map(|&k| (&candidates[k] - &self.mean) / self.sigma)
            .collect();
        let mut y_w = DVector::zeros(n);
        for (w, y) in s.weights.iter().zip(&steps) {
            y_w += y * *w;
        }
        self.mean += &y_w * self.sigma;
        // p_σ ← (1 − c_σ)p_σ + √(c_σ(2 − c_σ)μ_eff)·C^(−1/2)·y_w (eq. 43).
        let (b, d) = self.decompose();
        let d_inv = d.map(|v| if v > 0.0 { 1.0 / v } else { 0.0 });
        let c_inv_sqrt_y = &b * d_inv.component_mul(&(b.transpose() * &y_w));
        self.path_sigma = &self.path_sigma * (1.0 - s.c_sigma)
            + c_inv_sqrt_y * (s.c_sigma * (2.0 - s.c_sigma) * s.mu_eff).sqrt();
        // h_σ (eq. 45's condition), then p_c (eq. 45).
        let g = self.generation as f64 + 1.0;
        let norm = self.path_sigma.norm();
        let decay = (1.0 - libm::pow(1.0 - s.c_sigma, 2.0 * g)).sqrt();
        let h_sigma = norm / decay < (1.4 + 2.0 / (n as f64 + 1.0)) * s.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        self.path_c =
            &self.path_c * (1.0 - s.c_c) + &y_w * (h * (s.c_c * (2.0 - s.c_c) * s.mu_eff).sqrt());
        // C (eq. 47, positive weights summing to 1).
        let delta_h = (1.0 - h) * s.c_c * (2.0 - s.c_c);
        let mut c = &self.covariance * (1.0 + s.c_1 * delta_h - s.c_1 - s.c_mu)
            + (&self.path_c * self.path_c.transpose()) * s.c_1;
        for (w, y) in s.weights.iter().zip(&steps) {
            c += (y * y.transpose()) * (s.c_mu * w);
        }
        self.covariance = (&c + c.transpose()) * 0.5;
        // σ ← σ·exp((c_σ/d_σ)(‖p_σ‖/E‖N(0, I)‖ − 1)) (eq. 44).
        self.sigma *= libm::exp((s.c_sigma / s.d_sigma) * (norm / s.chi_n - 1.0));
        self.generation += 1;
        if !self.sigma.is_finite() || self.mean.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidState("CMA-ES diverged".into()));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn minimise(
        f: impl Fn(&DVector<f64>) -> f64,
        start: DVector<f64>,
        sigma: f64,
        target: f64,
        max_evaluations: usize,
    ) -> (f64, usize) {
        let n = start.len();
        let mut o = CmaEsOptimizer::new(start, sigma, default_population(n), 7).unwrap();
        let mut evaluations = 0;
        let mut best = f64::INFINITY;
        while evaluations < max_evaluations {
            let xs = o.ask();
            let fs: Vec<f64> = xs.iter().map(&f).collect();
            evaluations += xs.len();
            best = fs.iter().copied().fold(best, f64::min);
            if best <= target {
                break;
            }
            o.tell(&xs, &fs).unwrap();
        }
        (best, evaluations)
    }

    /// Hansen's tutorial reports ≈ 1,000–1,500 evaluations for the 8-D sphere to 1e-8 from
    /// σ0 = 1; we allow 3,000.
    #[test]
    fn reaches_1e_8_on_the_8d_sphere() {
        let sphere = |x: &DVector<f64>| x.norm_squared();
        let (best, evaluations) = minimise(sphere, DVector::from_element(8, 1.0), 1.0, 1e-8, 3000);
        assert!(best <= 1e-8, "best {best} after {evaluations}");
    }

    /// The 8-D Rosenbrock function to 1e-8 from 0 (its minimum is 1 at every coordinate)
    /// within 10,000 evaluations (typically ≈ 5,000).
    #[test]
    fn solves_the_8d_rosenbrock_function() {
        let rosenbrock = |x: &DVector<f64>| {
            (0..x.len() - 1)
                .map(|i| 100.0 * (x[i + 1] - x[i] * x[i]).powi(2) + (1.0 - x[i]).powi(2))
                .sum::<f64>()
        };
        let (best, evaluations) = minimise(rosenbrock, DVector::zeros(8), 0.5, 1e-8, 10_000);
        assert!(best <= 1e-8, "best {best} after {evaluations}");
    }
}
