//! Continuous turbulence: Dryden and von Kármán vertical gust spectra, their shaping filters as
//! continuous-time state space, a seeded white-noise source and the filter's ZOH
//! discretisation.
//!
//! # Conventions
//!
//! The spectra Φ(ω) are those of MIL-F-8785C §3.7.2 (and MIL-HDBK-1797 Appendix A,
//! 14 CFR 25.341(b) / CS 25.341(b) for von Kármán) written in time frequency ω = U Ω (rad/s,
//! U the true airspeed, Ω the spatial frequency): they are *one-sided*, σ² = ∫_0^∞ Φ(ω) dω.
//!
//! The filter input is unit-intensity white noise n(t), E[n(t) n(t+τ)] = δ(τ), i.e. two-sided
//! PSD 1 in the convention σ² = (1/2π) ∫_{-∞}^{∞} S(ω) dω. For the output to have rms σ the
//! filter G must then satisfy |G(iω)|² = π Φ(ω): G(s) = √π H(s), with H(s) the MIL-F-8785C
//! form (|H|² = Φ, which presumes input of one-sided PSD 1, i.e. E[n n] = π δ). So the filters
//! here carry the extra √π, and [`ShapingFilter::one_sided_psd`] returns |G|²/π for comparison
//! with Φ.
//!
//! Sampled, n(t) is held constant over each step of length dt at values of variance 1/dt
//! ([`white_noise`]): the held signal has two-sided PSD sinc²(ω dt/2) -> 1 for ω dt << 1, so
//! the filtered output has rms σ up to a discretisation loss that is small once dt is well
//! below the filter time constant L/U ([`DiscreteFilter::stationary_variance`] gives the exact
//! value for the held input).
//!
//! Both filters have relative degree 1, so dw_g/dt contains the white input itself
//! (dw/dt = C A x + C B n): the second output is exact for the model but has unbounded
//! variance in continuous time; sampled, it is a finite signal whose rms grows like 1/√dt.

use std::f64::consts::PI;

use nalgebra::DMatrix;
use num_complex::Complex64;

/// Default von Kármán scale, m: 2500 ft (CS 25.341(b)(2), MIL-F-8785C above 2000 ft).
pub const DEFAULT_VON_KARMAN_SCALE: f64 = 762.0;

/// Default Dryden scale, m: 1750 ft (MIL-F-8785C §3.7.2.1, medium/high altitude).
pub const DEFAULT_DRYDEN_SCALE: f64 = 533.4;

/// The von Kármán constant a = 1.339 of Φ(ω) (a = Γ(1/3)/(√π Γ(5/6)) ≈ 1.3390).
pub const VON_KARMAN_A: f64 = 1.339;

/// Numerator and denominator of the 3rd-order rational approximation of the vertical
/// von Kármán filter, ascending powers of x = (L/U) s (Hoblit, "Gust Loads on Aircraft:
/// Concepts and Applications", AIAA 1988; the same coefficients appear in MIL-HDBK-1797
/// Appendix A, written there with that document's own scale-length symbol):
/// H(s) = σ sqrt(L/(πU)) (1 + 2.618x)(1 + 0.1298x) / ((1 + 2.083x)(1 + 0.823x)(1 + 0.0898x)).
/// Measured against the exact spectrum ([`von_karman_approximation_error`], tests/suite/gust_inputs.rs):
/// within 0.91 % for L ω/U <= 1, 1.65 % <= 3, 4.51 % <= 10, 10.4 % <= 30; the filter's
/// variance is 0.9623 σ² (rms 1.9 % low), the ω^-2 tail missing the ω^-5/3 one.
pub const VON_KARMAN_NUM: [f64; 3] = [1.0, 2.7478, 0.3398];
pub const VON_KARMAN_DEN: [f64; 4] = [1.0, 2.9958, 1.9754, 0.1539];

/// Dryden: H(s) = σ sqrt(L/(πU)) (1 + √3 x)/(1 + x)², x = (L/U) s (MIL-F-8785C Table V).
const SQRT3: f64 = 1.732_050_807_568_877_2;

/// One-sided Dryden vertical spectrum (MIL-F-8785C Eq. for Φ_w), m²/s² per rad/s:
/// Φ(ω) = σ² (L/(πU)) (1 + 3 (Lω/U)²)/(1 + (Lω/U)²)².
pub fn dryden_spectrum(omega: f64, sigma: f64, scale: f64, airspeed: f64) -> f64 {
    let x2 = (scale * omega / airspeed).powi(2);
    sigma * sigma * scale / (PI * airspeed) * (1.0 + 3.0 * x2) / (1.0 + x2).powi(2)
}

/// One-sided von Kármán vertical spectrum (MIL-F-8785C; CS 25.341(b)(2)), m²/s² per rad/s:
/// Φ(ω) = σ² (L/(πU)) (1 + (8/3)(1.339 Lω/U)²)/(1 + (1.339 Lω/U)²)^(11/6).
pub fn von_karman_spectrum(omega: f64, sigma: f64, scale: f64, airspeed: f64) -> f64 {
    let x2 = (VON_KARMAN_A * scale * omega / airspeed).powi(2);
    sigma * sigma * scale / (PI * airspeed) * (1.0 + 8.0 / 3.0 * x2) / (1.0 + x2).powf(11.0 / 6.0)
}

/// A single-input continuous-time filter dx/dt = A x + B n, y = C x + D n, with outputs
/// y = [w_g, dw_g/dt] (m/s, m/s²) and n unit-intensity white noise (see the module notes).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapingFilter {
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
}

/// The Dryden vertical filter G(s) = √π σ sqrt(L/(πU)) (1 + √3 (L/U) s)/(1 + (L/U) s)²
/// (2 states; exact: |G|²/π = [`dryden_spectrum`]).
pub fn dryden_filter(sigma: f64, scale: f64, airspeed: f64) -> ShapingFilter {
    rational_filter(sigma, scale, airspeed, &[1.0, SQRT3], &[1.0, 2.0, 1.0])
}

/// The von Kármán vertical filter from the 3rd-order rational approximation
/// ([`VON_KARMAN_NUM`], [`VON_KARMAN_DEN`]); [`von_karman_approximation_error`] measures it.
pub fn von_karman_filter(sigma: f64, scale: f64, airspeed: f64) -> ShapingFilter {
    rational_filter(sigma, scale, airspeed, &VON_KARMAN_NUM, &VON_KARMAN_DEN)
}

/// G(s) = √π σ sqrt(L/(πU)) N(x)/D(x), x = (L/U) s, N and D in ascending powers of x with
/// deg N < deg D and D(0) = 1, in controllable canonical form (states x1 .. xm with
/// dx_i/dt = x_{i+1}, the input entering the last equation).
pub fn rational_filter(
    sigma: f64,
    scale: f64,
    airspeed: f64,
    num: &[f64],
    den: &[f64],
) -> ShapingFilter {
    let m = den.len() - 1;
    let tau = scale / airspeed;
    let gain = sigma * (scale / airspeed).sqrt();
    // Polynomials in s: coefficient of s^i is c_i τ^i; make the denominator monic.
    let lead = den[m] * tau.powi(m as i32);
    let mut a = DMatrix::zeros(m, m);
    for i in 0..m - 1 {
        a[(i, i + 1)] = 1.0;
    }
    for (j, dj) in den.iter().take(m).enumerate() {
        a[(m - 1, j)] = -dj * tau.powi(j as i32) / lead;
    }
    let mut b = DMatrix::zeros(m, 1);
    b[(m - 1, 0)] = 1.0;
    let mut c1 = DMatrix::zeros(1, m);
    for (j, nj) in num.iter().enumerate() {
        c1[(0, j)] = gain * nj * tau.powi(j as i32) / lead;
    }
    let mut c = DMatrix::zeros(2, m);
    c.row_mut(0).copy_from(&c1);
    c.row_mut(1).copy_from(&(&c1 * &a));
    let mut d = DMatrix::zeros(2, 1);
    d[(1, 0)] = (&c1 * &b)[(0, 0)];
    ShapingFilter { a, b, c, d }
}

impl ShapingFilter {
    /// G(iω) of the w_g output: C (iω I - A)⁻¹ B + D, evaluated through the companion form's
    /// resolvent by a complex solve.
    pub fn frequency_response(&self, omega: f64) -> Complex64 {
        let n = self.a.nrows();
        let s = Complex64::new(0.0, omega);
        let m = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
            let diag = if i == j { s } else { Complex64::new(0.0, 0.0) };
            diag - Complex64::new(self.a[(i, j)], 0.0)
        });
        let rhs = DMatrix::<Complex64>::from_fn(n, 1, |i, _| Complex64::new(self.b[(i, 0)], 0.0));
        let x = match m.lu().solve(&rhs) {
            Some(x) => x,
            None => return Complex64::new(f64::INFINITY, 0.0),
        };
        let mut y = Complex64::new(self.d[(0, 0)], 0.0);
        for i in 0..n {
            y += x[(i, 0)] * self.c[(0, i)];
        }
        y
    }

    /// |G(iω)|²/π: the one-sided spectrum of w_g in the MIL-F-8785C convention.
    pub fn one_sided_psd(&self, omega: f64) -> f64 {
        self.frequency_response(omega).norm_sqr() / PI
    }

    /// Stationary variance of w_g for unit-intensity white input: C P Cᵀ with P from the
    /// Lyapunov equation A P + P Aᵀ + B Bᵀ = 0, solved as (I ⊗ A + A ⊗ I) vec P = -vec(B Bᵀ).
    /// σ² for Dryden; the rational von Kármán filter's own variance for von Kármán.
    pub fn output_variance(&self) -> f64 {
        let n = self.a.nrows();
        let eye = DMatrix::<f64>::identity(n, n);
        let k = eye.kronecker(&self.a) + self.a.kronecker(&eye);
        let q = &self.b * self.b.transpose();
        let rhs = -DMatrix::from_column_slice(n * n, 1, q.as_slice());
        let Some(vec_p) = k.lu().solve(&rhs) else {
            return f64::INFINITY;
        };
        let p = DMatrix::from_column_slice(n, n, vec_p.as_slice());
        let c = self.c.row(0);
        (c * p * c.transpose())[(0, 0)]
    }

    /// The ZOH discretisation at step `dt` (s), for noise held over each step.
    pub fn discretize(&self, dt: f64) -> DiscreteFilter {
        let (ad, bd) = discretize_zoh(&self.a, &self.b, dt);
        DiscreteFilter {
            ad,
            bd,
            c: self.c.clone(),
            d: self.d.clone(),
            dt,
        }
    }
}

/// Zero-order-hold discretisation: exp([[A, B], [0, 0]] dt) = [[A_d, B_d], [0, I]], so
/// x\[k+1\] = A_d x\[k\] + B_d u\[k\] is exact for u constant over each step (Franklin, Powell &
/// Workman, "Digital Control of Dynamic Systems", §6.3).
pub fn discretize_zoh(a: &DMatrix<f64>, b: &DMatrix<f64>, dt: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut aug = DMatrix::zeros(n + m, n + m);
    aug.view_mut((0, 0), (n, n)).copy_from(&(a * dt));
    aug.view_mut((0, n), (n, m)).copy_from(&(b * dt));
    let e = aug.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// x\[k+1\] = A_d x\[k\] + B_d u\[k\], y\[k\] = C x\[k\] + D u\[k\] (outputs [w_g, dw_g/dt]).
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteFilter {
    pub ad: DMatrix<f64>,
    pub bd: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d: DMatrix<f64>,
    pub dt: f64,
}

impl DiscreteFilter {
    /// Runs the filter from rest over the input samples; returns [w_g, dw_g/dt] per step.
    pub fn simulate(&self, input: &[f64]) -> Vec<[f64; 2]> {
        let n = self.ad.nrows();
        let mut x = nalgebra::DVector::<f64>::zeros(n);
        let bd = self.bd.column(0).into_owned();
        let mut out = Vec::with_capacity(input.len());
        for &u in input {
            let y = &self.c * &x;
            out.push([y[0] + self.d[(0, 0)] * u, y[1] + self.d[(1, 0)] * u]);
            x = &self.ad * &x + &bd * u;
        }
        out
    }

    /// Stationary state covariance for held input of variance 1/dt: P = A_d P A_dᵀ + B_d B_dᵀ/dt,
    /// summed by doubling (P ← P + A P Aᵀ, A ← A²).
    pub fn stationary_state_covariance(&self) -> DMatrix<f64> {
        let mut p = &self.bd * self.bd.transpose() / self.dt;
        let mut a = self.ad.clone();
        for _ in 0..64 {
            let next = &p + &a * &p * a.transpose();
            let change = (&next - &p).norm();
            p = next;
            a = &a * &a;
            if change <= 1e-16 * p.norm() {
                break;
            }
        }
        p
    }

    /// Stationary variance of the sampled w_g for the held input of [`white_noise`]; σ² up to
    /// the discretisation loss.
    pub fn stationary_variance(&self) -> f64 {
        let c = self.c.row(0);
        (c * self.stationary_state_covariance() * c.transpose())[(0, 0)]
    }

    /// Correlation time T_c = Σ_k ρ_k² dt (k from -∞ to ∞, ρ the sampled w_g autocorrelation).
    /// The sample variance of a record of length T has relative standard deviation
    /// sqrt(2 T_c / T), so the rms estimate has sqrt(T_c / (2T)) (Bendat & Piersol, "Random
    /// Data", 4th ed., §8.2.1).
    pub fn correlation_time(&self) -> f64 {
        let p = self.stationary_state_covariance();
        let c = self.c.row(0).into_owned();
        let var = (&c * &p * c.transpose())[(0, 0)];
        // ρ_k = C A_d^k P Cᵀ / var; stop once the tail is negligible.
        let mut v = &p * c.transpose();
        let mut sum = 1.0;
        for _ in 0..10_000_000 {
            v = &self.ad * v;
            let rho = (&c * &v)[(0, 0)] / var;
            sum += 2.0 * rho * rho;
            if v.norm() < 1e-9 * var {
                break;
            }
        }
        sum * self.dt
    }
}

/// Worst relative error |Φ_approx/Φ - 1| of the rational von Kármán filter over reduced
/// frequencies L ω / U in [`x_min`, `x_max`], sampled log-uniformly at `points` points.
/// It depends on L ω/U only.
pub fn von_karman_approximation_error(x_min: f64, x_max: f64, points: usize) -> f64 {
    let filter = von_karman_filter(1.0, 1.0, 1.0);
    let mut worst: f64 = 0.0;
    for i in 0..points {
        let t = i as f64 / (points.max(2) - 1) as f64;
        let x = x_min * (x_max / x_min).powf(t);
        let exact = von_karman_spectrum(x, 1.0, 1.0, 1.0);
        worst = worst.max((filter.one_sided_psd(x) / exact - 1.0).abs());
    }
    worst
}

// ---- Seeded white noise -----------------------------------------------------------------

/// xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number generators",
/// ACM TOMS 47(4), 2021), seeded by SplitMix64 as its authors recommend. Integer arithmetic
/// only, so the u64 stream is identical on every platform.
#[derive(Debug, Clone)]
pub struct Xoshiro256 {
    s: [u64; 4],
}

/// SplitMix64 (Steele, Lea & Flood, OOPSLA 2014): one step, returning the next output.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Xoshiro256 {
    pub fn new(seed: u64) -> Self {
        let mut sm = seed;
        Self {
            s: [
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
                splitmix64(&mut sm),
            ],
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1): the top 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal pair by Marsaglia's polar method (Marsaglia & Bray, SIAM Review 6(3),
    /// 1964): only sqrt (correctly rounded in IEEE 754) and ln, no sin/cos.
    pub fn next_normal_pair(&mut self) -> (f64, f64) {
        loop {
            let u = 2.0 * self.next_f64() - 1.0;
            let v = 2.0 * self.next_f64() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                return (u * f, v * f);
            }
        }
    }
}

/// `n` samples of unit-intensity white noise held over steps of `dt` s (dt > 0): independent normal
/// values of variance 1/dt (see the module notes), from [`Xoshiro256`] seeded with `seed`.
///
/// Reproducible: the same seed gives the same sequence in every run; across platforms the
/// integer stream is identical and the values agree to the last bit wherever `f64::ln` does
/// (std's ln is the platform libm's, faithfully rounded on the usual targets).
pub fn white_noise(seed: u64, n: usize, dt: f64) -> Vec<f64> {
    let mut rng = Xoshiro256::new(seed);
    let scale = 1.0 / dt.sqrt();
    let mut out = Vec::with_capacity(n + 1);
    while out.len() < n {
        let (a, b) = rng.next_normal_pair();
        out.push(a * scale);
        out.push(b * scale);
    }
    out.truncate(n);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // First outputs of SplitMix64 from state 0 (Vigna's reference splitmix64.c).
        let mut s = 0u64;
        assert_eq!(splitmix64(&mut s), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64(&mut s), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn dryden_filter_is_exact() {
        let f = dryden_filter(2.0, 300.0, 150.0);
        for &w in &[0.0, 0.01, 0.3, 1.0, 10.0, 100.0] {
            let exact = dryden_spectrum(w, 2.0, 300.0, 150.0);
            assert!((f.one_sided_psd(w) / exact - 1.0).abs() < 1e-10, "ω = {w}");
        }
    }
}
