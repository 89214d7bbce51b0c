//! The pressure drop of the tube between the P1 sensor and the active chamber.
//!
//! Eq. 25 takes the actuator force from the active chamber's pressure,
//! F_a = A_eff (P1 − P2). On a real gripper the P1 sensor often sits on the
//! valve manifold, joined to the chamber by a tube and push-in fittings.
//! While air flows, the manifold is not at the chamber's pressure: higher
//! while inflating, lower while exhausting. The observer reads that
//! difference as a force: inflating, an F_a too large is balanced in the
//! momentum balance (Eq. 29) by an external force that opens the fingers,
//! i.e. a contact. On the simulated gripper the drop is about 6 kPa at the
//! start of an inflation (3 N of F_a, some 1 N of F_e), and it is what made
//! the tolerance study's false contacts: every one of them began 9–20 ms
//! after the inflation valve opened, with no object near, and their rate
//! followed the valve's conductance (r = +0.69) and the tube's (r = −0.51).
//!
//! The estimator cannot measure the chamber's pressure, but it knows the
//! flow that causes the drop, from the chamber it sees. The air that enters
//! the chamber, per unit time, is (energy balance of an adiabatic fill from
//! a supply at room temperature T0, V1 = A (S1 + y) the mirror of Eq. 19)
//!
//! ```text
//! ṁ R T0 = Q = V1 Ṗ1 / γ + P1 V̇1 = A [(S1 + y) Ṗ1 / γ + P1 ẏ]      (T1)
//! ```
//!
//! (adiabatic because a fill lasts tens of milliseconds and the chamber's
//! thermal time constant is seconds, ERRATA 6). A tube of sonic conductance
//! C (ISO 6358, critical ratio b = 0, the small-drop limit
//! ṁ = C ρ0 P √(1 − r²) ≈ C ρ0 √(2 P ΔP)) then drops
//!
//! ```text
//! ΔP = Q |Q| / (2 C² p_ref² P1),   p_ref = ρ0 R T0                     (T2)
//! ```
//!
//! with ρ0 = 1.185 kg/m³ at T0 = 293.15 K (ISO 6358's reference air), and
//! the chamber is at P1 − ΔP. The sensor's own line lags it by
//! `actuator.tau_line` τ, P1 ≈ P(t − τ), which F_a undoes with + τ Ṗ1 (a
//! lag of 1.5 kPa while the chamber fills at 1 kPa/ms, as large as the drop
//! at high pressure and of the other sign). Ṗ1 is the sample difference of the reading
//! through a first-order low-pass of [`TAU_RATE`]; ẏ is the tracking
//! filter's. Q is signed, so an exhaust (Q < 0) raises the chamber's
//! pressure over the manifold's. With both valves closed Q is the sealed
//! chamber's own compression, which (T1) makes nearly 0, and ΔP ∝ Q² is
//! negligible. `actuator.C_tube` = 0 (the default, the paper's sensor on
//! the chamber) switches the correction off.
use crate::params::Params;
use crate::{c, Real};
use serde::{Deserialize, Serialize};

/// Time constant of the low-pass on Ṗ1, s: 5 ms, longer than the valve's
/// own response (a few ms), over which the small manifold jumps by ΔP when
/// a valve opens (a rate that is the manifold's, not the chamber's), and
/// long enough that the sensor noise (80 Pa at 1 kHz, a raw rate of
/// 110 kPa/s, 34 kPa/s filtered) adds only a few Pa to ΔP, which is
/// quadratic in it, and some 50 Pa to the line's τ Ṗ1.
pub const TAU_RATE: f64 = 0.005;

/// Heat-capacity ratio γ of air (T1).
pub const GAMMA: f64 = 1.4;

/// ISO 6358 reference: ρ0 R T0, Pa (ρ0 = 1.185 kg/m³, R = 287.05 J/(kg K),
/// T0 = 293.15 K): the pressure that turns a volume flow of free air into
/// the mass flow of (T2).
pub const P_REF: f64 = 1.185 * 287.05 * 293.15;

/// Response time of the solenoid valves, s: when both close, the manifold
/// settles to the chamber's pressure as the flow through the closing valve
/// stops, and the drop decays with this time constant instead of following
/// (T1). Miniature 2/2 valves list 2–10 ms; 3 ms is typical.
pub const TAU_VALVE: f64 = 0.003;

/// Which way the valves make the air flow through the tube.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Inflation valve open: into the chamber, the manifold above it (ΔP ≥ 0).
    Inflating,
    /// Exhaust valve open: out of the chamber, the manifold below it (ΔP ≤ 0).
    Exhausting,
    /// Both closed: the manifold settles onto the chamber's pressure.
    Closed,
}

/// Largest drop taken, as a fraction of P1: beyond a quarter the small-drop
/// form of (T2) no longer holds, and a drop that large is a fault, not a tube.
pub const MAX_DROP: f64 = 0.25;

/// State of the drop estimate: the last reading, the filtered rate and the
/// last drop. (Three numbers only: the C API's storage has little room to spare.)
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct TubeState<T> {
    /// P1 reading of the previous sample, Pa (absolute); 0 before the first
    /// sample (an absolute pressure is positive).
    pub p_prev: T,
    /// Filtered Ṗ1, Pa/s.
    pub rate: T,
    /// ΔP of the last sample, Pa.
    pub drop: T,
}

/// The tube and chamber constants (T1–T2) the drop needs: parameters only,
/// so the estimator builds them once ([`Tube::of`]), not per sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tube<T> {
    /// Sonic conductance C of the tube and fittings, m³/(s Pa) (> 0).
    pub conductance: T,
    /// Chamber cross-section A of Eq. 19, m².
    pub area: T,
    /// Effective length S1 of the active chamber, m.
    pub s1: T,
}

impl<T: Real> Tube<T> {
    /// The constants of `p`: `actuator.C_tube`, Eq. 19's cross-section A of
    /// `bellows.d` and `bellows.D0`, and `calib.S1`.
    pub fn of(p: &Params<T>) -> Self {
        Tube {
            conductance: p.actuator.C_tube,
            area: chamber_area(p.bellows.d, p.bellows.D0),
            s1: p.calib.S1,
        }
    }
}

impl<T: Real> TubeState<T> {
    /// Feeds the sample's P1 (Pa, absolute) taken `dt` after the last one,
    /// with ŷ (m) and ẏ (m/s) and the valves' `flow`; returns ΔP (T2), Pa:
    /// the chamber is at P1 − ΔP. Both first-order lags (the rate's low-pass
    /// and the drop's decay) are discretised by backward Euler, weight
    /// dt/(τ + dt): stable for any dt, and no exponential per sample.
    ///
    /// The valves fix the sign of the flow. The manifold is a small volume,
    /// so at a valve's closing its pressure falls (or rises) onto the
    /// chamber's within the valve's response while the chamber itself
    /// barely moves; Ṗ1 is then the manifold's, not the chamber's, and (T1)
    /// would read a flow of the wrong sign. So with the inflation valve
    /// open ΔP ≥ 0, with the exhaust open ΔP ≤ 0, and with both closed the
    /// last ΔP decays with [`TAU_VALVE`].
    pub fn drop(&mut self, p1: T, y: T, y_dot: T, dt: T, flow: Flow, tube: &Tube<T>) -> T {
        self.track_rate(p1, dt);
        if tube.conductance <= T::zero() {
            return T::zero();
        }
        let q = tube.area * ((tube.s1 + y) * self.rate / c::<T>(GAMMA) + p1 * y_dot);
        let cp = tube.conductance * c::<T>(P_REF);
        let mut drop = q * q.abs() / (c::<T>(2.0) * cp * cp * p1);
        if drop.partial_cmp(&T::zero()).is_none() {
            // 0/0: no flow through a conductance so small that C² underflows.
            drop = T::zero();
        }
        let cap = c::<T>(MAX_DROP) * p1;
        drop = match flow {
            Flow::Inflating => drop.max(T::zero()).min(cap),
            Flow::Exhausting => drop.max(-cap).min(T::zero()),
            Flow::Closed => self.drop * c::<T>(TAU_VALVE) / (c::<T>(TAU_VALVE) + dt),
        };
        if drop.abs() < c::<T>(crate::detection::FDOT_FLUSH) {
            drop = T::zero();
        }
        self.drop = drop;
        drop
    }
}

impl<T: Real> TubeState<T> {
    /// The filtered Ṗ1 (Pa/s) after feeding the reading `p1` taken `dt` after the last.
    fn track_rate(&mut self, p1: T, dt: T) {
        let weight = dt / (c::<T>(TAU_RATE) + dt);
        if self.p_prev > T::zero() {
            self.rate += weight * ((p1 - self.p_prev) / dt - self.rate);
            // As for the detection's rate (crate::detection::FDOT_FLUSH): a
            // held reading must not leave a subnormal behind.
            if self.rate.abs() < c::<T>(crate::detection::FDOT_FLUSH) {
                self.rate = T::zero();
            }
        } else {
            self.rate = T::zero();
        }
        self.p_prev = p1;
    }
}

/// Eq. 19's cross-section A = π (d² + D0² + d D0) / 12, m².
pub fn chamber_area<T: Real>(d: T, d0: T) -> T {
    T::pi() * (d * d + d0 * d0 + d * d0) / c::<T>(12.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tube() -> Tube<f64> {
        Tube {
            conductance: 1e-8,
            area: chamber_area(0.025, 0.032),
            s1: 0.058658,
        }
    }

    /// A chamber filled at a constant rate with the slider still: after the
    /// low-pass has settled, the drop is (T2) of the flow (T1), computed
    /// here from the ISO 6358 law itself: ṁ = C ρ0 P_up √(1 − r²) solved
    /// for the downstream pressure.
    #[test]
    fn drop_matches_the_iso_6358_flow_of_a_steady_fill() {
        let t = tube();
        let (dt, rate) = (1e-3, 1.0e6); // 1 kPa/ms
        let mut s = TubeState::<f64>::default();
        let mut p = 120e3;
        let mut pc = 0.0;
        for _ in 0..50 {
            p += rate * dt;
            pc = p - s.drop(p, 0.0, 0.0, dt, Flow::Inflating, &t);
        }
        let m_dot = t.area * t.s1 * rate / GAMMA / (287.05 * 293.15);
        let rho0 = 1.185;
        // Exact ISO 6358 (b = 0): m = C ρ0 P (1 − (Pc/P)²)^½ → Pc = P √(1 − (m/(C ρ0 P))²).
        let exact = p * (1.0 - (m_dot / (t.conductance * rho0 * p)).powi(2)).sqrt();
        assert!(p - pc > 1e3, "drop {}", p - pc); // kilopascals: a real effect
        assert!(((p - pc) - (p - exact)).abs() < 0.03 * (p - exact), "{} vs {}", p - pc, p - exact);
    }

    /// An exhaust raises the chamber over the manifold; a held reading gives no drop.
    #[test]
    fn exhaust_reverses_the_sign_and_rest_gives_none() {
        let t = tube();
        let mut s = TubeState::<f64>::default();
        let mut p = 200e3;
        let mut d = 0.0;
        for _ in 0..50 {
            p -= 1e3;
            d = s.drop(p, 0.0, 0.0, 1e-3, Flow::Exhausting, &t);
        }
        assert!(d < -1e3, "{d}");
        for _ in 0..2000 {
            d = s.drop(p, 0.0, 0.0, 1e-3, Flow::Exhausting, &t);
        }
        assert_eq!(d, 0.0);
        assert_eq!(s.rate, 0.0);
    }

    /// Extreme conductances give a finite drop within the cap, never NaN:
    /// C² underflows to 0 for C = 1e-200 (f64) and 1e-30 (f32).
    #[test]
    fn extreme_conductances_stay_finite() {
        for c_t in [1e-200, 1e-30, 1e-12, 1e-8, 1e3, f64::MAX] {
            let t = Tube { conductance: c_t, ..tube() };
            let mut s = TubeState::<f64>::default();
            for k in 0..20 {
                let p = if k < 10 { 150e3 } else { 150e3 + 1e3 * k as f64 };
                let d = s.drop(p, 0.0, 0.0, 1e-3, Flow::Inflating, &t);
                assert!(d.is_finite() && d.abs() <= MAX_DROP * p, "C = {c_t:e}: {d}");
            }
            let t32 = Tube { conductance: c_t as f32, area: t.area as f32, s1: t.s1 as f32 };
            let mut s32 = TubeState::<f32>::default();
            for p in [150e3f32, 150e3, 151e3, 152e3] {
                let d = s32.drop(p, 0.0, 0.0, 1e-3, Flow::Inflating, &t32);
                assert!(d.is_finite(), "f32 C = {c_t:e}: {d}");
            }
        }
    }

    /// At the inflation valve's closing the manifold's pressure falls onto
    /// the chamber's: Ṗ1 < 0, which (T1) would take for an exhaust. The
    /// drop must instead decay from its last value with TAU_VALVE, and
    /// never change sign.
    #[test]
    fn a_closing_valve_lets_the_drop_decay_without_changing_sign() {
        let t = tube();
        let dt = 1e-3;
        let mut s = TubeState::<f64>::default();
        let mut p = 120e3;
        let mut d0 = 0.0;
        for _ in 0..30 {
            p += 1e3;
            d0 = s.drop(p, 0.0, 0.0, dt, Flow::Inflating, &t);
        }
        let mut prev = d0;
        for k in 1..=10 {
            p -= 2e3;
            let d = s.drop(p, 0.0, 0.0, dt, Flow::Closed, &t);
            assert!(d >= 0.0 && d <= prev, "sample {k}: {d} after {prev}");
            assert!((d - d0 * (TAU_VALVE / (TAU_VALVE + dt)).powi(k)).abs() < 1e-6 * d0);
            prev = d;
        }
        // Re-opened, a falling reading is no inflow: no drop, not a negative one.
        assert_eq!(s.drop(p - 2e3, 0.0, 0.0, dt, Flow::Inflating, &t), 0.0);
    }

    /// A sealed chamber compressed adiabatically (P V^γ constant) has no
    /// flow: (T1) gives Q = 0 and the drop vanishes.
    #[test]
    fn an_adiabatic_compression_has_no_flow() {
        let t = tube();
        let (dt, v) = (1e-3, -0.05); // the chamber shortens at 50 mm/s
        let (mut s, mut s2) = (TubeState::<f64>::default(), TubeState::<f64>::default());
        let (p0, l0) = (150e3, t.s1);
        let mut drop_max: f64 = 0.0;
        for k in 0..100 {
            let y = v * k as f64 * dt;
            let p = p0 * (l0 / (t.s1 + y)).powf(GAMMA);
            // ẏ of the chamber and the filtered Ṗ differ by the filter's lag;
            // after it settles the flow is the rounding of the lag only.
            let d = s.drop(p, y, v, dt, Flow::Inflating, &t) - s2.drop(p, y, v, dt, Flow::Exhausting, &t);
            if k > 20 {
                drop_max = drop_max.max(d.abs());
            }
        }
        assert!(drop_max < 20.0, "{drop_max} Pa");
    }
}
