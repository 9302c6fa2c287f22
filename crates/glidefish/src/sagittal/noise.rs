//! A small deterministic Gaussian generator for measurement noise: xorshift64* for uniform
//! numbers (Vigna 2016) and the Box–Muller transform. The same seed gives the same noise on
//! every machine; it is not a cryptographic or high-quality statistical generator, only a
//! reproducible one (tests check its mean and variance).

/// Zero-mean Gaussian samples with a given standard deviation.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianNoise {
    state: u64,
    sigma: f64,
    spare: Option<f64>,
}

impl GaussianNoise {
    /// A generator of N(0, σ²) samples from `seed` (any value; 0 is remapped).
    pub fn new(seed: u64, sigma: f64) -> Self {
        // splitmix64 of the seed, so that nearby seeds give unrelated streams and 0 is valid.
        let z = crate::ensemble::splitmix64(seed);
        GaussianNoise { state: if z == 0 { 0x2545_F491_4F6C_DD1D } else { z }, sigma, spare: None }
    }

    /// The standard deviation σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// A uniform number in (0, 1) (xorshift64*).
    pub fn uniform(&mut self) -> f64 {
        let mut x = self.state;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.state = x;
        let r = x.wrapping_mul(0x2545_F491_4F6C_DD1D);
        // 53 high bits, shifted off zero
        ((r >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number (Box–Muller, both values used).
    pub fn standard(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// A N(0, σ²) sample.
    pub fn sample(&mut self) -> f64 {
        if self.sigma == 0.0 {
            return 0.0;
        }
        self.sigma * self.standard()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_and_determinism() {
        let mut g = GaussianNoise::new(7, 2.0);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| g.sample()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // standard errors: σ/√n ≈ 0.0045 for the mean, σ²√(2/n) ≈ 0.013 for the variance
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 4.0).abs() < 0.08, "variance {var}");
        let mut h = GaussianNoise::new(7, 2.0);
        assert_eq!(h.sample(), xs[0]);
        assert_ne!(GaussianNoise::new(8, 2.0).sample(), xs[0]);
    }
}
