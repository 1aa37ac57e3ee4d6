//! Adhesion that varies along a tape: a seeded lognormal field over the arc length s.
//!
//! Peel tests never give a flat trace: the force of a 180° peel of a surgical tape wanders
//! around its mean by tens of percent as the front crosses skin texture, hair, moist and
//! dry patches, and the adhesive's own stick–slip. The model draws the adhesion energy
//! along the tape as
//!
//! G(s) = G₀ · exp(σ·z(s) − σ²/2),
//!
//! with z a zero-mean, unit-variance Gaussian field, so that G is lognormal with mean G₀
//! (E[exp(σz)] = exp(σ²/2)) and never negative. z is an AR(1) (discretely sampled
//! Ornstein–Uhlenbeck) sequence on nodes every h = 0.5 mm, z₀ ~ N(0, 1),
//! z_{k+1} = ρ·z_k + √(1 − ρ²)·ε_k with ρ = exp(−h/ℓ), so its correlation between two
//! nodes Δs apart is exp(−|Δs|/ℓ). Between nodes it is interpolated linearly and divided
//! by the interpolation's own standard deviation √((1−t)² + t² + 2t(1−t)ρ), which keeps
//! z exactly unit-variance everywhere (a plain linear interpolation would dip to
//! √((1+ρ)/2) ≈ 0.94 between nodes) and continuous.
//!
//! Parameters (assumptions of this model):
//! - σ = 0.3: 180° peel traces of surgical tapes on skin and on rolls fluctuate by tens of
//!   percent around their mean; σ = 0.3 gives a coefficient of variation of G of
//!   √(exp(σ²) − 1) ≈ 31 %, and a 5–95 % range of about 0.6·G₀ to 1.6·G₀.
//! - ℓ = 2 mm: the scale of skin texture (furrows and hair follicles are a few millimetres
//!   apart) and of the stick–slip period of acrylic adhesives at slow peel rates.
//! - h = 0.5 mm: a quarter of ℓ, finer than the nail's 3 mm edge.
//!
//! The draws come from their own ChaCha8 stream (the scenario seed XOR [`STREAM`]), so the
//! field neither shifts nor is shifted by the sensors' noise or the scanner.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// σ of ln G, the spread of the adhesion energy along a tape.
pub const SIGMA: f64 = 0.3;
/// Correlation length ℓ of the field, m.
pub const CORRELATION_LENGTH: f64 = 0.002;
/// Node spacing h of the field, m.
pub const NODE_SPACING: f64 = 0.0005;
/// XOR-ed into the scenario seed to give the field its own random stream.
pub const STREAM: u64 = 0xAD4E;
/// Most nodes a field holds (500 m of tape): bounds the memory a bad length can ask for.
const MAX_NODES: usize = 1_000_000;

/// The adhesion energy along a tape, J/m², as a function of the arc length s from its end.
#[derive(Clone, Debug, PartialEq)]
pub struct AdhesionField {
    mean: f64,
    sigma: f64,
    rho: f64,
    /// z at s = k·h.
    nodes: Vec<f64>,
}

impl AdhesionField {
    /// The same energy `g` everywhere.
    pub fn uniform(g: f64) -> Self {
        AdhesionField {
            mean: g,
            sigma: 0.0,
            rho: 1.0,
            nodes: vec![0.0],
        }
    }

    /// The model's field with mean `mean` over `length` of tape (m), σ = [`SIGMA`] and
    /// ℓ = [`CORRELATION_LENGTH`], drawn from `seed` (the caller XORs in [`STREAM`]).
    pub fn seeded(mean: f64, length: f64, seed: u64) -> Self {
        Self::new(mean, SIGMA, CORRELATION_LENGTH, length, seed)
    }

    /// A field of mean `mean`, spread `sigma` of ln G, correlation length `correlation`
    /// (m) over `length` (m), drawn from `seed`. Beyond `length` (and before 0) the value
    /// at the nearest end holds. Non-finite or negative spreads and lengths count as 0; a
    /// correlation length of 0 or less gives independent nodes.
    pub fn new(mean: f64, sigma: f64, correlation: f64, length: f64, seed: u64) -> Self {
        let sigma = if sigma.is_finite() { sigma.abs() } else { 0.0 };
        let length = if length.is_finite() {
            length.max(0.0)
        } else {
            0.0
        };
        let n = ((length / NODE_SPACING).ceil() as usize + 1).min(MAX_NODES);
        let rho = if correlation > 0.0 {
            (-NODE_SPACING / correlation).exp()
        } else {
            0.0
        };
        let kick = (1.0 - rho * rho).sqrt();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut draw = || -> f64 { StandardNormal.sample(&mut rng) };
        let mut nodes = Vec::with_capacity(n);
        let mut z = draw();
        nodes.push(z);
        for _ in 1..n {
            z = rho * z + kick * draw();
            nodes.push(z);
        }
        AdhesionField {
            mean,
            sigma,
            rho,
            nodes,
        }
    }

    /// The mean energy G₀, J/m².
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// σ of ln G.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The unit Gaussian field z at `s` (m from the end).
    pub fn z(&self, s: f64) -> f64 {
        let last = self.nodes.len() - 1;
        let x = if s.is_finite() {
            (s / NODE_SPACING).clamp(0.0, last as f64)
        } else {
            0.0
        };
        let k = (x.floor() as usize).min(last);
        let t = x - k as f64;
        if k == last || t == 0.0 {
            return self.nodes[k];
        }
        let (a, b) = (self.nodes[k], self.nodes[k + 1]);
        let sd = ((1.0 - t).powi(2) + t * t + 2.0 * t * (1.0 - t) * self.rho).sqrt();
        ((1.0 - t) * a + t * b) / sd
    }

    /// The adhesion energy at `s` (m from the end), J/m²: G₀·exp(σ·z(s) − σ²/2).
    pub fn at(&self, s: f64) -> f64 {
        if self.sigma == 0.0 {
            return self.mean;
        }
        self.mean * (self.sigma * self.z(s) - 0.5 * self.sigma * self.sigma).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples of G every 0.1 mm over `length`.
    fn samples(f: &AdhesionField, length: f64) -> Vec<f64> {
        let n = (length / 1e-4) as usize;
        (0..n).map(|i| f.at(i as f64 * 1e-4)).collect()
    }

    fn mean_std(v: &[f64]) -> (f64, f64) {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64;
        (m, var.sqrt())
    }

    #[test]
    fn over_a_long_tape_the_energy_is_lognormal_around_its_mean() {
        // 20 m of tape is 10,000 correlation lengths: the sample mean of ln G is within
        // σ·√(2ℓ/L) ≈ 0.004 of its expectation, so these bounds are ~10 standard errors.
        let (g0, length) = (120.0, 20.0);
        let f = AdhesionField::seeded(g0, length, 11);
        let g = samples(&f, length);
        let (m, _) = mean_std(&g);
        assert!((m / g0 - 1.0).abs() < 0.03, "mean {m} vs {g0}");
        let logs: Vec<f64> = g.iter().map(|x| (x / g0).ln()).collect();
        let (lm, ls) = mean_std(&logs);
        assert!((ls - SIGMA).abs() < 0.015, "σ of ln G {ls}");
        assert!((lm + SIGMA * SIGMA / 2.0).abs() < 0.03, "mean of ln G {lm}");
        // The coefficient of variation of a lognormal: √(exp(σ²) − 1) ≈ 0.307.
        let (_, sd) = mean_std(&g);
        let cv = (SIGMA * SIGMA).exp_m1().sqrt();
        assert!((sd / m - cv).abs() < 0.03, "CV {} vs {cv}", sd / m);
    }

    #[test]
    fn neighbours_are_correlated_over_the_correlation_length_only() {
        let f = AdhesionField::seeded(1.0, 20.0, 5);
        let corr = |lag: f64| {
            let n = 100_000;
            let (a, b): (Vec<f64>, Vec<f64>) = (0..n)
                .map(|i| {
                    let s = i as f64 * 1.9e-4;
                    (f.z(s), f.z(s + lag))
                })
                .unzip();
            let (ma, sa) = mean_std(&a);
            let (mb, sb) = mean_std(&b);
            a.iter()
                .zip(&b)
                .map(|(x, y)| (x - ma) * (y - mb))
                .sum::<f64>()
                / (n as f64 * sa * sb)
        };
        // exp(−Δs/ℓ): 0.78 at 0.5 mm (a little more between nodes, which the linear
        // interpolation smooths), 0.37 at 2 mm, 0.007 at 10 mm.
        let (near, at_l, far) = (corr(0.0005), corr(0.002), corr(0.01));
        assert!((0.75..0.9).contains(&near), "{near}");
        assert!((at_l - 0.37).abs() < 0.06, "{at_l}");
        assert!(far.abs() < 0.05, "{far}");
    }

    #[test]
    fn the_same_seed_gives_the_same_field_and_another_seed_another() {
        let a = samples(&AdhesionField::seeded(80.0, 0.1, 3), 0.1);
        let b = samples(&AdhesionField::seeded(80.0, 0.1, 3), 0.1);
        let c = samples(&AdhesionField::seeded(80.0, 0.1, 4), 0.1);
        assert_eq!(a, b);
        let differ = a
            .iter()
            .zip(&c)
            .filter(|(x, y)| (*x - *y).abs() > 1.0)
            .count();
        assert!(differ > a.len() / 2, "only {differ} of {} differ", a.len());
    }

    #[test]
    fn the_field_is_continuous_and_bad_input_gives_a_usable_field() {
        let f = AdhesionField::seeded(100.0, 0.05, 9);
        for i in 0..5000 {
            let s = i as f64 * 1e-5;
            let jump = (f.at(s + 1e-6) - f.at(s)).abs();
            assert!(jump < 1.0, "G jumps by {jump} J/m² at {s}");
        }
        assert_eq!(f.at(-1.0), f.at(0.0), "before the end: the end's value");
        assert_eq!(f.at(1.0), f.at(0.05), "past the length: the last value");
        assert!(f.at(f64::NAN).is_finite());
        let g = AdhesionField::new(100.0, f64::NAN, 0.002, f64::INFINITY, 1);
        assert_eq!(g.at(0.3), 100.0);
        assert_eq!(AdhesionField::uniform(60.0).at(0.01), 60.0);
    }
}
