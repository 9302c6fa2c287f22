// Seeded random test problems for the Riccati solvers, shared by the unit tests
// (`lti::test_systems`) and the scipy oracle test (`tests/care_scipy.rs`, which includes
// this file with `include!`), so that both see exactly the same systems.
// No `rand` crate: SplitMix64 with Box–Muller normals.

/// SplitMix64 generator with standard-normal samples.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Standard normal (Box–Muller, one sample per call).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    /// r×c matrix of standard-normal entries.
    pub fn matrix(&mut self, r: usize, c: usize) -> nalgebra::DMatrix<f64> {
        let mut m = nalgebra::DMatrix::zeros(r, c);
        for j in 0..c {
            for i in 0..r {
                m[(i, j)] = self.normal();
            }
        }
        m
    }
    /// A random matrix shifted so that its eigenvalues have real parts ≤ −0.5.
    pub fn stable_matrix(&mut self, n: usize) -> nalgebra::DMatrix<f64> {
        let a = self.matrix(n, n) / (n as f64).sqrt();
        let abscissa = a.complex_eigenvalues().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        a - nalgebra::DMatrix::identity(n, n) * (abscissa + 0.5)
    }
}

/// Which Riccati equation a problem poses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// AᵀP + PA − (PB+S)R⁻¹(BᵀP+Sᵀ) + Q = 0; `b` is B.
    Control,
    /// AP + PAᵀ − PCᵀR⁻¹CP + Q = 0; `b` is C.
    Filter,
}

/// One random Riccati problem.
pub struct Problem {
    pub form: Form,
    pub a: nalgebra::DMatrix<f64>,
    /// B (control form) or C (filter form).
    pub b: nalgebra::DMatrix<f64>,
    pub q: nalgebra::DMatrix<f64>,
    pub r: nalgebra::DMatrix<f64>,
    pub s: Option<nalgebra::DMatrix<f64>>,
}

/// Sizes of the random problems: every n from 1 to 20, then more of the larger ones.
pub const SIZES: [usize; 28] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 20, 16, 8, 20, 3, 10, 20, 5];

/// 28 problems (seed 20240601): by index i, i % 3 = 0 is the control form without cross
/// term, 1 the control form with a cross term S, 2 the filter form. A has entries N(0, 1)/√n
/// times a scale in {1, 10, 0.1} (so some eigenvalues are unstable); B, C are generic
/// (controllable, observable); Q may be rank deficient (rank 1..n); for the cross term,
/// [Q S; Sᵀ R] is a random positive definite matrix, so Q − SR⁻¹Sᵀ ⪰ 0.
pub fn care_problems() -> Vec<Problem> {
    let mut rng = Rng::new(20240601);
    let mut out = Vec::new();
    for (i, &n) in SIZES.iter().enumerate() {
        let scale = [1.0, 10.0, 1.0, 0.1][i % 4];
        let a = rng.matrix(n, n) * (scale / (n as f64).sqrt());
        let m = 1 + rng.below(n.min(4));
        match i % 3 {
            0 => {
                let b = rng.matrix(n, m);
                let p = 1 + rng.below(n);
                let f = rng.matrix(p, n);
                let q = f.transpose() * &f;
                let g = rng.matrix(m, m);
                let r = g.transpose() * &g + nalgebra::DMatrix::identity(m, m) * 0.5;
                out.push(Problem { form: Form::Control, a, b, q, r, s: None });
            }
            1 => {
                let b = rng.matrix(n, m);
                let w = rng.matrix(n + m, n + m);
                let mut big = w.transpose() * &w / ((n + m) as f64);
                for k in 0..(n + m) {
                    big[(k, k)] += if k < n { 0.05 } else { 0.5 };
                }
                let q = big.view((0, 0), (n, n)).clone_owned();
                let s = big.view((0, n), (n, m)).clone_owned();
                let r = big.view((n, n), (m, m)).clone_owned();
                out.push(Problem { form: Form::Control, a, b, q, r, s: Some(s) });
            }
            _ => {
                let p = 1 + rng.below(n.min(3));
                let c = rng.matrix(p, n);
                let k = 1 + rng.below(n);
                let g = rng.matrix(n, k);
                let q = &g * g.transpose();
                let h = rng.matrix(p, p);
                let r = h.transpose() * &h + nalgebra::DMatrix::identity(p, p) * 0.2;
                out.push(Problem { form: Form::Filter, a, b: c, q, r, s: None });
            }
        }
    }
    out
}
