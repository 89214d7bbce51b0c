//! Least-squares calibration fits for the constants the paper identifies on the
//! bench: S and P0 of the sealed chamber (Eq. 21, Fig. 11), the antagonistic
//! stiffness k_a (Fig. 10b), an odd polynomial spring law, and the thermal time
//! constant τ_th of the sealed chamber (ERRATA 6).
//!
//! Everything works on caller-provided slices and fixed-size nalgebra matrices,
//! without allocation, in f32 or f64. Sums are taken about the sample means
//! (two passes) so that the small variation of 1/P around ~1e-5 Pa⁻¹ does not
//! drown in rounding.
//!
//! Every fit reports its quality as [`FitQuality`]: the correlation coefficient
//! R between the model's predictions and the samples (the paper quotes
//! R > 0.99 for k_a and R > 0.996 for S), the RMS residual and the sample count.
//!
//! Bad data never panics: a non-finite sample, too few points, data that do not
//! determine the parameters, or a non-physical result each return a
//! [`CalibError`] that names what is wrong.
// The checks are written `!(x > 0)` on purpose: a NaN must take the rejecting branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
use crate::{c, Real};
use core::fmt;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// Why a calibration fit was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CalibError {
    /// Fewer usable samples than the fit needs.
    TooFewPoints {
        /// Minimum number of samples.
        needed: usize,
        /// Samples given (inside the window, where the fit has one).
        got: usize,
    },
    /// A sample with a NaN or infinite component, by its index in the slice.
    NonFinite {
        /// Index of the offending sample.
        index: usize,
    },
    /// A pressure that is not a positive absolute pressure (ERRATA 5: Boyle's law
    /// needs absolute pressure; a gauge reading must have p_atm added first).
    NonPositivePressure {
        /// Index of the offending sample.
        index: usize,
        /// The pressure, Pa.
        value: f64,
    },
    /// The samples do not determine the parameters (e.g. all at one pressure).
    Degenerate {
        /// What is missing from the data.
        reason: &'static str,
    },
    /// The fit converged to a value no physical system has (S ≤ 0, P0 ≤ 0, k ≤ 0…).
    NonPhysical {
        /// Name of the fitted parameter.
        name: &'static str,
        /// Its fitted value, SI.
        value: f64,
    },
    /// A fit option is out of range.
    InvalidArgument {
        /// Name of the argument.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
}

impl fmt::Display for CalibError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CalibError::TooFewPoints { needed, got } => {
                write!(f, "too few points: the fit needs at least {needed} samples, got {got}")
            }
            CalibError::NonFinite { index } => write!(f, "non-finite sample at index {index}"),
            CalibError::NonPositivePressure { index, value } => write!(
                f,
                "sample at index {index} has pressure {value} Pa; absolute pressure must be > 0 (add p_atm to gauge readings)"
            ),
            CalibError::Degenerate { reason } => write!(f, "degenerate data: {reason}"),
            CalibError::NonPhysical { name, value } => {
                write!(f, "non-physical result: {name} = {value} (must be > 0)")
            }
            CalibError::InvalidArgument { name, value, requirement } => {
                write!(f, "invalid argument: {name} = {value} {requirement}")
            }
        }
    }
}

#[cfg(any(feature = "std", test))]
impl std::error::Error for CalibError {}

/// How well a fit describes its samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitQuality<T> {
    /// Correlation coefficient between predictions and samples (1 = perfect);
    /// 0 when either has no variation.
    pub r: T,
    /// Root-mean-square residual, in the units of the fitted quantity.
    pub rms: T,
    /// Number of samples used.
    pub n: usize,
}

/// Result of [`fit_boyle`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoyleFit<T> {
    /// Effective chamber length S = N h0 + S_inactive, m (Eq. 20).
    pub s: T,
    /// Rest pressure P0 (absolute), Pa.
    pub p0: T,
    /// Fit quality, residuals in m.
    pub quality: FitQuality<T>,
}

/// Result of [`fit_s_with_p0`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SFit<T> {
    /// Effective chamber length S, m (slope of Fig. 11b).
    pub s: T,
    /// Fit quality, residuals in m.
    pub quality: FitQuality<T>,
}

/// Result of [`fit_linear_spring`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSpringFit<T> {
    /// Antagonistic stiffness k_a, N/m (Eq. 24).
    pub k_a: T,
    /// Fit quality, residuals in N.
    pub quality: FitQuality<T>,
}

/// Result of [`fit_odd_polynomial`]: F = k1 y + k3 y³ + k5 y⁵.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OddPolyFit<T> {
    /// N/m.
    pub k1: T,
    /// N/m³.
    pub k3: T,
    /// N/m⁵ (0 for a cubic fit).
    pub k5: T,
    /// Fit quality, residuals in N.
    pub quality: FitQuality<T>,
}

/// Result of [`fit_tau_th`]: P(t) = p_inf + p_step e^{−(t − t0)/τ_th}.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalFit<T> {
    /// Thermal time constant τ_th, s.
    pub tau_th: T,
    /// Pressure the chamber settles to, Pa.
    pub p_inf: T,
    /// P(t0) − p_inf, Pa (positive after a compression).
    pub p_step: T,
    /// Time of the first sample, s.
    pub t0: T,
    /// Fit quality, residuals in Pa.
    pub quality: FitQuality<T>,
}

fn to_f64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

fn from_usize<T: Real>(n: usize) -> T {
    c::<T>(n as f64)
}

/// Rejects the first sample with a non-finite component.
fn check_finite<T: Real>(samples: &[(T, T)]) -> Result<(), CalibError> {
    match samples
        .iter()
        .position(|(a, b)| !(a.is_finite() && b.is_finite()))
    {
        Some(index) => Err(CalibError::NonFinite { index }),
        None => Ok(()),
    }
}

/// Rejects the first non-positive pressure (second component when `second`).
fn check_pressure<T: Real>(samples: &[(T, T)], second: bool) -> Result<(), CalibError> {
    for (index, s) in samples.iter().enumerate() {
        let p = if second { s.1 } else { s.0 };
        if !(p > T::zero()) {
            return Err(CalibError::NonPositivePressure {
                index,
                value: to_f64(p),
            });
        }
    }
    Ok(())
}

fn check_count(needed: usize, got: usize) -> Result<(), CalibError> {
    if got < needed {
        Err(CalibError::TooFewPoints { needed, got })
    } else {
        Ok(())
    }
}

fn positive<T: Real>(name: &'static str, value: T) -> Result<T, CalibError> {
    if value > T::zero() && value.is_finite() {
        Ok(value)
    } else {
        Err(CalibError::NonPhysical {
            name,
            value: to_f64(value),
        })
    }
}

fn check_window<T: Real>(y_max: T) -> Result<(), CalibError> {
    if y_max > T::zero() && y_max.is_finite() {
        Ok(())
    } else {
        Err(CalibError::InvalidArgument {
            name: "y_max",
            value: to_f64(y_max),
            requirement: "must be a positive finite half-window, m",
        })
    }
}

/// Quality of predictions `model(x)` against observations over the samples
/// selected by `keep`, by three passes (means, centred sums, residuals).
/// Public for fits made elsewhere (the CLI's fingertip fit), so that every
/// fit reports R and the rms residual the same way.
pub fn quality<T: Real>(
    samples: &[(T, T)],
    keep: impl Fn(&(T, T)) -> bool,
    model: impl Fn(T) -> T,
) -> FitQuality<T> {
    let mut n = 0usize;
    let (mut mp, mut mo) = (T::zero(), T::zero());
    for s in samples.iter().filter(|s| keep(s)) {
        n += 1;
        mp += model(s.0);
        mo += s.1;
    }
    if n == 0 {
        return FitQuality {
            r: T::zero(),
            rms: T::zero(),
            n,
        };
    }
    let nn = from_usize::<T>(n);
    mp /= nn;
    mo /= nn;
    let (mut spp, mut soo, mut spo, mut sse) = (T::zero(), T::zero(), T::zero(), T::zero());
    for s in samples.iter().filter(|s| keep(s)) {
        let p = model(s.0);
        let (dp, d_o) = (p - mp, s.1 - mo);
        spp += dp * dp;
        soo += d_o * d_o;
        spo += dp * d_o;
        sse += (s.1 - p) * (s.1 - p);
    }
    let den = (spp * soo).sqrt();
    let r = if den > T::zero() {
        spo / den
    } else {
        T::zero()
    };
    FitQuality {
        r,
        rms: (sse / nn).sqrt(),
        n,
    }
}

/// Fits S and P0 jointly from (absolute pressure, displacement) pairs (Eq. 21).
///
/// y = S (P − P0)/P = S − S P0 · (1/P) is a straight line in the regressor 1/P
/// with intercept S and slope −S P0, so one linear least-squares fit gives both,
/// without needing a rest reading the paper takes as known.
pub fn fit_boyle<T: Real>(samples: &[(T, T)]) -> Result<BoyleFit<T>, CalibError> {
    check_finite(samples)?;
    check_pressure(samples, false)?;
    check_count(3, samples.len())?;
    let nn = from_usize::<T>(samples.len());
    let (mut mv, mut my) = (T::zero(), T::zero());
    for &(p, y) in samples {
        mv += T::one() / p;
        my += y;
    }
    mv /= nn;
    my /= nn;
    let (mut svv, mut svy) = (T::zero(), T::zero());
    for &(p, y) in samples {
        let dv = T::one() / p - mv;
        svv += dv * dv;
        svy += dv * (y - my);
    }
    // 1/P identical to rounding: no slope to fit.
    let eps = T::default_epsilon() * mv;
    if !(svv > nn * eps * eps) {
        return Err(CalibError::Degenerate {
            reason: "all pressures are equal; Boyle's law needs a range of displacements",
        });
    }
    let slope = svy / svv;
    let s = positive("S", my - slope * mv)?;
    let p0 = positive("P0", -slope / s)?;
    let quality = quality(samples, |_| true, |p| s * (p - p0) / p);
    Ok(BoyleFit { s, p0, quality })
}

/// Fits S with a known rest pressure P0, the paper's method (Eq. 21, Fig. 11):
/// y = S ρ with ρ = (P − P0)/P, a line through the origin.
pub fn fit_s_with_p0<T: Real>(samples: &[(T, T)], p0: T) -> Result<SFit<T>, CalibError> {
    if !(p0 > T::zero() && p0.is_finite()) {
        return Err(CalibError::InvalidArgument {
            name: "p0",
            value: to_f64(p0),
            requirement: "must be a positive absolute pressure, Pa",
        });
    }
    check_finite(samples)?;
    check_pressure(samples, false)?;
    check_count(2, samples.len())?;
    let (mut srr, mut sry) = (T::zero(), T::zero());
    for &(p, y) in samples {
        let r = crate::gas::rho(p0, p);
        srr += r * r;
        sry += r * y;
    }
    if !(srr > T::zero()) {
        return Err(CalibError::Degenerate {
            reason: "every pressure equals P0, so ρ = 0 everywhere",
        });
    }
    let s = positive("S", sry / srr)?;
    let quality = quality(samples, |_| true, |p| s * crate::gas::rho(p0, p));
    Ok(SFit { s, quality })
}

/// Least-squares slope through the origin of (y, F) pairs with |y| ≤ `y_max`,
/// the paper's k_a (Fig. 10b, Eq. 24). Samples outside the window are ignored,
/// but must still be finite.
///
/// Through the origin because F_a is odd (ERRATA 3): an intercept would only
/// absorb load-cell offset, which belongs in the bench's zeroing, not in k_a.
pub fn fit_linear_spring<T: Real>(
    samples: &[(T, T)],
    y_max: T,
) -> Result<LinearSpringFit<T>, CalibError> {
    check_window(y_max)?;
    check_finite(samples)?;
    let inside = |s: &(T, T)| s.0.abs() <= y_max;
    let (mut n, mut syy, mut syf) = (0usize, T::zero(), T::zero());
    for s in samples.iter().filter(|s| inside(s)) {
        n += 1;
        syy += s.0 * s.0;
        syf += s.0 * s.1;
    }
    check_count(2, n)?;
    if !(syy > T::zero()) {
        return Err(CalibError::Degenerate {
            reason: "every displacement in the window is 0",
        });
    }
    let k_a = positive("k_a", syf / syy)?;
    let quality = quality(samples, inside, |y| k_a * y);
    Ok(LinearSpringFit { k_a, quality })
}

/// Least-squares odd polynomial F = k1 y + k3 y³ (+ k5 y⁵) over |y| ≤ `y_max`;
/// `order` is 3 or 5.
///
/// The normal equations are built in the odd Legendre basis P1, P3, P5 of
/// z = y / y_max, which is nearly orthogonal on the window (the monomial basis
/// has a Gram condition number ~1e4, too much for f32), solved by Cholesky and
/// then converted back: z = P1, z³ = (2 P3 + 3 P1)/5, z⁵ = (8 P5 + 28 P3 + 27 P1)/63.
pub fn fit_odd_polynomial<T: Real>(
    samples: &[(T, T)],
    y_max: T,
    order: u8,
) -> Result<OddPolyFit<T>, CalibError> {
    if order != 3 && order != 5 {
        return Err(CalibError::InvalidArgument {
            name: "order",
            value: order as f64,
            requirement: "must be 3 or 5",
        });
    }
    check_window(y_max)?;
    check_finite(samples)?;
    let inside = |s: &(T, T)| s.0.abs() <= y_max;
    let n = samples.iter().filter(|s| inside(s)).count();
    let params = if order == 3 { 2 } else { 3 };
    check_count(params + 1, n)?;
    let basis = |y: T| -> Vector3<T> {
        let z = y / y_max;
        let z2 = z * z;
        let p3 = z * (c::<T>(2.5) * z2 - c::<T>(1.5));
        let p5 = z * (c::<T>(63.0 / 8.0) * z2 * z2 - c::<T>(70.0 / 8.0) * z2 + c::<T>(15.0 / 8.0));
        Vector3::new(z, p3, p5)
    };
    let mut a = Matrix3::<T>::zeros();
    let mut b = Vector3::<T>::zeros();
    for s in samples.iter().filter(|s| inside(s)) {
        let phi = basis(s.0);
        a += phi * phi.transpose();
        b += phi * s.1;
    }
    let degenerate = CalibError::Degenerate {
        reason: "fewer distinct |y| values in the window than polynomial coefficients",
    };
    // Legendre coefficients (l1, l3, l5) → monomial coefficients of z.
    // A pivot that keeps less than √ε of its column's norm means that column is a
    // combination of the others to rounding: the data do not determine it.
    let tol = T::default_epsilon().sqrt();
    let (l1, l3, l5) = if order == 3 {
        let a2 = Matrix2::new(a[(0, 0)], a[(0, 1)], a[(1, 0)], a[(1, 1)]);
        let chol = a2.cholesky().ok_or(degenerate)?;
        let l = chol.l_dirty();
        if (0..2).any(|i| !(l[(i, i)] * l[(i, i)] > tol * a2[(i, i)])) {
            return Err(degenerate);
        }
        let x = chol.solve(&Vector2::new(b[0], b[1]));
        (x[0], x[1], T::zero())
    } else {
        let chol = a.cholesky().ok_or(degenerate)?;
        let l = chol.l_dirty();
        if (0..3).any(|i| !(l[(i, i)] * l[(i, i)] > tol * a[(i, i)])) {
            return Err(degenerate);
        }
        let x = chol.solve(&b);
        (x[0], x[1], x[2])
    };
    let z1 = l1 - c::<T>(1.5) * l3 + c::<T>(15.0 / 8.0) * l5;
    let z3 = c::<T>(2.5) * l3 - c::<T>(70.0 / 8.0) * l5;
    let z5 = c::<T>(63.0 / 8.0) * l5;
    let y2 = y_max * y_max;
    let k1 = positive("k1", z1 / y_max)?;
    let k3 = z3 / (y2 * y_max);
    let k5 = z5 / (y2 * y2 * y_max);
    if !(k3.is_finite() && k5.is_finite()) {
        return Err(degenerate);
    }
    let quality = quality(samples, inside, |y| {
        let yy = y * y;
        y * (k1 + yy * (k3 + yy * k5))
    });
    Ok(OddPolyFit {
        k1,
        k3,
        k5,
        quality,
    })
}

/// Sum of squared residuals of the best P = p_inf + A e^{−t'/τ} for a fixed τ
/// (linear least squares in p_inf and A), with the fitted (p_inf, A).
fn exp_sse<T: Real>(samples: &[(T, T)], t0: T, tau: T, mean_p: T) -> (T, T, T) {
    let nn = from_usize::<T>(samples.len());
    let mut me = T::zero();
    for &(t, _) in samples {
        me += (-(t - t0) / tau).exp();
    }
    me /= nn;
    let (mut see, mut sep) = (T::zero(), T::zero());
    for &(t, p) in samples {
        let de = (-(t - t0) / tau).exp() - me;
        see += de * de;
        sep += de * (p - mean_p);
    }
    let amp = if see > T::zero() {
        sep / see
    } else {
        T::zero()
    };
    let p_inf = mean_p - amp * me;
    let mut sse = T::zero();
    for &(t, p) in samples {
        let r = p - p_inf - amp * (-(t - t0) / tau).exp();
        sse += r * r;
    }
    (sse, p_inf, amp)
}

/// Fits the thermal time constant from (time, absolute pressure) samples of a
/// sealed chamber held at fixed volume after a fast stroke.
///
/// At fixed volume the energy balance of [`crate::gas::ThermalState`] reduces to
/// Ṫ = (T_w − T)/τ_th and P ∝ T, so P(t) = P_inf + (P_peak − P_inf) e^{−t/τ_th}
/// exactly. For a given τ the other two parameters are a linear least-squares
/// problem, so the fit is a one-dimensional search on ln τ (variable
/// projection): a log-spaced scan over 1e-4…1e2 times the record length
/// (robust to a poor start), then golden-section refinement of the best
/// bracket. A minimum at either end of the scan means the record does not show
/// the relaxation (too short, or faster than the sampling) and is refused.
pub fn fit_tau_th<T: Real>(samples: &[(T, T)]) -> Result<ThermalFit<T>, CalibError> {
    check_finite(samples)?;
    check_pressure(samples, true)?;
    check_count(4, samples.len())?;
    let (mut t0, mut t1) = (samples[0].0, samples[0].0);
    let mut mean_p = T::zero();
    for &(t, p) in samples {
        t0 = t0.min(t);
        t1 = t1.max(t);
        mean_p += p;
    }
    mean_p /= from_usize::<T>(samples.len());
    let span = t1 - t0;
    if !(span > T::zero()) {
        return Err(CalibError::Degenerate {
            reason: "all samples have the same time",
        });
    }
    let spp: T = samples
        .iter()
        .fold(T::zero(), |acc, &(_, p)| acc + (p - mean_p) * (p - mean_p));
    if !(spp > T::zero()) {
        return Err(CalibError::Degenerate {
            reason: "the pressure is constant; no relaxation to fit",
        });
    }
    const SCAN: usize = 81;
    let lo = (span * c::<T>(1e-4)).ln();
    let hi = (span * c::<T>(1e2)).ln();
    let at = |i: usize| lo + (hi - lo) * from_usize::<T>(i) / from_usize::<T>(SCAN - 1);
    let sse_at = |ln_tau: T| exp_sse(samples, t0, ln_tau.exp(), mean_p).0;
    let mut best = 0usize;
    let mut best_sse = sse_at(at(0));
    for i in 1..SCAN {
        let s = sse_at(at(i));
        if s < best_sse {
            best = i;
            best_sse = s;
        }
    }
    if best == 0 {
        return Err(CalibError::Degenerate {
            reason: "the relaxation is faster than the sampling (best τ at the lower search bound)",
        });
    }
    if best == SCAN - 1 {
        return Err(CalibError::Degenerate {
            reason:
                "no exponential relaxation within the record (best τ at the upper search bound)",
        });
    }
    // Golden-section search on [at(best − 1), at(best + 1)].
    let g = c::<T>(0.618_033_988_749_894_8);
    let (mut a, mut b) = (at(best - 1), at(best + 1));
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let (mut f1, mut f2) = (sse_at(x1), sse_at(x2));
    for _ in 0..100 {
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = sse_at(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = sse_at(x2);
        }
        if (b - a).abs() <= T::default_epsilon().sqrt() * c::<T>(1e-3) {
            break;
        }
    }
    let tau = positive("tau_th", ((a + b) * c::<T>(0.5)).exp())?;
    let (_, p_inf, p_step) = exp_sse(samples, t0, tau, mean_p);
    let p_inf = positive("P_inf", p_inf)?;
    let quality = quality(
        samples,
        |_| true,
        |t| p_inf + p_step * (-(t - t0) / tau).exp(),
    );
    Ok(ThermalFit {
        tau_th: tau,
        p_inf,
        p_step,
        t0,
        quality,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bellows::Bellows;

    const S: f64 = 0.058658;
    const P0: f64 = 101_325.0;

    /// SplitMix64 and a Box–Muller normal, deterministic across platforms.
    struct Rng(u64);
    impl Rng {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        fn uniform(&mut self) -> f64 {
            ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        fn normal(&mut self) -> f64 {
            let (u1, u2) = (self.uniform(), self.uniform());
            (-2.0 * u1.ln()).sqrt() * (2.0 * core::f64::consts::PI * u2).cos()
        }
    }

    fn boyle_samples(noise_y: f64, noise_p: f64, seed: u64) -> [(f64, f64); 201] {
        let mut rng = Rng(seed);
        let mut out = [(0.0, 0.0); 201];
        for (i, o) in out.iter_mut().enumerate() {
            let y = -0.010 + 0.020 * i as f64 / 200.0;
            let p = P0 * S / (S - y);
            *o = (p + noise_p * rng.normal(), y + noise_y * rng.normal());
        }
        out
    }

    #[test]
    fn rng_is_roughly_standard_normal() {
        let mut rng = Rng(1);
        let n = 20000;
        let (mut m, mut v) = (0.0, 0.0);
        for _ in 0..n {
            let x = rng.normal();
            m += x;
            v += x * x;
        }
        m /= n as f64;
        v = v / n as f64 - m * m;
        assert!(m.abs() < 0.03 && (v - 1.0).abs() < 0.03, "{m} {v}");
    }

    #[test]
    fn boyle_recovers_s_and_p0() {
        let fit = fit_boyle(&boyle_samples(0.0, 0.0, 0)).unwrap();
        assert!(((fit.s - S) / S).abs() < 1e-12, "{}", fit.s);
        assert!(((fit.p0 - P0) / P0).abs() < 1e-12, "{}", fit.p0);
        assert!(fit.quality.r > 1.0 - 1e-12 && fit.quality.rms < 1e-14 && fit.quality.n == 201);
        // Noise: 0.05 mm on y and 20 Pa on P (≈ 0.012 mm of y through S/P0), so
        // σ_y ≈ 0.0514 mm over 201 points with rms(y) = 5.8 mm. S is the intercept
        // at 1/P = 0, an extrapolation 10 standard deviations of 1/P away:
        // σ(S) = σ_y √(1/n + v̄²/S_vv) ≈ 0.036 mm, 6.3e-4 relative. P0 is where the
        // line crosses y = 0, mid-data: σ(P0)/P0 ≈ σ_y/(√n S) ≈ 6.2e-5. Allow 5σ.
        let fit = fit_boyle(&boyle_samples(5e-5, 20.0, 7)).unwrap();
        assert!(((fit.s - S) / S).abs() < 3.2e-3, "{}", fit.s);
        assert!(((fit.p0 - P0) / P0).abs() < 3.1e-4, "{}", fit.p0);
        assert!(
            fit.quality.r > 0.996,
            "paper's R > 0.996: {}",
            fit.quality.r
        );
        assert!(
            (fit.quality.rms - 5e-5).abs() < 1e-5,
            "rms ≈ noise: {}",
            fit.quality.rms
        );
    }

    #[test]
    fn s_with_known_p0_matches_fig11_method() {
        let fit = fit_s_with_p0(&boyle_samples(0.0, 0.0, 0), P0).unwrap();
        assert!(((fit.s - S) / S).abs() < 1e-12, "{}", fit.s);
        let fit = fit_s_with_p0(&boyle_samples(5e-5, 20.0, 3), P0).unwrap();
        // Through the origin: σ(S)/S ≈ σ_y/(√n · rms(y)) = 5.14e-5/(14.2 · 5.8e-3) = 6.2e-4; 5σ.
        assert!(((fit.s - S) / S).abs() < 3.1e-3, "{}", fit.s);
        assert!(fit.quality.r > 0.996);
    }

    #[test]
    fn boyle_works_in_f32() {
        let s64 = boyle_samples(0.0, 0.0, 0);
        let mut s32 = [(0.0f32, 0.0f32); 201];
        for (a, b) in s32.iter_mut().zip(s64.iter()) {
            *a = (b.0 as f32, b.1 as f32);
        }
        let fit = fit_boyle(&s32).unwrap();
        assert!(((fit.s as f64 - S) / S).abs() < 1e-4, "{}", fit.s);
        assert!(((fit.p0 as f64 - P0) / P0).abs() < 1e-4, "{}", fit.p0);
    }

    #[test]
    fn linear_spring_on_the_bellows() {
        // Eq. 5 exact force sampled every 0.1 mm over |y| <= 8 mm, plus points
        // outside the window that must be ignored.
        let b = Bellows::default();
        let mut data = [(0.0, 0.0); 241];
        for (i, d) in data.iter_mut().enumerate() {
            let y = -0.012 + 0.024 * i as f64 / 240.0;
            *d = (y, b.force_antagonistic_exact(y));
        }
        let fit = fit_linear_spring(&data, 0.008).unwrap();
        // Independent value: 3.180 N/mm (Python, composite Gauss integral of Eq. 5,
        // same 161-point grid).
        assert!((fit.k_a / 1000.0 - 3.180).abs() < 0.001, "{}", fit.k_a);
        assert_eq!(fit.quality.n, 161);
        assert!(fit.quality.r > 0.99, "{}", fit.quality.r);
        // The Taylor form on a 1 mm grid gives ERRATA 4's 2.68 N/mm.
        let mut taylor = [(0.0, 0.0); 17];
        for (i, d) in taylor.iter_mut().enumerate() {
            let y = (i as f64 - 8.0) * 1e-3;
            *d = (y, b.force_antagonistic(y));
        }
        let k = fit_linear_spring(&taylor, 0.008).unwrap().k_a / 1000.0;
        assert!((k - 2.68).abs() < 0.005, "{k}");
    }

    #[test]
    fn odd_polynomial_recovers_coefficients() {
        let (k1, k3, k5) = (2400.0, 3.0e6, 2.0e10);
        let f = |y: f64| k1 * y + k3 * y.powi(3) + k5 * y.powi(5);
        let mut data = [(0.0, 0.0); 101];
        for (i, d) in data.iter_mut().enumerate() {
            let y = -0.012 + 0.024 * i as f64 / 100.0;
            *d = (y, f(y));
        }
        let fit = fit_odd_polynomial(&data, 0.012, 5).unwrap();
        assert!(((fit.k1 - k1) / k1).abs() < 1e-10, "{}", fit.k1);
        assert!(((fit.k3 - k3) / k3).abs() < 1e-9, "{}", fit.k3);
        assert!(((fit.k5 - k5) / k5).abs() < 1e-8, "{}", fit.k5);
        // Cubic data with 0.05 N load-cell noise: k1 within 1 %, k3 within 10 %.
        let mut rng = Rng(11);
        for d in data.iter_mut() {
            d.1 = k1 * d.0 + k3 * d.0.powi(3) + 0.05 * rng.normal();
        }
        let fit = fit_odd_polynomial(&data, 0.012, 3).unwrap();
        assert_eq!(fit.k5, 0.0);
        assert!(((fit.k1 - k1) / k1).abs() < 0.01, "{}", fit.k1);
        assert!(((fit.k3 - k3) / k3).abs() < 0.1, "{}", fit.k3);
        assert!(
            (fit.quality.rms - 0.05).abs() < 0.015,
            "{}",
            fit.quality.rms
        );
    }

    #[test]
    fn odd_polynomial_describes_the_exact_bellows_better_than_a_line() {
        let b = Bellows::default();
        let mut data = [(0.0, 0.0); 241];
        for (i, d) in data.iter_mut().enumerate() {
            let y = -0.012 + 0.024 * i as f64 / 240.0;
            *d = (y, b.force_antagonistic_exact(y));
        }
        let lin = fit_linear_spring(&data, 0.012).unwrap();
        let p3 = fit_odd_polynomial(&data, 0.012, 3).unwrap();
        let p5 = fit_odd_polynomial(&data, 0.012, 5).unwrap();
        assert!(
            p3.quality.rms < 0.2 * lin.quality.rms,
            "{} {}",
            p3.quality.rms,
            lin.quality.rms
        );
        assert!(
            p5.quality.rms < 0.2 * p3.quality.rms,
            "{} {}",
            p5.quality.rms,
            p3.quality.rms
        );
        // The quintic stays within 1 % of full-scale force everywhere in the window.
        let full_scale = b.force_antagonistic_exact(0.012);
        for &(y, f) in data.iter().filter(|d| d.0.abs() <= 0.012) {
            let model = y * (p5.k1 + y * y * (p5.k3 + y * y * p5.k5));
            assert!(
                (model - f).abs() < 0.01 * full_scale,
                "y={y}: {model} vs {f}"
            );
        }
    }

    #[test]
    fn tau_from_a_held_chamber() {
        let (tau, p_inf, step) = (0.8, 131_700.0, 22_500.0);
        let mut data = [(0.0, 0.0); 2001];
        for (i, d) in data.iter_mut().enumerate() {
            let t = 0.25 + i as f64 * 2.5e-3;
            *d = (t, p_inf + step * (-(t - 0.25) / tau).exp());
        }
        let fit = fit_tau_th(&data).unwrap();
        assert!(((fit.tau_th - tau) / tau).abs() < 1e-7, "{}", fit.tau_th);
        assert!((fit.p_inf - p_inf).abs() < 1e-3 && (fit.p_step - step).abs() < 1e-3);
        assert!(fit.t0 == 0.25 && fit.quality.r > 1.0 - 1e-12);
        // 20 Pa noise on a 22.5 kPa step over 5 s (6 τ): τ within 1 %.
        let mut rng = Rng(5);
        for d in data.iter_mut() {
            d.1 += 20.0 * rng.normal();
        }
        let fit = fit_tau_th(&data).unwrap();
        assert!(((fit.tau_th - tau) / tau).abs() < 0.01, "{}", fit.tau_th);
        assert!((fit.quality.rms - 20.0).abs() < 2.0, "{}", fit.quality.rms);
    }

    #[test]
    fn tau_from_the_gas_model_hold() {
        // An independent RK4 of φ̇ = (1 − φ)/τ at fixed volume after an adiabatic
        // 10 mm compression: the pressure P = P_iso φ must fit with τ_th itself.
        let tau = 0.35;
        let p_iso = P0 * S / (S - 0.010);
        let mut phi = (S / (S - 0.010)).powf(0.4);
        let h = 1e-4;
        let mut data = [(0.0, 0.0); 400];
        for (k, d) in data.iter_mut().enumerate() {
            *d = (k as f64 * 5e-3, p_iso * phi);
            for _ in 0..50 {
                let f = |p: f64| (1.0 - p) / tau;
                let k1 = f(phi);
                let k2 = f(phi + h / 2.0 * k1);
                let k3 = f(phi + h / 2.0 * k2);
                let k4 = f(phi + h * k3);
                phi += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
        }
        let fit = fit_tau_th(&data).unwrap();
        assert!(((fit.tau_th - tau) / tau).abs() < 1e-6, "{}", fit.tau_th);
        assert!(((fit.p_inf - p_iso) / p_iso).abs() < 1e-9, "{}", fit.p_inf);
    }

    #[test]
    fn bad_data_gets_the_right_error() {
        let mut data = boyle_samples(0.0, 0.0, 0);
        assert_eq!(
            fit_boyle(&data[..2]),
            Err(CalibError::TooFewPoints { needed: 3, got: 2 })
        );
        data[3].1 = f64::NAN;
        let e = fit_boyle(&data).unwrap_err();
        assert_eq!(e, CalibError::NonFinite { index: 3 });
        assert!(std::format!("{e}").contains("index 3"), "{e}");
        data[3] = (-2000.0, 0.0); // a gauge reading
        let e = fit_boyle(&data).unwrap_err();
        assert_eq!(
            e,
            CalibError::NonPositivePressure {
                index: 3,
                value: -2000.0
            }
        );
        assert!(std::format!("{e}").contains("p_atm"), "{e}");
        let flat = [(P0, 0.0), (P0, 0.001), (P0, -0.001)];
        assert!(matches!(
            fit_boyle(&flat),
            Err(CalibError::Degenerate { .. })
        ));
        // y falling as P rises: S comes out negative.
        let mut wrong = boyle_samples(0.0, 0.0, 0);
        for d in wrong.iter_mut() {
            d.1 = -d.1;
        }
        let e = fit_boyle(&wrong).unwrap_err();
        assert!(
            matches!(e, CalibError::NonPhysical { name: "S", value } if value < 0.0),
            "{e:?}"
        );
        assert!(
            std::format!("{e}").starts_with("non-physical result: S = -"),
            "{e}"
        );
        assert!(matches!(
            fit_s_with_p0(&wrong, P0),
            Err(CalibError::NonPhysical { name: "S", .. })
        ));
        assert!(matches!(
            fit_s_with_p0(&data, 0.0),
            Err(CalibError::InvalidArgument { name: "p0", .. })
        ));

        let spring = [(0.001, 2.0), (0.002, 4.0), (0.02, 1e9)];
        assert!(matches!(
            fit_linear_spring(&spring, 0.0),
            Err(CalibError::InvalidArgument { name: "y_max", .. })
        ));
        assert_eq!(
            fit_linear_spring(&spring, 0.0015),
            Err(CalibError::TooFewPoints { needed: 2, got: 1 })
        );
        assert_eq!(
            fit_linear_spring(&[(0.0, 1.0), (0.0, 2.0)], 0.01),
            Err(CalibError::Degenerate {
                reason: "every displacement in the window is 0"
            })
        );
        assert!(matches!(
            fit_linear_spring(&[(0.001, -2.0), (0.002, -4.0)], 0.01),
            Err(CalibError::NonPhysical { name: "k_a", .. })
        ));
        let e = fit_odd_polynomial(&spring, 0.01, 4).unwrap_err();
        assert!(
            std::format!("{e}").contains("order = 4 must be 3 or 5"),
            "{e}"
        );
        // Four samples but only two distinct |y|: three coefficients are not determined.
        let sym = [(0.001, 2.0), (-0.001, -2.0), (0.002, 4.0), (-0.002, -4.0)];
        assert!(matches!(
            fit_odd_polynomial(&sym, 0.01, 5),
            Err(CalibError::Degenerate { .. })
        ));

        let flat_p = [(0.0, P0), (1.0, P0), (2.0, P0), (3.0, P0)];
        assert!(matches!(
            fit_tau_th(&flat_p),
            Err(CalibError::Degenerate { .. })
        ));
        let ramp = [
            (0.0, P0),
            (1.0, P0 + 10.0),
            (2.0, P0 + 20.0),
            (3.0, P0 + 30.0),
            (4.0, P0 + 40.0),
        ];
        let e = fit_tau_th(&ramp).unwrap_err();
        assert!(
            std::format!("{e}").contains("no exponential relaxation"),
            "{e}"
        );
        assert_eq!(
            fit_tau_th(&[(0.0, P0), (1.0, f64::INFINITY), (2.0, P0), (3.0, P0)]),
            Err(CalibError::NonFinite { index: 1 })
        );
        assert_eq!(
            fit_tau_th(&flat_p[..3]),
            Err(CalibError::TooFewPoints { needed: 4, got: 3 })
        );
    }
}
