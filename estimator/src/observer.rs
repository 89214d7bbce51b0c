//! The momentum observer of the external contact force (Eq. 27–34).
//!
//! With the generalised momentum p = M(θ) θ̇ (Eq. 27) the dynamics (Eq. 23,
//! Ṁ = 2C from Eq. 26) give (Eq. 29, sign structure confirmed by ERRATA 9,
//! contact term from ERRATA 10):
//!
//! ```text
//! ṗ = β(θ, θ̇) + τ_ext,   β = (F_a − F_s(y)) ∂y/∂θ + C(θ, θ̇) θ̇ − g(θ),
//!                         τ_ext = 2 F_e ∂x/∂θ
//! ```
//!
//! The residual r of Eq. 30–31 obeys ṙ = K_O (τ_ext − r): a first-order lag of
//! τ_ext with time constant 1/K_O (Eq. 32). Eq. 33 writes r as K_O times
//! p minus an integral that grows for ever, which loses precision in f32.
//! Instead the residual ODE is discretised exactly: over one sample period T,
//! with τ_ext taken constant at its interval mean,
//!
//! ```text
//! γ = exp(−K_O T),   r_k = γ r_{k−1} + (1 − γ) τ̄,   τ̄ = (p_k − p_{k−1})/T − (β_k + β_{k−1})/2
//! ```
//!
//! τ̄ is the exact mean of ṗ − β over the interval up to the trapezoidal error
//! in the mean of β (O(T²)). The update is a convex combination of the old
//! residual and the new measurement for every K_O T > 0, so it is stable for any
//! gain (forward Euler of Eq. 33 diverges once K_O T > 2).
//!
//! F_e follows from Eq. 34 with the factor of ERRATA 10, [`CONTACT_FINGERS`].
//!
//! # Transients: the gain scheduled on the innovation
//!
//! A fixed K_O trades lag for noise: at K_O = 100 1/s a force that rises in a
//! few milliseconds (a finger hitting a spring) is trailed by up to 3 N, and a
//! gain fast enough to follow it multiplies the noise of a held grasp. The
//! observer therefore runs at K_O while the measurements agree with the
//! residual, and raises its gain towards `observer.K_max` while they do not
//! ([`MomentumObserver::update_adaptive`]). With the innovation
//! ν_k = τ̄_k − r_{k−1} (what the new sample says minus what the residual
//! believes):
//!
//! ```text
//! m_k = m_{k−1} + b_m (ν_k − m_{k−1})                    mean innovation, b_m = 1 − exp(−T/τ_m)
//! V_k = V_{k−1} + b_V (m_k² − V_{k−1})                    its variance without transients, if m_k² < n² V_{k−1}
//!     = V_{k−1} + (b_V/10)(n² − 1) V_{k−1}                otherwise (a transient)
//! s_k = clamp((|m_k|/√V_k − n)/n, 0, 1)                 transient score
//! b_k = b_O + (b_max − b_O) s_k                          b_O = 1 − exp(−K_O T), b_max = 1 − exp(−K_max T)
//! r_k = r_{k−1} + b_k ν_k
//! ```
//!
//! n = `observer.n_sigma`. Noise alone keeps |m| within n √V nearly always, so
//! a held grasp sees the plain K_O observer (the recursion is Eq. 32's exact
//! discretisation with b_O); a real change in τ_ext drives m out of that
//! band within a few samples and the gain rises until the residual has caught
//! up, then falls back. The clipped, slowed update keeps V the noise level: a
//! transient moves it by at most b_V (n² − 1)/10 V per sample (0.16 % at the
//! defaults), yet a prior far below the real noise is outgrown. The lag left
//! while the gain is high is about |m|, bounded by a few √V.
//!
//! # The velocity filter's lag (L1–L3, `observer.lag_match`)
//!
//! An option, off by default: what it gains and what it costs is measured
//! at the end of this section.
//! p = M(θ) θ̇ is built from v̂, which the tracking loop delays
//! ([`crate::filter`]): v̂ = G v, G the loop's rate transfer, a double pole
//! at ω_v, τ_v ≈ 2/ω_v (4.57 ms at the default 400 rad/s) behind. β comes from
//! the sample's own ŷ and pressures, without that delay. So
//! τ̄ = Δp/T − β̄ is G ṗ − β = τ_ext + (G − 1) ṗ ≈ τ_ext − τ_v p̈: a slider
//! swinging on the sealed chambers' gas springs (p̈ = −Ω² p) reads as a force
//! against its own speed. After a hand let go of the squeeze of Fig. 17 the
//! estimate swung by ±1 N with nothing touching, about −1 N at +0.2 m/s on
//! the simulated gripper, and at the stop arrivals of the tolerance study
//! the error fitted −6.1 N s/m × ẏ (r = −0.89), which stays when the
//! plant's friction and sensor lags are switched off.
//!
//! Taking the lag off the measurement would amplify the noise the loop is
//! there to filter; giving the prediction the same lag does not. The model
//! says ṗ = β + τ_ext, and r is the present estimate of τ_ext, so with both
//! passed through G ([`crate::filter::RateFilter`], run with the loop's gains
//! of the sample)
//!
//! ```text
//! ν_L = Δp/T − G β_{k−1} − G r_{k−1}  ≈  G (τ_ext − r)                (L1)
//! ```
//!
//! G is fed the previous sample's values because the loop's Δv̂/T at sample
//! k sits where its rate of sample k − 1 does (the loop's v̂_k is the
//! velocity at k + 1/2 − αT/β; fed β_k and averaged like β̄, a half-sample
//! offset left 13 % of the error in the free swing of the unit test). ν_L
//! has no speed error, and at rest or in slow motion the same fixed point
//! r = τ_ext as ν, with no added lag but for half a sample of β's timing
//! (filtering β alone would add τ_v to every slow change of the force: up to
//! 0.16 N of extra bias while the spring grasp's force rises).
//! But r enters ν_L through G, a delay inside the observer's own loop:
//! ṙ = K G (τ_ext − r) keeps a phase margin of 63° at K_O = 100 1/s and only
//! 14° at K_max = 500 1/s (ω_v = 400 rad/s). So only the K_O part of the gain
//! works on ν_L; the part that the scheduler adds on a transient works on
//! the innovation ν = τ̄ − r, whose r enters at once:
//!
//! ```text
//! r_k = r_{k−1} + b_O ν_L + (b_k − b_O) ν                              (L2)
//! ```
//!
//! Without a transient (b_k = b_O) this is the K_O observer of Eq. 32 on
//! ν_L. The transient test stays on ν, which sees a change first. While the
//! gain is raised the lag's error is back in part, so the end stops keep
//! their speed term ([`crate::stop`], c_v).
//!
//! What the scheduler adds to r, and what the end stop writes into it (S6),
//! is a change of belief about the force, not of the momentum, so it goes
//! into the lagged copy G r at once:
//!
//! ```text
//! G r ← G r + (b_k − b_O) ν                                            (L3)
//! ```
//!
//! Left to the lag, the K_O part did not see such a change for the lag's
//! 5 ms and held it: an ADC step of P2 near the closing stop threw the
//! estimate to 1.1 N for one sample (σ_F 1.4 N, which D2 refuses), and where
//! the plain observer had let it fall to 0.99 N the next sample, the matched
//! one still read 1.08 N and 1.00 N two samples on: seven false contacts on
//! three units of the 200-unit study (119, 143, 187), none with (L3). The price is in
//! slow ramps that keep the gain raised, where (L3) lets r trail a little
//! more (the spring grasp's p99 rose from 0.52 to 0.56 N on 40 units).
//!
//! Measured on the 200-unit tolerance study (median / p95 / worst): the F_e
//! p99 went from 0.86 / 1.22 / 1.82 N to 0.69 / 1.11 / 2.01 N and the onset
//! latency from 11 / 44 / 89 to 11 / 33 / 61 ms, mostly from the free swings
//! of passive mode. But ν_L sees a change of β, an inflation pressing an
//! object, only through G, some 5 ms later than ν, and a force controller
//! closed on F_e (the suite's force-control run, legacy plant) rang at
//! 18 Hz with it. Hence off by default: for passive mode and free motion,
//! not for force loops (docs/model.md has the whole comparison).
//!
//! # Uncertainty of F_e
//!
//! The 1-σ uncertainty of the residual has three parts (in N, per finger,
//! after the Eq. 34 scaling by 2 ∂x/∂θ):
//!
//! ```text
//! σ_F² = σ_model² + σ_noise² + (s_k m_F)²
//! σ_noise² = V_F b_k/(2 − b_k)
//! ```
//!
//! σ_model (`observer.sigma_model`) covers what the model leaves out
//! (friction, the spring law's misfit, the thermal correction's error).
//! σ_noise is the noise through the observer at its present gain: b/(2 − b)
//! is the variance gain of r_k = r + b (x − r) for white x, applied to V_F, the
//! mean innovation's variance in N². (The innovation is not white: the
//! velocity filter colours it. Taking its full single-sample variance,
//! V (2 − b_m)/b_m, overstated σ so much that ±2σ held 99.4–100 % of the
//! errors on the demo's grasps; V itself gives 94–99 %.) s_k m_F is the lag
//! of a transient that the residual has not caught up yet, counted while the
//! score says there is one. The default σ_model = 0.05 N was chosen on the
//! demo's recorded grasps (contact loss, grasp cycles, spring, stiffness
//! objects, contour, force control: ±2σ holds 93.8–99.6 % of each whole run, 96.1 % pooled).
use crate::dynamics::SpringModel;
use crate::filter::RateFilter;
use crate::kinematics::{Linkage, LinkagePoint};
use crate::{c, Real};
use serde::{Deserialize, Serialize};

/// Number of fingers that carry the contact force F_e (ERRATA 10).
///
/// The paper's grasps are symmetric: the object loads both fingers with the same
/// force, so the contact's generalised force is 2 F_e ∂x/∂θ and F_e (the
/// per-finger force a load cell between the fingers reads) is r/(2 ∂x/∂θ).
/// An asymmetric use (one finger against a fixed wall) would set this to 1.
pub const CONTACT_FINGERS: f64 = 2.0;

/// The known part β of ṗ (Eq. 29 without the contact term), N m.
///
/// `f_a` = A_eff (P1 − P2) (Eq. 25), `y` and `theta` on the linkage, `gravity_dir`
/// = −Ŷ_G·Z_U (A23).
pub fn beta<T: Real>(
    linkage: &Linkage<T>,
    spring: &SpringModel<T>,
    f_a: T,
    y: T,
    theta: T,
    theta_dot: T,
    gravity_dir: T,
) -> T {
    beta_at(
        linkage,
        spring,
        f_a,
        y,
        &linkage.point(theta),
        theta_dot,
        gravity_dir,
    )
}

/// [`beta`] at a pose whose trigonometry is already known (the estimator's
/// per-sample path).
pub fn beta_at<T: Real>(
    linkage: &Linkage<T>,
    spring: &SpringModel<T>,
    f_a: T,
    y: T,
    point: &LinkagePoint<T>,
    theta_dot: T,
    gravity_dir: T,
) -> T {
    (f_a - spring.force(y)) * point.dy_dtheta(linkage)
        + point.coriolis(linkage, theta_dot) * theta_dot
        - point.gravity_torque(linkage, gravity_dir)
}

/// 1 − γ = 1 − exp(−K_O T), the weight of the new measurement in the exact
/// discrete residual update (Eq. 32, module doc), through expm1: exact for small K_O T, where 1 − exp(−x) would cancel.
pub fn blend<T: Real>(k_o: T, dt: T) -> T {
    -(-(k_o * dt)).exp_m1()
}

/// Eq. 34 with ERRATA 10: the per-finger contact force from the residual, N.
pub fn contact_force<T: Real>(r: T, dx_dtheta: T) -> T {
    r / (c::<T>(CONTACT_FINGERS) * dx_dtheta)
}

/// Discrete state of the observer: the residual and the previous sample's p and β.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct MomentumObserver<T> {
    /// Residual r ≈ τ_ext = 2 F_e ∂x/∂θ, N m.
    pub r: T,
    /// Momentum at the previous sample, N m s.
    pub p_prev: T,
    /// β at the previous sample, N m.
    pub beta_prev: T,
    /// False until the first sample, which only records p and β (r stays 0).
    pub primed: bool,
    /// The innovation's transient monitor (module doc), in N m.
    pub innovation: InnovationMonitor<T>,
    /// Gain 1 − γ applied at the last update.
    pub gain: T,
    /// Transient score s ∈ [0, 1] that set it.
    pub score: T,
    /// β through the velocity filter's lag (module doc), N m.
    pub beta_lag: RateFilter<T>,
    /// The residual through the same lag, N m.
    pub r_lag: RateFilter<T>,
}

/// Weights of the adaptive update for one sample period (module doc).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveGains<T> {
    /// b_O = 1 − exp(−K_O T).
    pub slow: T,
    /// b_max = 1 − exp(−K_max T), at least b_O.
    pub fast: T,
    /// b_m = 1 − exp(−T/τ_m): the mean innovation's low-pass.
    pub mean: T,
    /// b_V = 1 − exp(−T/τ_V): the noise level's low-pass.
    pub var: T,
    /// Transient threshold n, in standard deviations of m.
    pub n_sigma: T,
    /// The K_O part works on the lag-matched innovation ν_L (L1–L3,
    /// `observer.lag_match`); false: on ν, Eq. 32 as written.
    pub lag_match: bool,
}

/// Time constant τ_m of the mean innovation, s: 2 ms averages the colour of
/// the velocity filter's noise (1/ω_v = 2.5 ms) over a couple of samples and
/// adds about that much to the detection of a transient.
pub const TAU_MEAN: f64 = 0.002;

/// Time constant τ_V of the innovation's noise level, s: 0.5 s, long against
/// any transient and short against a change of the sensor's noise.
pub const TAU_VAR: f64 = 0.5;

/// Prior standard deviation of the mean innovation, N (per finger), until the
/// noise level has been learnt: a generous 0.1 N, so that the start-up sees
/// no false transients; the clipped update learns the real level within τ_V.
pub const NU_PRIOR: f64 = 0.1;

/// Floor of the noise level √V, N (per finger): keeps the score finite on
/// noise-free data, where every change is a transient.
pub const NU_FLOOR: f64 = 1e-4;

/// A transient test on an innovation sequence x_k (module doc): its mean m
/// over τ_m against the standard deviation √V that m has without transients.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct InnovationMonitor<T> {
    /// Mean innovation m, in the innovation's unit.
    pub mean: T,
    /// Variance V of m without transients; 0 until the first sample sets the prior.
    pub var: T,
}

impl<T: Real> InnovationMonitor<T> {
    /// Feeds one innovation; returns the transient score s ∈ [0, 1]. `prior`
    /// is √V before anything was learnt, `floor` the least √V.
    pub fn score(&mut self, x: T, prior: T, floor: T, g: &AdaptiveGains<T>) -> T {
        self.mean += g.mean * (x - self.mean);
        // Held inputs make m decay geometrically into the subnormal range,
        // where arithmetic is a hundred times slower on x86 (as for the
        // detection's rate, crate::detection::FDOT_FLUSH).
        if self.mean.abs() < c::<T>(crate::detection::FDOT_FLUSH) {
            self.mean = T::zero();
        }
        if self.var <= T::zero() {
            self.var = prior * prior;
        }
        let m2 = self.mean * self.mean;
        let cap = g.n_sigma * g.n_sigma * self.var;
        // Beyond the threshold the sample is a transient, not noise: it moves
        // V a tenth as fast, only so that a prior far below the real noise
        // level is still outgrown (within about 10 τ_V).
        let (w, x) = if m2 < cap {
            (g.var, m2)
        } else {
            (g.var * c::<T>(0.1), cap)
        };
        self.var += w * (x - self.var);
        if self.var < floor * floor {
            self.var = floor * floor;
        }
        let z = self.mean.abs() / self.var.sqrt();
        ((z - g.n_sigma) / g.n_sigma).max(T::zero()).min(T::one())
    }
}

impl<T: Real> AdaptiveGains<T> {
    /// The weights for gains `k_o` ≤ `k_max` (1/s) over `dt` (s).
    pub fn new(k_o: T, k_max: T, n_sigma: T, dt: T) -> Self {
        let slow = blend(k_o, dt);
        let fast = blend(k_max, dt);
        AdaptiveGains {
            slow,
            fast: if fast > slow { fast } else { slow },
            mean: crate::lowpass_weight(dt, c::<T>(TAU_MEAN)),
            var: crate::lowpass_weight(dt, c::<T>(TAU_VAR)),
            n_sigma,
            lag_match: false,
        }
    }

    /// The same weights with the K_O part on the lag-matched innovation
    /// (L1–L3) if `on`.
    pub fn with_lag_match(self, on: bool) -> Self {
        AdaptiveGains { lag_match: on, ..self }
    }
}

impl<T: Real> MomentumObserver<T> {
    /// Advances the residual by one sample of period `dt` (> 0) with gain `k_o` (> 0);
    /// `p` = M(θ) θ̇ and `beta` from [`beta`] at the new sample. Returns r.
    pub fn update(&mut self, p: T, beta: T, dt: T, k_o: T) -> T {
        self.update_blended(p, beta, dt, blend(k_o, dt))
    }

    /// [`MomentumObserver::update`] with 1 − γ = [`blend`]`(k_o, dt)` already
    /// computed: a fixed sample period needs the exponential only once.
    pub fn update_blended(&mut self, p: T, beta: T, dt: T, one_minus_gamma: T) -> T {
        if self.primed {
            let tau_mean = (p - self.p_prev) / dt - (beta + self.beta_prev) * c::<T>(0.5);
            self.r += one_minus_gamma * (tau_mean - self.r);
        }
        self.p_prev = p;
        self.beta_prev = beta;
        self.primed = true;
        self.r
    }

    /// One sample of the adaptive observer (module doc): like
    /// [`MomentumObserver::update_blended`] with the gain scheduled on the
    /// larger of its own transient score and `extra` (the displacement
    /// tracker's, ∈ [0, 1]), and its K_O part compared with the prediction
    /// through the velocity filter's lag. `scale` = 2 ∂x/∂θ (m) converts the
    /// N-valued prior and floor to the residual's N m. `regular`: the sample
    /// is one nominal period after the last (false after skipped samples,
    /// whose long interval says nothing about the noise and must not be taken
    /// for a transient: that sample gets the plain K_O update). `lag`: the
    /// velocity filter's gains (α, β) at this sample ([`crate::filter`]);
    /// (1, 1) makes the lagged copies the previous sample's β and r. Returns r.
    #[allow(clippy::too_many_arguments)]
    pub fn update_adaptive(
        &mut self,
        p: T,
        beta: T,
        dt: T,
        scale: T,
        extra: T,
        regular: bool,
        lag: (T, T),
        g: &AdaptiveGains<T>,
    ) -> T {
        if self.primed {
            let rate = (p - self.p_prev) / dt;
            let nu = rate - (beta + self.beta_prev) * c::<T>(0.5) - self.r;
            if regular {
                let score = self.innovation.score(
                    nu,
                    c::<T>(NU_PRIOR) * scale,
                    c::<T>(NU_FLOOR) * scale,
                    g,
                );
                self.score = if extra > score { extra } else { score };
            } else {
                self.score = T::zero();
            }
            self.gain = g.slow + (g.fast - g.slow) * self.score;
            if g.lag_match {
                // (L1): the model's rate of momentum, β + r, through v̂'s lag,
                // from the previous sample's values (the loop's Δv̂/T of sample
                // k sits where its rate of sample k − 1 does).
                let beta_lag = self.beta_lag.update_with_gains(self.beta_prev, dt, lag);
                let r_lag = self.r_lag.update_with_gains(self.r, dt, lag);
                let nu_lag = rate - beta_lag - r_lag;
                // (L2); the scheduler's part is a change of belief, not of the
                // momentum, and reaches the lagged copy at once (L3).
                let raised = (self.gain - g.slow) * nu;
                self.r += g.slow * nu_lag + raised;
                self.r_lag.rate += raised;
            } else {
                self.r += self.gain * nu;
            }
        } else {
            self.gain = g.slow;
            self.score = T::zero();
        }
        self.p_prev = p;
        self.beta_prev = beta;
        self.primed = true;
        self.r
    }

    /// Replaces the residual by `r` (N m), as the end stop does with the
    /// force it estimates ([`crate::stop`], S6): the change reaches the
    /// lagged copy at once (L3), since it is a belief about the force, not a
    /// change of the momentum that the lag would have delayed. Without
    /// `observer.lag_match` the lagged copy never runs (never primed), and
    /// is left alone; its first sample starts it at r.
    pub fn set_residual(&mut self, r: T) {
        if self.r_lag.primed {
            self.r_lag.rate += r - self.r;
        }
        self.r = r;
    }

    /// The 1-σ uncertainty of the residual in N m (module doc), without the
    /// model term, after the last [`MomentumObserver::update_adaptive`].
    pub fn sigma_residual(&self) -> T {
        let two = c::<T>(2.0);
        let m = &self.innovation;
        let noise2 = m.var * self.gain / (two - self.gain);
        let lag = m.mean * self.score;
        (noise2 + lag * lag).sqrt()
    }

    /// Records p and β and sets the residual to 0 with no transient pending:
    /// used while the slider is at an end stop ([`crate::stop`]), whose force
    /// is not the object's. The noise level is kept.
    pub fn clear(&mut self, p: T, beta: T) {
        self.set_residual(T::zero());
        self.innovation.mean = T::zero();
        self.hold(p, beta);
    }

    /// Records p and β without moving r: used on samples whose θ was clamped,
    /// so that the next good sample does not see a jump in p.
    pub fn hold(&mut self, p: T, beta: T) {
        self.p_prev = p;
        self.beta_prev = beta;
        self.primed = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit-mass point pushed by a known force: p = v, β = u(t); the residual
    /// must be the first-order lag of the unknown force, exactly at the samples.
    #[test]
    fn residual_is_exact_first_order_lag_of_a_step() {
        let (k_o, dt) = (50.0, 1e-3);
        let f_ext = 3.0;
        let mut obs = MomentumObserver::<f64>::default();
        // v̇ = f_ext for t ≥ 0 (β = 0): p_k = f_ext k dt exactly.
        for k in 0..=400 {
            let r = obs.update(f_ext * k as f64 * dt, 0.0, dt, k_o);
            let t = k as f64 * dt;
            let expected = f_ext * (1.0 - (-k_o * t).exp());
            assert!((r - expected).abs() < 1e-12, "k = {k}: {r} vs {expected}");
        }
    }

    #[test]
    fn known_part_is_removed() {
        // ṗ = β + τ with β = 2 sin t and τ = 0.5: p = 2 (1 − cos t) + 0.5 t.
        let (k_o, dt) = (100.0, 1e-3);
        let mut obs = MomentumObserver::<f64>::default();
        let mut r = 0.0;
        for k in 0..=2000 {
            let t = k as f64 * dt;
            r = obs.update(2.0 * (1.0 - t.cos()) + 0.5 * t, 2.0 * t.sin(), dt, k_o);
        }
        // Trapezoidal mean of β: error ≤ dt²/12 · max|β''| = 1.7e-7.
        assert!((r - 0.5).abs() < 1e-6, "r = {r}");
    }

    #[test]
    fn any_gain_is_stable() {
        // Noisy momentum with K_O T from 0.001 to 1000: r stays a convex mix of the
        // measured τ̄, so |r| ≤ max|τ̄|.
        for k_o in [1.0, 50.0, 2.0e3, 5.0e4, 1.0e6] {
            let mut obs = MomentumObserver::<f32>::default();
            let dt = 1e-3f32;
            for k in 0..5000 {
                let p = if k % 3 == 0 { 1e-3 } else { -1e-3 };
                let r = obs.update(p, 0.0, dt, k_o);
                assert!(
                    r.is_finite() && r.abs() <= 2.0 * 2e-3 / dt + 1e-3,
                    "K_O = {k_o}: r = {r}"
                );
            }
        }
    }

    #[test]
    fn hold_keeps_residual() {
        let mut obs = MomentumObserver::<f64>::default();
        obs.update(0.0, 0.0, 1e-3, 50.0);
        obs.update(1e-3, 0.0, 1e-3, 50.0);
        let r = obs.r;
        obs.hold(5.0, 7.0);
        assert_eq!(obs.r, r);
        assert_eq!((obs.p_prev, obs.beta_prev), (5.0, 7.0));
    }

    /// A unit-mass point (p = v, β = 0, scale 1): noise on the momentum and a
    /// force step. The adaptive observer must reach the step far sooner than
    /// the fixed K_O, and before the step behave like the fixed K_O
    /// (the transient test stays quiet on noise).
    #[test]
    fn adaptive_gain_follows_a_step_and_stays_slow_on_noise() {
        use crate::testing::Noise;
        let dt = 1e-3;
        let g = AdaptiveGains::new(100.0, 500.0, 3.0, dt);
        let (mut fixed, mut adaptive) = (MomentumObserver::<f64>::default(), MomentumObserver::<f64>::default());
        let mut noise = Noise(7);
        let (mut v, mut raised, mut reach) = (0.0, 0, [None, None]);
        for k in 0..3000 {
            let f = if k >= 2000 { 3.0 } else { 0.0 };
            v += f * dt;
            let p = v + 2e-5 * noise.gauss();
            let rf = fixed.update(p, 0.0, dt, 100.0);
            let ra = adaptive.update_adaptive(p, 0.0, dt, 1.0, 0.0, true, (1.0, 1.0), &g);
            if k > 500 && k < 2000 && adaptive.gain > g.slow {
                raised += 1;
            }
            for (i, r) in [rf, ra].into_iter().enumerate() {
                if k >= 2000 && reach[i].is_none() && r > 0.9 * 3.0 {
                    reach[i] = Some(k - 2000);
                }
            }
        }
        let (rf, ra) = (reach[0].unwrap(), reach[1].unwrap());
        // Fixed: 90 % after ln(10)/K_O = 23 ms.
        assert!((22..=24).contains(&rf), "fixed {rf}");
        assert!(ra * 2 <= rf, "adaptive {ra} ms vs fixed {rf} ms");
        // Noise alone raised the gain in under 1 % of the samples.
        assert!(raised < 15, "gain raised on {raised} noise samples");
    }

    #[test]
    fn held_input_leaves_no_subnormal_mean() {
        let g = AdaptiveGains::new(100.0, 500.0, 3.0, 1e-3);
        let mut m = InnovationMonitor::<f64>::default();
        m.score(1.0, 0.1, 1e-4, &g);
        for _ in 0..100_000 {
            m.score(0.0, 0.1, 1e-4, &g);
            assert!(m.mean == 0.0 || m.mean.is_normal());
        }
        assert_eq!(m.mean, 0.0);
    }

    #[test]
    fn factor_two_is_explicit() {
        assert_eq!(contact_force(0.2, 0.05), 2.0);
    }

    /// A mass on a spring swinging freely (τ_ext = 0), its momentum measured
    /// through the velocity filter ([`crate::filter`]). Compared with the
    /// un-lagged β (Eq. 32 as written), the residual reads the lag as a force
    /// against the speed, τ_v k v with τ_v the loop's velocity delay (module
    /// doc); through the lag-matched prediction (L1) it is a small fraction
    /// of that.
    #[test]
    fn a_free_swing_reads_no_force_through_the_matched_lag() {
        use crate::filter::{gains, velocity_delay, TrackingFilter};
        let (dt, omega_v, k_o, m, k) = (1e-3, 400.0, 100.0, 0.1, 600.0);
        // K_max = K_O: the lagged path alone.
        let g = AdaptiveGains::new(k_o, k_o, 3.0, dt).with_lag_match(true);
        let ab = gains(omega_v, dt);
        let w = (k / m as f64).sqrt(); // 77 rad/s
        let amp = 3e-3;
        let (mut filt, mut plain, mut matched) = (
            TrackingFilter::<f64>::default(),
            MomentumObserver::<f64>::default(),
            MomentumObserver::<f64>::default(),
        );
        let mut peak = [0.0f64; 2];
        for n in 0..2000 {
            let y = amp * (w * n as f64 * dt).cos();
            let (_, v) = filt.update_with_gains(y, dt, ab);
            let r = [
                plain.update(m * v, -k * y, dt, k_o),
                matched.update_adaptive(m * v, -k * y, dt, 1.0, 0.0, true, ab, &g),
            ];
            if n > 500 {
                for i in 0..2 {
                    peak[i] = peak[i].max(r[i].abs());
                }
            }
        }
        // (G − 1) ṗ at Ω = 77 rad/s: τ_v k Ω amp, through K_O's first-order lag.
        let expected = velocity_delay(omega_v, dt) * k * w * amp / (1.0 + (w / k_o).powi(2)).sqrt();
        assert!((peak[0] / expected - 1.0).abs() < 0.05, "Eq. 32 as written: {} vs {expected}", peak[0]);
        assert!(peak[1] < 0.02 * peak[0], "matched {} vs unmatched {}", peak[1], peak[0]);
    }

    /// A held slider whose known force ramps (ṗ = 0, β = −c t, so τ_ext = c t):
    /// the lag-matched update trails the ramp as Eq. 32 does, by about c/K_O,
    /// with nothing added for the velocity filter's lag: only half a sample,
    /// c T/2, because (L1) takes the previous sample's β where Eq. 32 takes
    /// the interval's mean.
    #[test]
    fn a_slow_ramp_gets_no_lag_from_the_matching() {
        use crate::filter::gains;
        let (dt, k_o, c) = (1e-3, 100.0, 30.0);
        let plain = AdaptiveGains::new(k_o, k_o, 3.0, dt);
        let mut lags = [0.0; 2];
        for (i, g) in [plain, plain.with_lag_match(true)].into_iter().enumerate() {
            let mut obs = MomentumObserver::<f64>::default();
            let mut r = 0.0;
            for n in 0..1000 {
                r = obs.update_adaptive(0.0, -c * n as f64 * dt, dt, 1.0, 0.0, true, gains(400.0, dt), &g);
            }
            lags[i] = c * 999.0 * dt - r;
        }
        assert!((lags[0] / (c / k_o) - 1.0).abs() < 0.06, "Eq. 32 lag {}", lags[0]);
        let half_sample = c * dt / 2.0;
        assert!(((lags[1] - lags[0]) / half_sample - 1.0).abs() < 0.01, "matched {} vs {}", lags[1], lags[0]);
    }

    /// A force step on a unit mass measured through the velocity filter, with
    /// the scheduler free to raise the gain to K_max = 500 1/s: (L2) keeps
    /// the lagged path at K_O, and the step settles without ringing.
    #[test]
    fn a_step_through_the_matched_lag_settles_at_high_gain() {
        use crate::filter::{gains, TrackingFilter};
        use crate::testing::Noise;
        let dt = 1e-3;
        let g = AdaptiveGains::new(100.0, 500.0, 3.0, dt).with_lag_match(true);
        let ab = gains(400.0, dt);
        let (mut filt, mut obs) = (TrackingFilter::<f64>::default(), MomentumObserver::<f64>::default());
        let mut noise = Noise(11);
        let (mut x, mut v, mut peak, mut last) = (0.0, 0.0, 0.0f64, 0.0);
        let mut raised = false;
        for n in 0..2000 {
            let f = if n >= 1000 { 3.0 } else { 0.0 };
            x += v * dt + 0.5 * f * dt * dt;
            v += f * dt;
            let (_, vh) = filt.update_with_gains(x + 1e-7 * noise.gauss(), dt, ab);
            last = obs.update_adaptive(vh, 0.0, dt, 1.0, 0.0, true, ab, &g);
            if n >= 1000 {
                peak = peak.max(last);
                raised |= obs.gain > g.slow;
            }
        }
        assert!(raised, "the step raised the gain");
        assert!(peak < 3.0 * 1.1, "overshoot: peak {peak}");
        assert!((last - 3.0).abs() < 0.03, "settled at {last}");
    }

    /// A slider at rest whose displacement reading takes one ADC step (a
    /// momentum pulse through the velocity filter): the force the observer
    /// reads from it is gone as soon with the matched lag as without it, since
    /// the scheduler's part of r reaches the lagged copy at once (L3).
    #[test]
    fn a_reading_step_fades_as_fast_with_the_matched_lag() {
        use crate::filter::{gains, TrackingFilter};
        use crate::testing::Noise;
        let dt = 1e-3;
        let plain = AdaptiveGains::new(100.0, 500.0, 3.0, dt);
        let ab = gains(400.0, dt);
        let mut held = [0usize; 2];
        for (i, g) in [plain, plain.with_lag_match(true)].into_iter().enumerate() {
            let (mut filt, mut obs) = (TrackingFilter::<f64>::default(), MomentumObserver::<f64>::default());
            let mut noise = Noise(5);
            let mut peak = 0.0f64;
            let mut trace = [0.0f64; 100];
            for n in 0..1100 {
                let y = if n >= 1000 { 30e-6 } else { 0.0 } + 0.1e-6 * noise.gauss();
                let (_, v) = filt.update_with_gains(y, dt, ab);
                let r = obs.update_adaptive(0.1 * v, 0.0, dt, 1.0, 0.0, true, ab, &g);
                if n >= 1000 {
                    trace[n - 1000] = r;
                    peak = peak.max(r);
                }
            }
            // The last sample still reading a quarter of the peak force.
            held[i] = trace.iter().rposition(|r| *r > 0.25 * peak).unwrap();
        }
        assert!(held[1] <= held[0] + 1, "matched held {} samples, plain {}", held[1], held[0]);
    }
}
