//! A compact (mu/mu_w, lambda)-CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial",
//! arXiv:1604.00772, its default parameters), ask and tell, minimising.
//!
//! Written here rather than taken from crates.io: the `cmaes` crate (0.2.2, one release in
//! three years) pulls in its own nalgebra and plotters and evaluates through its own loop,
//! while the tuner needs ask/tell to evaluate a generation on the sweep engine; the algorithm
//! is 100 lines on the nalgebra already built. Deterministic for a seed: ChaCha8 draws, a
//! stable ranking (cost, then candidate index), nothing depends on threads.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// The search state: mean, step size, covariance and the two evolution paths.
pub struct Cmaes {
    mean: DVector<f64>,
    lambda: usize,
    sigma: f64,
    c: DMatrix<f64>,
    pc: DVector<f64>,
    ps: DVector<f64>,
    weights: Vec<f64>,
    mueff: f64,
    generation: u32,
    rng: rand::rngs::ChaCha8Rng,
    /// B D of the last `ask` (C = B D^2 B^T) and C^(-1/2).
    bd: DMatrix<f64>,
    c_inv_sqrt: DMatrix<f64>,
}

impl Cmaes {
    /// A search around `mean` with step size `sigma` and the tutorial's population size.
    pub fn new(mean: Vec<f64>, sigma: f64, seed: u64) -> Self {
        let n = mean.len().max(1);
        let lambda = Self::default_lambda(n);
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..mu).map(|i| (mu as f64 + 0.5).ln() - ((i + 1) as f64).ln()).collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mueff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let dim = mean.len();
        Cmaes {
            mean: DVector::from_vec(mean),
            lambda,
            sigma,
            c: DMatrix::identity(dim, dim),
            pc: DVector::zeros(dim),
            ps: DVector::zeros(dim),
            weights,
            mueff,
            generation: 0,
            rng: rand::rngs::ChaCha8Rng::seed_from_u64(seed),
            bd: DMatrix::identity(dim, dim),
            c_inv_sqrt: DMatrix::identity(dim, dim),
        }
    }

    /// 4 + floor(3 ln n) candidates per generation.
    pub fn default_lambda(n: usize) -> usize {
        4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
    }

    /// Candidates per generation.
    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// The current mean.
    pub fn mean(&self) -> &[f64] {
        self.mean.as_slice()
    }

    /// The current step size.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// `count` candidates drawn from N(mean, sigma^2 C).
    pub fn ask(&mut self, count: usize) -> Vec<Vec<f64>> {
        let n = self.mean.len();
        let eig = SymmetricEigen::new(self.c.clone());
        let d = eig.eigenvalues.map(|v| v.max(1e-300).sqrt());
        self.bd = &eig.eigenvectors * DMatrix::from_diagonal(&d);
        self.c_inv_sqrt = &eig.eigenvectors * DMatrix::from_diagonal(&d.map(|v| 1.0 / v)) * eig.eigenvectors.transpose();
        (0..count)
            .map(|_| {
                let z = DVector::from_fn(n, |_, _| StandardNormal.sample(&mut self.rng));
                (&self.mean + self.sigma * (&self.bd * z)).as_slice().to_vec()
            })
            .collect()
    }

    /// Updates the distribution from a full generation of `ask` (lambda candidates) and their
    /// costs; NaN counts as +inf, and ties keep the candidates' order.
    pub fn tell(&mut self, candidates: &[Vec<f64>], costs: &[f64]) {
        let n = self.mean.len() as f64;
        let mut order: Vec<usize> = (0..candidates.len()).collect();
        let key = |i: usize| if costs[i].is_nan() { f64::INFINITY } else { costs[i] };
        order.sort_by(|&a, &b| key(a).total_cmp(&key(b)).then(a.cmp(&b)));
        let old = self.mean.clone();
        let ys: Vec<DVector<f64>> = order.iter().take(self.weights.len()).map(|&i| (DVector::from_column_slice(&candidates[i]) - &old) / self.sigma).collect();
        let yw = ys.iter().zip(&self.weights).fold(DVector::zeros(old.len()), |acc, (y, w)| acc + y * *w);
        self.mean = &old + self.sigma * &yw;

        let mueff = self.mueff;
        let cc = (4.0 + mueff / n) / (n + 4.0 + 2.0 * mueff / n);
        let cs = (mueff + 2.0) / (n + mueff + 5.0);
        let c1 = 2.0 / ((n + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((n + 2.0).powi(2) + mueff));
        let damps = 1.0 + 2.0 * (((mueff - 1.0) / (n + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        let chi_n = n.sqrt() * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));

        self.generation += 1;
        self.ps = (1.0 - cs) * &self.ps + (cs * (2.0 - cs) * mueff).sqrt() * (&self.c_inv_sqrt * &yw);
        let ps_norm = self.ps.norm();
        let hsig = ps_norm / (1.0 - (1.0 - cs).powi(2 * self.generation as i32)).sqrt() / chi_n < 1.4 + 2.0 / (n + 1.0);
        let h = if hsig { 1.0 } else { 0.0 };
        self.pc = (1.0 - cc) * &self.pc + h * (cc * (2.0 - cc) * mueff).sqrt() * &yw;
        let rank_mu = ys.iter().zip(&self.weights).fold(DMatrix::zeros(old.len(), old.len()), |acc, (y, w)| acc + *w * y * y.transpose());
        let rank_one = &self.pc * self.pc.transpose() + (1.0 - h) * cc * (2.0 - cc) * &self.c;
        self.c = (1.0 - c1 - cmu) * &self.c + c1 * rank_one + cmu * rank_mu;
        self.c = (&self.c + self.c.transpose()) * 0.5;
        self.sigma *= ((cs / damps) * (ps_norm / chi_n - 1.0)).exp();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Best cost found on `f` within `budget` evaluations from `start`.
    fn minimise(f: impl Fn(&[f64]) -> f64, start: Vec<f64>, sigma: f64, budget: usize, seed: u64) -> (f64, Vec<f64>) {
        let mut es = Cmaes::new(start.clone(), sigma, seed);
        let mut best = (f(&start), start);
        let mut used = 1;
        while used + es.lambda() <= budget {
            let xs = es.ask(es.lambda());
            let fs: Vec<f64> = xs.iter().map(|x| f(x)).collect();
            used += xs.len();
            for (x, c) in xs.iter().zip(&fs) {
                if *c < best.0 {
                    best = (*c, x.clone());
                }
            }
            es.tell(&xs, &fs);
        }
        best
    }

    #[test]
    fn finds_a_shifted_sphere_in_five_dimensions() {
        let centre = [1.0, -2.0, 0.5, 3.0, -1.5];
        let sphere = |x: &[f64]| x.iter().zip(&centre).map(|(a, c)| (a - c).powi(2)).sum::<f64>();
        let (cost, x) = minimise(sphere, vec![0.0; 5], 1.0, 3000, 1);
        assert!(cost < 1e-8, "{cost}");
        assert!(x.iter().zip(&centre).all(|(a, c)| (a - c).abs() < 1e-3), "{x:?}");
    }

    #[test]
    fn finds_the_rosenbrock_valley_in_two_dimensions() {
        let rosen = |x: &[f64]| 100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2);
        let (cost, x) = minimise(rosen, vec![-1.0, 2.0], 0.5, 3000, 3);
        assert!(cost < 1e-6, "{cost}");
        assert!((x[0] - 1.0).abs() < 1e-2 && (x[1] - 1.0).abs() < 1e-2, "{x:?}");
    }

    #[test]
    fn the_same_seed_draws_the_same_candidates() {
        let (mut a, mut b) = (Cmaes::new(vec![0.0; 3], 0.3, 9), Cmaes::new(vec![0.0; 3], 0.3, 9));
        assert_eq!(a.ask(6), b.ask(6));
        assert_ne!(a.ask(6), Cmaes::new(vec![0.0; 3], 0.3, 10).ask(6));
    }
}
