//! The velocity filter that turns the sampled displacement y into ŷ and ẏ.
//!
//! The momentum observer (Eq. 27) needs θ̇ = ẏ / (∂y/∂θ). A raw finite
//! difference of y would multiply the sensor noise by √2/T (1414 at 1 kHz), so
//! ẏ comes from a tracking loop instead.
//!
//! # The loop
//!
//! A critically damped, second-order, type-2 tracking loop in discrete time
//! (the α–β tracker). Per sample of period T with measurement u_k:
//!
//! ```text
//! prediction   ŷ⁻ = ŷ_{k−1} + T v̂_{k−1}
//! innovation   e  = u_k − ŷ⁻
//! update       ŷ_k = ŷ⁻ + α e,     v̂_k = v̂_{k−1} + (β/T) e
//! ```
//!
//! Its characteristic polynomial is z² − (2 − α − β) z + (1 − α). The gains put
//! both poles on z = ρ = exp(−ω_v T), the image of the continuous double pole
//! s = −ω_v under z = e^{sT} (pole matching):
//!
//! ```text
//! α = 1 − ρ²,   β = (1 − ρ)²
//! ```
//!
//! so the loop is stable for every ω_v T > 0 (0 < ρ < 1), and tends to the
//! continuous loop (ŷ/u = (2ω_v s + ω_v²)/(s + ω_v)²) as ω_v T → 0.
//!
//! Type 2 (two integrations in the open loop) means a ramp u = a t is tracked
//! with zero steady-state error in both ŷ and v̂: the innovation must vanish
//! for v̂ to stop changing, and with e = 0 the prediction is exact.
//!
//! # Delay (steady state, derived from the recursion, checked in the tests)
//!
//! - step: no dead time, the first sample moves ŷ by α; critically damped
//!   type-2 loops overshoot a step (9 % at ω_v T = 0.4, 12 % at 0.1); a ramp
//!   is followed exactly;
//! - constant acceleration a: ŷ lags by (1 − α) T² a / β (→ a/ω_v²),
//!   v̂ lags by τ_v = α T/β − T/2 seconds (→ 2/ω_v): 4.57 ms at the default
//!   ω_v = 400 rad/s, T = 1 ms (19.5 ms at 100 rad/s);
//! - a sinusoid of frequency Ω is followed with the error |s²/(s + ω_v)²| of
//!   the continuous loop: 5 % at Ω = 90 rad/s, the fastest small-signal mode of
//!   the default linkage, for ω_v = 400 rad/s.
//!
//! # Noise gain (white measurement noise of standard deviation σ)
//!
//! The stationary variances of the updated estimates are (Kalata 1984, "The
//! tracking index", checked here against the sum of the squared impulse
//! response and by Monte Carlo):
//!
//! ```text
//! σ_ŷ² / σ² = (2α² + 2β − 3αβ) / (α (4 − 2α − β))
//! σ_v̂² / σ² = 2β² / (T² α (4 − 2α − β))
//! ```
//!
//! At the default ω_v = 400 rad/s, T = 1 ms: σ_ŷ = 0.648 σ and σ_v̂ = 124 σ
//! per second (at 100 rad/s: 0.346 σ and 15.8 σ per second).
//!
//! # Output choice
//!
//! The estimator reports ŷ, not the raw Eq. 22 value, as `y`: it has less
//! noise, zero lag on ramps, and it is the same y the observer uses, so y, θ,
//! x_f and F_e stay mutually consistent.
use crate::{c, Real};
use serde::{Deserialize, Serialize};

/// State of the α–β tracking loop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct TrackingFilter<T> {
    /// Filtered displacement ŷ, m.
    pub y_hat: T,
    /// Filtered velocity v̂, m/s.
    pub v_hat: T,
    /// False until the first sample; that sample sets ŷ = u, v̂ = 0 (no start transient).
    pub primed: bool,
}

/// The gains (α, β) of the loop with both poles at exp(−ω T).
pub fn gains<T: Real>(omega: T, dt: T) -> (T, T) {
    let rho = (-(omega * dt)).exp();
    let one = T::one();
    (one - rho * rho, (one - rho) * (one - rho))
}

/// Stationary σ_ŷ/σ for white input noise (Kalata), dimensionless.
pub fn position_noise_gain<T: Real>(omega: T, dt: T) -> T {
    let (a, b) = gains(omega, dt);
    let two = c::<T>(2.0);
    let three = c::<T>(3.0);
    let four = c::<T>(4.0);
    ((two * a * a + two * b - three * a * b) / (a * (four - two * a - b))).sqrt()
}

/// Stationary σ_v̂/σ for white input noise (Kalata), 1/s.
pub fn velocity_noise_gain<T: Real>(omega: T, dt: T) -> T {
    let (a, b) = gains(omega, dt);
    let two = c::<T>(2.0);
    let four = c::<T>(4.0);
    (two * b * b / (a * (four - two * a - b))).sqrt() / dt
}

/// Steady-state lag of v̂ behind a constant-acceleration input, s: α T/β − T/2.
pub fn velocity_delay<T: Real>(omega: T, dt: T) -> T {
    let (a, b) = gains(omega, dt);
    a * dt / b - dt * c::<T>(0.5)
}

impl<T: Real> TrackingFilter<T> {
    /// Feeds one sample `u` taken `dt` after the previous one; returns (ŷ, v̂).
    /// `dt` and `omega` must be positive (the estimator validates both).
    pub fn update(&mut self, u: T, dt: T, omega: T) -> (T, T) {
        self.update_with_gains(u, dt, gains(omega, dt))
    }

    /// [`TrackingFilter::update`] with the gains (α, β) = [`gains`]`(omega, dt)`
    /// already computed: a fixed sample period needs the exponential only once.
    pub fn update_with_gains(&mut self, u: T, dt: T, (a, b): (T, T)) -> (T, T) {
        if !self.primed {
            self.y_hat = u;
            self.v_hat = T::zero();
            self.primed = true;
            return (u, T::zero());
        }
        let predicted = self.y_hat + dt * self.v_hat;
        let e = u - predicted;
        self.y_hat = predicted + a * e;
        self.v_hat += b / dt * e;
        (self.y_hat, self.v_hat)
    }
}

/// The same loop run on a signal known only by its rate: the lag that v̂
/// has, given to the momentum observer's prediction ([`crate::observer`],
/// L1).
///
/// v̂ trails the slider's velocity by the loop's double pole (τ_v above,
/// 4.57 ms at 400 rad/s), so the momentum the observer differentiates does
/// too, while its known forces β come from the sample's own ŷ and pressures.
/// Fed a rate x_k, this loop tracks the running integral X_k = X_{k−1} + T x_k
/// exactly as [`TrackingFilter`] tracks y, so its output is x with the lag
/// that v̂ has. It keeps the integral's tracking error d = X − X̂ instead of X,
/// so nothing grows with time (an f32 integral of a force would lose its
/// digits within minutes):
///
/// ```text
/// e = d_{k−1} + T (x_k − ŵ_{k−1}),   d_k = (1 − α) e,   ŵ_k = ŵ_{k−1} + (β/T) e
/// ```
///
/// (the prediction error of [`TrackingFilter`] written in d.)
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct RateFilter<T> {
    /// Tracking error d of the running integral, in the rate's unit times s.
    pub residual: T,
    /// The filtered rate ŵ.
    pub rate: T,
    /// False until the first sample; that sample sets ŵ = x, d = 0.
    pub primed: bool,
}

impl<T: Real> RateFilter<T> {
    /// Feeds the rate `x` over the `dt` since the previous sample with the
    /// loop's gains (α, β) of this sample; returns ŵ.
    pub fn update_with_gains(&mut self, x: T, dt: T, (a, b): (T, T)) -> T {
        if !self.primed {
            self.residual = T::zero();
            self.rate = x;
            self.primed = true;
            return x;
        }
        let e = self.residual + dt * (x - self.rate);
        self.residual = (T::one() - a) * e;
        self.rate += b / dt * e;
        self.rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Noise;

    const W: f64 = 100.0;
    const T: f64 = 1e-3;

    #[test]
    fn poles_sit_at_exp_minus_omega_t() {
        for wt in [1e-3f64, 0.1, 1.0, 10.0, 100.0] {
            let (a, b) = gains(wt, 1.0);
            // z² − (2 − α − β) z + (1 − α) must equal (z − ρ)².
            let rho = (-wt).exp();
            assert!(((2.0 - a - b) - 2.0 * rho).abs() < 1e-15);
            assert!(((1.0 - a) - rho * rho).abs() < 1e-15);
        }
    }

    #[test]
    fn noise_gain_formula_matches_impulse_response() {
        // Σ h_k² of the impulse response is the variance gain of white noise.
        let mut f = TrackingFilter::<f64>::default();
        f.update(0.0, T, W);
        let (mut sy, mut sv) = (0.0, 0.0);
        for k in 0..20_000 {
            let (y, v) = f.update(if k == 0 { 1.0 } else { 0.0 }, T, W);
            sy += y * y;
            sv += v * v;
        }
        assert!((sy.sqrt() - position_noise_gain(W, T)).abs() < 1e-12);
        assert!((sv.sqrt() - velocity_noise_gain(W, T)).abs() < 1e-9);
        // The figures quoted in the module documentation.
        assert!((position_noise_gain(W, T) - 0.3464).abs() < 1e-4);
        assert!((velocity_noise_gain(W, T) - 15.79).abs() < 1e-2);
        assert!((position_noise_gain(400.0, T) - 0.6476).abs() < 1e-4);
        assert!((velocity_noise_gain(400.0, T) - 124.0).abs() < 0.05);
        assert!((velocity_delay(400.0, T) - 4.566e-3).abs() < 1e-6);
    }

    #[test]
    fn noise_gain_monte_carlo() {
        let sigma = 30e-6;
        let mut noise = Noise(0x9E37_79B9_7F4A_7C15);
        let mut f = TrackingFilter::<f64>::default();
        let n = 400_000;
        let (mut sy, mut sv) = (0.0, 0.0);
        for k in 0..n + 1000 {
            let (y, v) = f.update(sigma * noise.gauss(), T, W);
            if k >= 1000 {
                sy += y * y;
                sv += v * v;
            }
        }
        let gy = (sy / n as f64).sqrt() / sigma;
        let gv = (sv / n as f64).sqrt() / sigma;
        // Correlated samples: the effective count is smaller than n; 3 % covers it.
        assert!(
            (gy / position_noise_gain(W, T) - 1.0).abs() < 0.03,
            "gy = {gy}"
        );
        assert!(
            (gv / velocity_noise_gain(W, T) - 1.0).abs() < 0.03,
            "gv = {gv}"
        );
    }

    #[test]
    fn ramp_is_tracked_without_lag() {
        let slope = 0.05; // m/s
        let mut f = TrackingFilter::<f64>::default();
        let mut last = (0.0, 0.0);
        for k in 0..2000 {
            last = f.update(0.002 + slope * k as f64 * T, T, W);
        }
        let u = 0.002 + slope * 1999.0 * T;
        assert!((last.0 - u).abs() < 1e-12);
        assert!((last.1 - slope).abs() < 1e-9);
    }

    #[test]
    fn acceleration_lags_as_documented() {
        let acc = 2.0; // m/s²
        let mut f = TrackingFilter::<f64>::default();
        let (a, b) = gains(W, T);
        let mut last = (0.0, 0.0);
        let n = 3000;
        for k in 0..n {
            let t = k as f64 * T;
            last = f.update(0.5 * acc * t * t, T, W);
        }
        let t = (n - 1) as f64 * T;
        let pos_err = 0.5 * acc * t * t - last.0;
        let vel_lag = (acc * t - last.1) / acc;
        assert!((pos_err - (1.0 - a) * T * T / b * acc).abs() < 1e-10);
        assert!((vel_lag - velocity_delay(W, T)).abs() < 1e-8);
        // Continuous-time limits 2/ω and a/ω² within the O(ωT) discretisation.
        assert!((vel_lag - 2.0 / W).abs() < 0.05 * 2.0 / W);
        assert!((pos_err - acc / (W * W)).abs() < 0.15 * acc / (W * W));
    }

    #[test]
    fn step_response_starts_at_alpha_and_settles() {
        let mut f = TrackingFilter::<f64>::default();
        f.update(0.0, T, W);
        let (a, _) = gains(W, T);
        let first = f.update(1.0, T, W).0;
        assert!((first - a).abs() < 1e-15, "no dead time: first move is α");
        let mut peak: f64 = first;
        let mut y = first;
        for _ in 0..1000 {
            y = f.update(1.0, T, W).0;
            peak = peak.max(y);
        }
        // Critically damped type 2: the step overshoots (12.2 % at ωT = 0.1), then settles.
        assert!((peak - 1.1223).abs() < 1e-3, "peak = {peak}");
        assert!((y - 1.0).abs() < 1e-6);
    }

    #[test]
    fn stable_for_huge_omega_t() {
        let mut f = TrackingFilter::<f64>::default();
        for k in 0..1000 {
            let (y, v) = f.update(if k % 2 == 0 { 1.0 } else { -1.0 }, 1.0, 1e4);
            assert!(y.abs() <= 3.0 && v.abs() <= 10.0);
        }
    }

    #[test]
    fn first_sample_primes_without_transient() {
        let mut f = TrackingFilter::<f32>::default();
        assert_eq!(f.update(0.004, 1e-3, 100.0), (0.004, 0.0));
        let (y, v) = f.update(0.004, 1e-3, 100.0);
        assert_eq!((y, v), (0.004, 0.0));
    }

    /// Fed the interval rates of a signal, the rate loop gives exactly the v̂
    /// that the tracking loop gives for the signal itself: the same lag.
    #[test]
    fn rate_filter_has_the_lag_of_the_tracking_loop() {
        let mut noise = Noise(3);
        let ab = gains(400.0, T);
        let (mut track, mut rate) = (TrackingFilter::<f64>::default(), RateFilter::<f64>::default());
        let mut x = 0.0;
        track.update_with_gains(x, T, ab);
        rate.update_with_gains(0.0, T, ab);
        for k in 0..3000 {
            let r = (k as f64 * 0.01).sin() * 3.0 + 0.1 * noise.gauss();
            x += T * r;
            let (_, v) = track.update_with_gains(x, T, ab);
            let w = rate.update_with_gains(r, T, ab);
            assert!((w - v).abs() < 1e-9, "k = {k}: {w} vs {v}");
        }
    }

    /// The rate loop keeps the integral's tracking error, not the integral:
    /// in f32 a constant rate for an hour leaves it exact.
    #[test]
    fn rate_filter_does_not_drift_in_f32() {
        let mut f = RateFilter::<f32>::default();
        let ab = gains(400.0f32, 1e-3);
        f.update_with_gains(0.0, 1e-3, ab);
        let mut w = 0.0;
        for _ in 0..3_600_000 {
            w = f.update_with_gains(0.25, 1e-3, ab);
        }
        assert!((w - 0.25).abs() < 1e-6 && f.residual.abs() < 1e-9, "{w} {}", f.residual);
    }
}
