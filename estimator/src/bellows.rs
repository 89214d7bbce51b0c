//! Bellows mechanics (paper Eq. 5–16, ERRATA 1–4).
//!
//! One V-shaped convolution is a two-bar linkage whose outer diameter D shrinks
//! as the convolution opens (Eq. 6–7); its bending stiffness follows from
//! Castigliano's theorem (Eq. 1–5). Two bellows mounted antagonistically on the
//! slider see +y and −y, which cancels most of the nonlinearity (Eq. 10).
//!
//! # Notation used below
//!
//! - `u = y/N + h0`, the opened length of one convolution;
//! - `c2 = h0² + (D0 − d)²`, the squared length of the two-bar linkage (Eq. 6), `q = √c2`;
//! - `m(y) = c2 − u²`, so that α − 1 = x = √m / d (Eq. 7, ERRATA 2);
//! - `κ = π E t³ / (3 N (1 − μ²))`, the prefactor of Eq. 5.
//!
//! Eq. 5 then reads k = κ / (d² f(x)) with f(x) = ln(1 + x) − x + x²/2. The bracket
//! f loses most of its digits to cancellation when x is small (f ≈ x³/3), so it
//! is evaluated as f(x) = x³ g(x) with g(x) = ∫₀¹ s² / (1 + x s) ds, which has no
//! cancellation and makes the Taylor form (Eq. 14, g ≈ 1/3) visible.
//!
//! Outside the workable range (ERRATA 1) the geometry has no real solution and
//! these functions return NaN; the caller validates the stroke.
use crate::{c, Real};
/// This stage's parameters: declared by their rows in [`crate::schema`], generated in
/// [`crate::params`].
pub use crate::params::Bellows;


/// Positive nodes and weights of the 10-point Gauss–Legendre rule on [−1, 1]
/// (computed with 50-digit Newton iterations on P₁₀). Exact for polynomials of
/// degree ≤ 19; for the analytic integrands of this crate one panel is enough.
const GL10: [(f64, f64); 5] = [
    (0.973_906_528_517_171_7, 0.066_671_344_308_688_14),
    (0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
    (0.679_409_568_299_024_4, 0.219_086_362_515_982_04),
    (0.433_395_394_129_247_2, 0.269_266_719_309_996_35),
    (0.148_874_338_981_631_2, 0.295_524_224_714_752_87),
];

/// ∫ₐᵇ f with one 10-point Gauss–Legendre panel (no allocation).
pub(crate) fn gauss_legendre<T: Real>(a: T, b: T, mut f: impl FnMut(T) -> T) -> T {
    let half = (b - a) * c::<T>(0.5);
    let mid = (a + b) * c::<T>(0.5);
    let mut sum = T::zero();
    for &(z, w) in GL10.iter() {
        let dz = half * c::<T>(z);
        sum += c::<T>(w) * (f(mid - dz) + f(mid + dz));
    }
    sum * half
}

/// g(x) = ∫₀¹ s²/(1 + x s) ds, so that ln(1+x) − x + x²/2 = x³ g(x) (Eq. 5 bracket).
fn g_bracket<T: Real>(x: T) -> T {
    gauss_legendre(T::zero(), T::one(), |s| s * s / (T::one() + x * s))
}

/// ρ(x) = (1/g − 3 − 9x/4)/x², the smooth remainder of 1/(x³ g) after its two
/// singular terms, written as −3 ∫₀¹ s³(s − 3/4)/(1 + x s) ds / g(x) (no cancellation).
fn remainder<T: Real>(x: T) -> T {
    let three_q = c::<T>(0.75);
    let g4 = gauss_legendre(T::zero(), T::one(), |s| {
        s * s * s * (s - three_q) / (T::one() + x * s)
    });
    -c::<T>(3.0) * g4 / g_bracket(x)
}

impl<T: Real> Bellows<T> {
    /// c2 = h0² + (D0 − d)² (Eq. 6).
    fn c2(&self) -> T {
        let a = self.D0 - self.d;
        self.h0 * self.h0 + a * a
    }

    /// m(y) = c2 − u² written as (D0 − d)² − v(v + 2 h0), v = y/N, which keeps
    /// full precision near y = 0.
    fn m(&self, y: T) -> T {
        let a = self.D0 - self.d;
        let v = y / self.N;
        a * a - v * (v + c::<T>(2.0) * self.h0)
    }

    /// κ = π E t³ / (3 N (1 − μ²)), the prefactor of Eq. 5.
    fn kappa(&self) -> T {
        T::pi() * self.E * self.t * self.t * self.t
            / (c::<T>(3.0) * self.N * (T::one() - self.mu * self.mu))
    }

    /// α(y) = D/d, Eq. 7 (y > 0 elongates).
    pub fn alpha(&self, y: T) -> T {
        T::one() + self.m(y).sqrt() / self.d
    }

    /// Stiffness of one bellows from the exact Castigliano result, Eq. 5 with α from Eq. 7.
    ///
    /// Evaluated as κ d / (m^{3/2} g(x)) so that it stays accurate up to the
    /// elongation limit where α → 1 and the printed bracket cancels.
    pub fn stiffness_exact(&self, y: T) -> T {
        let m = self.m(y);
        let x = m.sqrt() / self.d;
        self.kappa() * self.d / (m * m.sqrt() * g_bracket(x))
    }

    /// Stiffness of one bellows, third-order Taylor form, Eq. 14 as corrected by ERRATA 2:
    /// k(y) = π E t³ d / (N (1 − μ²) (c2 − u²)^{3/2}).
    pub fn stiffness_taylor(&self, y: T) -> T {
        let m = self.m(y);
        c::<T>(3.0) * self.kappa() * self.d / (m * m.sqrt())
    }

    /// Antagonistic stiffness k_a(y) = k(y) + k(−y), Eq. 10 (exact Eq. 5 form).
    pub fn antagonistic_stiffness(&self, y: T) -> T {
        self.stiffness_exact(y) + self.stiffness_exact(-y)
    }

    /// Antagonistic stiffness from the Taylor form (Eq. 14, ERRATA 2): the slope of
    /// [`Bellows::force_antagonistic`], which the analytic spring model uses.
    pub fn antagonistic_stiffness_taylor(&self, y: T) -> T {
        self.stiffness_taylor(y) + self.stiffness_taylor(-y)
    }

    /// Force of one bellows F_b(y) = ∫ k_taylor, Eq. 15 as corrected by ERRATA 2; F_b(0) = 0.
    ///
    /// ERRATA 2 writes F_b = π E t³ d /((1 − μ²) c2) · (u/√(c2 − u²) − h0/(D0 − d)).
    /// The difference in the bracket vanishes at y = 0; it is rewritten as
    /// c2 v (u + h0) / (a b (u a + h0 b)) with v = y/N, a = D0 − d, b = √(c2 − u²),
    /// which is the same number without the cancellation (important in f32).
    pub fn force_single(&self, y: T) -> T {
        let v = y / self.N;
        let u = v + self.h0;
        let a = (self.D0 - self.d).abs();
        let b = self.m(y).sqrt();
        let p = c::<T>(3.0) * self.N * self.kappa() * self.d;
        p * v * (u + self.h0) / (a * b * (u * a + self.h0 * b))
    }

    /// Antagonistic restoring force F_a(y) = F_b(y) − F_b(−y), Eq. 16 as corrected by ERRATA 3 (odd in y).
    pub fn force_antagonistic(&self, y: T) -> T {
        self.force_single(y) - self.force_single(-y)
    }

    /// Elastic energy of one bellows ∫₀^y F_b (Taylor form, ERRATA 2), J.
    ///
    /// Closed form: with K = π E t³ d /((1 − μ²) c2), E_b = K (N (a − b) − h0 y / a);
    /// both terms are first order in y and cancel, so it is evaluated as
    /// K y v (a + h0 (v + 2 h0)/(a + b)) / (a (a + b)), which is manifestly second order.
    pub fn energy_single(&self, y: T) -> T {
        let v = y / self.N;
        let a = (self.D0 - self.d).abs();
        let b = self.m(y).sqrt();
        let k = c::<T>(3.0) * self.N * self.kappa() * self.d / self.c2();
        let two = c::<T>(2.0);
        k * y * v * (a + self.h0 * (v + two * self.h0) / (a + b)) / (a * (a + b))
    }

    /// Elastic energy of the antagonistic pair ∫₀^y F_a = E_b(y) + E_b(−y), J.
    pub fn energy_antagonistic(&self, y: T) -> T {
        self.energy_single(y) + self.energy_single(-y)
    }

    /// Force of one bellows from the exact stiffness, F(y) = ∫₀^y k_exact (Eq. 5 and Eq. 12,
    /// without the Taylor step of Eq. 13), for the plant model.
    ///
    /// Eq. 12 has no closed form, and its integrand diverges at the elongation
    /// limit, so a plain quadrature loses accuracy there. Splitting
    /// 1/(x³ g) = 3/x³ + 9/(4x²) + ρ(x)/x leaves
    /// - the Taylor force (Eq. 15, ERRATA 2) for 3/x³,
    /// - (9 κ N /(4 q)) atanh(q v /(c2 − u h0)) for 9/(4x²),
    /// - (κ N / d) ∫ ρ dφ over the convolution angle φ (u = q cos φ, x = q sin φ / d),
    ///   a smooth integrand that one Gauss–Legendre panel resolves to ~1e-13.
    pub fn force_single_exact(&self, y: T) -> T {
        let kappa = self.kappa();
        let c2 = self.c2();
        let q = c2.sqrt();
        let v = y / self.N;
        let u = v + self.h0;
        let a = (self.D0 - self.d).abs();
        let b = self.m(y).sqrt();
        let quarter9 = c::<T>(9.0 / 4.0);
        let log_term = quarter9 * kappa * self.N / q * (q * v / (c2 - u * self.h0)).atanh();
        // Δ = φ0 − φ(y) from its sine and cosine, free of cancellation for small y.
        let sin_d = v * (u + self.h0) / (u * a + self.h0 * b);
        let cos_d = (self.h0 * u + a * b) / c2;
        let delta = sin_d.atan2(cos_d);
        let phi0 = a.atan2(self.h0);
        let q_over_d = q / self.d;
        let rem = gauss_legendre(phi0 - delta, phi0, |phi| remainder(q_over_d * phi.sin()));
        self.force_single(y) + log_term + kappa * self.N / self.d * rem
    }

    /// Antagonistic force from the exact stiffness, F_b,exact(y) − F_b,exact(−y)
    /// (Eq. 10 integrated, ERRATA 3 sign structure), for the plant model.
    pub fn force_antagonistic_exact(&self, y: T) -> T {
        self.force_single_exact(y) - self.force_single_exact(-y)
    }

    /// Workable range of one bellows (y_min, y_max), Eq. 8 corrected by ERRATA 1:
    /// −N(h0 − 2t) < y < N(√(h0² + (D0 − d)²) − h0).
    pub fn workable_range(&self) -> (T, T) {
        let two = c::<T>(2.0);
        (
            -self.N * (self.h0 - two * self.t),
            self.N * (self.c2().sqrt() - self.h0),
        )
    }

    /// Workable half-stroke of the antagonistic pair, Eq. 11 corrected by ERRATA 1
    /// (16.10 mm for the paper's bellows).
    pub fn antagonistic_stroke(&self) -> T {
        let (lo, hi) = self.workable_range();
        (-lo).min(hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b() -> Bellows<f64> {
        Bellows::default()
    }

    /// Composite 3-point Gauss rule with many panels, an independent reference.
    fn brute_integral(f: impl Fn(f64) -> f64, a: f64, bnd: f64, panels: usize) -> f64 {
        let h = (bnd - a) / panels as f64;
        let z = (0.6f64).sqrt();
        let mut s = 0.0;
        for i in 0..panels {
            let m = a + (i as f64 + 0.5) * h;
            s += h / 2.0
                * (5.0 / 9.0 * f(m - z * h / 2.0)
                    + 8.0 / 9.0 * f(m)
                    + 5.0 / 9.0 * f(m + z * h / 2.0));
        }
        s
    }

    /// Central-difference step: k ∝ (y_max − |y|)^(−3/2) near the elongation
    /// limit, so the truncation error 0.6 (h/(y_max − |y|))² is kept below 1e-8.
    fn fd_step(hi: f64, y: f64) -> f64 {
        (1e-4 * (hi - y.abs())).min(1e-6)
    }

    #[test]
    fn gauss_legendre_weights_and_exactness() {
        // Weights sum to 2 and the rule integrates s^19 on [0, 1] exactly (1/20).
        let w: f64 = GL10.iter().map(|p| 2.0 * p.1).sum();
        assert!((w - 2.0).abs() < 1e-15, "{w}");
        let i = gauss_legendre(0.0, 1.0, |s: f64| s.powi(19));
        assert!((i - 1.0 / 20.0).abs() < 1e-15, "{i}");
    }

    #[test]
    fn bracket_matches_printed_eq5_where_it_is_well_conditioned() {
        for &x in &[0.05, 0.1, 0.28, 0.3688, 1.0] {
            let printed = (1.0f64 + x).ln() - x + x * x / 2.0;
            let ours = x * x * x * g_bracket(x);
            assert!(
                ((ours - printed) / printed).abs() < 1e-11,
                "x={x}: {ours} vs {printed}"
            );
        }
    }

    #[test]
    fn errata4_stiffness_at_rest() {
        // ERRATA 4: 1.22 N/mm (Taylor) vs 1.47 N/mm (Eq. 5) for one bellows at y = 0.
        let kt = b().stiffness_taylor(0.0) / 1000.0;
        let ke = b().stiffness_exact(0.0) / 1000.0;
        assert!((kt - 1.22).abs() < 0.005, "{kt}");
        assert!((ke - 1.47).abs() < 0.005, "{ke}");
    }

    #[test]
    fn alpha_at_rest_and_limits() {
        // At y = 0, D = D0 (Eq. 7); at the elongation limit D = d (ERRATA 1).
        assert!((b().alpha(0.0) - 0.032 / 0.025).abs() < 1e-14);
        // α − 1 ≈ √(2 q δ/N)/d a relative 1e-12 short of the limit: 3e-7.
        let (_, hi) = b().workable_range();
        let a = b().alpha(hi * (1.0 - 1e-12));
        assert!(a > 1.0 && a - 1.0 < 1e-6, "{a}");
    }

    #[test]
    fn errata3_antagonistic_force_values() {
        let f5 = b().force_antagonistic(0.005);
        let f10 = b().force_antagonistic(0.010);
        assert!((f5 - 12.8).abs() < 0.05, "{f5}");
        assert!((f10 - 31.1).abs() < 0.05, "{f10}");
    }

    #[test]
    fn errata1_stroke() {
        let s = b().antagonistic_stroke();
        assert!((s - 0.01610).abs() < 0.000005, "{s}");
        let (lo, hi) = b().workable_range();
        assert!(
            (lo + 0.025).abs() < 1e-15 && (hi - 0.016_097_7).abs() < 1e-7,
            "{lo} {hi}"
        );
    }

    #[test]
    fn errata4_least_squares_slope() {
        // ERRATA 4's 2.68 N/mm is the LSQ line through F_a sampled every 1 mm on
        // |y| <= 8 mm (a dense grid gives 2.65 N/mm, see the report).
        let mut syf = 0.0;
        let mut syy = 0.0;
        for i in -8..=8 {
            let y = i as f64 * 1e-3;
            syf += y * b().force_antagonistic(y);
            syy += y * y;
        }
        let k = syf / syy / 1000.0;
        assert!((k - 2.68).abs() < 0.005, "{k}");
    }

    #[test]
    fn force_is_integral_of_stiffness_by_finite_differences() {
        let bb = b();
        let (_, hi) = bb.workable_range();
        let mut y = -0.024;
        while y < 0.0160 {
            let h = fd_step(hi, y);
            let fd = (bb.force_single(y + h) - bb.force_single(y - h)) / (2.0 * h);
            let k = bb.stiffness_taylor(y);
            assert!(((fd - k) / k).abs() < 1e-6, "Taylor at y={y}: {fd} vs {k}");
            let fd = (bb.force_single_exact(y + h) - bb.force_single_exact(y - h)) / (2.0 * h);
            let k = bb.stiffness_exact(y);
            assert!(((fd - k) / k).abs() < 1e-6, "exact at y={y}: {fd} vs {k}");
            y += 0.0005;
        }
    }

    #[test]
    fn force_zero_at_rest_and_odd() {
        let bb = b();
        assert_eq!(bb.force_single(0.0), 0.0);
        assert_eq!(bb.force_single_exact(0.0), 0.0);
        for i in 1..=16 {
            let y = i as f64 * 1e-3;
            let fp = bb.force_antagonistic(y);
            let fm = bb.force_antagonistic(-y);
            assert!((fp + fm).abs() <= 1e-12 * fp.abs(), "{fp} {fm}");
            let ep = bb.force_antagonistic_exact(y);
            let em = bb.force_antagonistic_exact(-y);
            assert!((ep + em).abs() <= 1e-12 * ep.abs(), "{ep} {em}");
            assert!(
                fp > 0.0 && ep > fp,
                "restoring, and exact stiffer than Taylor"
            );
        }
        // Small y: F_a ≈ (k(0) + k(0)) y with no cancellation noise, even in f32.
        let bf: Bellows<f32> = bb.cast();
        let y = 1e-6f32;
        let f = bf.force_antagonistic(y);
        let k0 = 2.0 * bf.stiffness_taylor(0.0);
        assert!(((f - k0 * y) / (k0 * y)).abs() < 1e-5, "{f} vs {}", k0 * y);
    }

    #[test]
    fn exact_force_matches_brute_force_quadrature() {
        // Independent reference: 3-point composite Gauss on the direct Eq. 5
        // integrand, far enough from the singular end for it to converge.
        let bb = b();
        for &y in &[-0.024, -0.016, -0.01, -0.003, 0.001, 0.005, 0.010, 0.015] {
            let reference = brute_integral(|s| bb.stiffness_exact(s), 0.0, y, 4000);
            let ours = bb.force_single_exact(y);
            assert!(
                ((ours - reference) / reference).abs() < 1e-9,
                "y={y}: {ours} vs {reference}"
            );
        }
        // Close to the elongation limit the force keeps growing and stays finite.
        let (_, hi) = bb.workable_range();
        let near = bb.force_single_exact(hi * (1.0 - 1e-6));
        let ft = bb.force_single(hi * (1.0 - 1e-6));
        assert!(near.is_finite() && near > ft, "{near} {ft}");
    }

    #[test]
    fn energy_is_integral_of_force() {
        let bb = b();
        let (_, hi) = bb.workable_range();
        for i in -15..=15 {
            let y = i as f64 * 1e-3;
            let h = fd_step(hi, y);
            let fd = (bb.energy_antagonistic(y + h) - bb.energy_antagonistic(y - h)) / (2.0 * h);
            let f = bb.force_antagonistic(y);
            assert!(
                (fd - f).abs() < 1e-7 * (1.0 + f.abs()),
                "y={y}: {fd} vs {f}"
            );
        }
        assert_eq!(bb.energy_antagonistic(0.0), 0.0);
        let e = bb.energy_antagonistic(0.01);
        let reference = brute_integral(|s| bb.force_antagonistic(s), 0.0, 0.01, 2000);
        assert!(
            ((e - reference) / reference).abs() < 1e-10,
            "{e} {reference}"
        );
    }

    #[test]
    fn outside_the_workable_range_is_nan_not_a_panic() {
        assert!(b().stiffness_exact(0.017).is_nan());
        assert!(b().force_single(0.017).is_nan());
        assert!(b().force_single_exact(0.017).is_nan());
    }
}
