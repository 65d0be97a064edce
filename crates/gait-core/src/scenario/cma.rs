//! A small, deterministic CMA-ES: (μ/μ_w, λ) with cumulative step-size adaptation, rank-one
//! and rank-μ covariance updates, following N. Hansen, "The CMA Evolution Strategy: A
//! Tutorial" (2016), Table 1 and Appendix A (positive recombination weights only, c_m = 1).
//!
//! The random numbers come from a SplitMix64 generator with a fixed seed (Box–Muller normals),
//! and a generation's λ candidates are evaluated in parallel (rayon) but sorted
//! deterministically, so a run is reproducible bit for bit.
//!
//! Why written here: argmin has no CMA-ES, and a Nelder–Mead search (this project's first
//! tuner, retired) stalled on this 24–42-variable, discontinuous cost (events appear and
//! vanish); the `cmaes` crate (0.2) brings plotters and FreeType by default and evaluates a
//! generation serially. This one is ≈ 200 lines on nalgebra's `SymmetricEigen`, evaluates a
//! generation in parallel, and is bit-reproducible for any thread count.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rayon::prelude::*;

/// Settings of [`minimize`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct CmaOptions {
    /// Initial step size σ₀ (in the variables' units).
    pub sigma0: f64,
    /// Population size λ (0: the default 4 + ⌊3 ln n⌋).
    pub lambda: usize,
    /// Maximum number of generations.
    pub max_generations: usize,
    /// Stop when σ · max √(C_ii) falls below this.
    pub x_tol: f64,
    /// Seed of the random numbers.
    pub seed: u64,
}

impl Default for CmaOptions {
    fn default() -> Self {
        Self {
            sigma0: 0.5,
            lambda: 0,
            max_generations: 200,
            x_tol: 1e-6,
            seed: 1,
        }
    }
}

/// The result of [`minimize`].
#[derive(Clone, Debug, PartialEq)]
pub struct CmaResult {
    /// Best point seen.
    pub x: Vec<f64>,
    /// Its value.
    pub f: f64,
    /// Function evaluations.
    pub evals: usize,
    /// Generations run.
    pub generations: usize,
}

/// SplitMix64 (Steele, Lea & Flood 2014) with Box–Muller normals.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }
    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let a = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(r * a.sin());
        r * a.cos()
    }
}

/// Minimise `f` from `x0`. `progress(generation, best f)` is called after each generation.
pub fn minimize(
    f: impl Fn(&[f64]) -> f64 + Sync,
    x0: &[f64],
    o: &CmaOptions,
    mut progress: impl FnMut(usize, f64),
) -> CmaResult {
    let n = x0.len();
    let nf = n as f64;
    let lambda = if o.lambda > 0 {
        o.lambda
    } else {
        4 + (3.0 * nf.ln()).floor() as usize
    };
    let mu = lambda / 2;
    let raw_w: Vec<f64> = (0..mu)
        .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - ((i + 1) as f64).ln())
        .collect();
    let sw: f64 = raw_w.iter().sum();
    let w: Vec<f64> = raw_w.iter().map(|v| v / sw).collect();
    let mu_eff = 1.0 / w.iter().map(|v| v * v).sum::<f64>();
    let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
    let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
    let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
    let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
    let c_mu = (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
    let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));

    let mut rng = Rng::new(o.seed);
    let mut m = DVector::from_column_slice(x0);
    let mut sigma = o.sigma0;
    let mut c = DMatrix::<f64>::identity(n, n);
    let mut p_sigma = DVector::<f64>::zeros(n);
    let mut p_c = DVector::<f64>::zeros(n);
    let mut best_x = x0.to_vec();
    let mut best_f = f(x0);
    let mut evals = 1;
    let mut generations = 0;
    for g in 0..o.max_generations {
        generations = g + 1;
        let eig = SymmetricEigen::new(c.clone());
        let d: DVector<f64> = eig.eigenvalues.map(|v| v.max(1e-20).sqrt());
        let b = eig.eigenvectors;
        let zs: Vec<DVector<f64>> = (0..lambda)
            .map(|_| DVector::from_fn(n, |_, _| rng.normal()))
            .collect();
        let ys: Vec<DVector<f64>> = zs
            .iter()
            .map(|z| &b * DVector::from_fn(n, |i, _| d[i] * z[i]))
            .collect();
        let xs: Vec<Vec<f64>> = ys
            .iter()
            .map(|y| (&m + sigma * y).iter().copied().collect())
            .collect();
        let fs: Vec<f64> = xs
            .par_iter()
            .map(|x| {
                let v = f(x);
                if v.is_nan() {
                    f64::INFINITY
                } else {
                    v
                }
            })
            .collect();
        evals += lambda;
        let mut idx: Vec<usize> = (0..lambda).collect();
        idx.sort_by(|&a, &b| fs[a].total_cmp(&fs[b]).then(a.cmp(&b)));
        if fs[idx[0]] < best_f {
            best_f = fs[idx[0]];
            best_x.clone_from(&xs[idx[0]]);
        }
        let mut y_w = DVector::<f64>::zeros(n);
        for (k, &i) in idx.iter().take(mu).enumerate() {
            y_w += w[k] * &ys[i];
        }
        m += sigma * &y_w;
        // C^{-1/2} y_w = B D⁻¹ Bᵀ y_w.
        let bty = b.transpose() * &y_w;
        let c_inv_half_y = &b * DVector::from_fn(n, |i, _| bty[i] / d[i]);
        p_sigma =
            (1.0 - c_sigma) * &p_sigma + (c_sigma * (2.0 - c_sigma) * mu_eff).sqrt() * c_inv_half_y;
        let ps_norm = p_sigma.norm();
        sigma *= ((c_sigma / d_sigma) * (ps_norm / chi_n - 1.0)).exp();
        let h_sigma = if ps_norm / (1.0 - (1.0 - c_sigma).powi(2 * (g as i32 + 1))).sqrt()
            < (1.4 + 2.0 / (nf + 1.0)) * chi_n
        {
            1.0
        } else {
            0.0
        };
        p_c = (1.0 - c_c) * &p_c + h_sigma * (c_c * (2.0 - c_c) * mu_eff).sqrt() * &y_w;
        let mut rank_mu = DMatrix::<f64>::zeros(n, n);
        for (k, &i) in idx.iter().take(mu).enumerate() {
            rank_mu += w[k] * &ys[i] * ys[i].transpose();
        }
        let delta_h = (1.0 - h_sigma) * c_c * (2.0 - c_c);
        c = (1.0 - c_1 - c_mu + c_1 * delta_h) * &c + c_1 * &p_c * p_c.transpose() + c_mu * rank_mu;
        c = 0.5 * (&c + c.transpose());
        progress(generations, best_f);
        let spread = sigma * c.diagonal().iter().fold(0.0f64, |a, v| a.max(v.sqrt()));
        if spread < o.x_tol || !sigma.is_finite() {
            break;
        }
    }
    CmaResult {
        x: best_x,
        f: best_f,
        evals,
        generations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimizes_a_rotated_ellipsoid_deterministically() {
        let f = |x: &[f64]| {
            let mut s = 0.0;
            for i in 0..x.len() {
                let y: f64 = x[..=i].iter().sum::<f64>() - 1.0;
                s += 10f64.powi(i as i32) * y * y;
            }
            s
        };
        let o = CmaOptions {
            sigma0: 1.0,
            max_generations: 2000,
            x_tol: 1e-10,
            ..CmaOptions::default()
        };
        let r1 = minimize(f, &[0.0; 5], &o, |_, _| {});
        let r2 = minimize(f, &[0.0; 5], &o, |_, _| {});
        assert!(r1.f < 1e-12, "{r1:?}");
        assert_eq!(r1, r2);
        assert!(
            (r1.x[0] - 1.0).abs() < 1e-5 && r1.x[1].abs() < 1e-5,
            "{r1:?}"
        );
    }
}
