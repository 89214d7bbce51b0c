//! An in-test gripper plant: the linkage dynamics of `dynamics.rs` (Eq. 23 with
//! ERRATA 8–10), a Boyle passive chamber and an imposed actuation, integrated
//! with fine RK4. Shared by the estimator's integration tests and the C API's
//! recorded-data test.

use estimator::dynamics::SpringModel;
use estimator::kinematics::Linkage;

/// Plant of the right half of the symmetric gripper in θ.
pub struct Plant {
    pub linkage: Linkage<f64>,
    pub spring: SpringModel<f64>,
    /// Effective piston area, m².
    pub a_eff: f64,
    /// −Ŷ_G·Z_U.
    pub gravity_dir: f64,
    /// Viscous damping on θ, N m s/rad (unknown to the estimator: it only acts while moving).
    pub damping: f64,
    pub theta: f64,
    pub theta_dot: f64,
    pub t: f64,
}

impl Plant {
    /// At rest at y = 0 at t = 0, undamped (set `damping`, e.g. with [`Plant::damping_for`]).
    pub fn at_rest(
        linkage: Linkage<f64>,
        spring: SpringModel<f64>,
        a_eff: f64,
        gravity_dir: f64,
    ) -> Self {
        Plant {
            linkage,
            spring,
            a_eff,
            gravity_dir,
            damping: 0.0,
            theta: linkage.theta_of_y(0.0).unwrap(),
            theta_dot: 0.0,
            t: 0.0,
        }
    }

    /// θ̈ from M θ̈ + C θ̇ + g + F_s ∂y/∂θ + b θ̇ = F_a ∂y/∂θ + 2 F_e ∂x/∂θ.
    pub fn accel(&self, theta: f64, theta_dot: f64, f_a: f64, f_e: f64) -> f64 {
        let l = &self.linkage;
        let y = l.y_of_theta(theta);
        let q = (f_a - self.spring.force(y)) * l.dy_dtheta(theta) + 2.0 * f_e * l.dx_dtheta(theta)
            - l.coriolis(theta, theta_dot) * theta_dot
            - l.gravity_torque(theta, self.gravity_dir)
            - self.damping * theta_dot;
        q / l.mass(theta)
    }

    /// Advances by `dt` in `n` RK4 steps; `f_a(t, theta)` and `f_e(t)` are evaluated at the stage times.
    pub fn advance(
        &mut self,
        dt: f64,
        n: usize,
        f_a: &dyn Fn(f64, f64) -> f64,
        f_e: &dyn Fn(f64) -> f64,
    ) {
        let h = dt / n as f64;
        for _ in 0..n {
            let (t, x, v) = (self.t, self.theta, self.theta_dot);
            let acc = |t: f64, x: f64, v: f64| self.accel(x, v, f_a(t, x), f_e(t));
            let (k1x, k1v) = (v, acc(t, x, v));
            let (k2x, k2v) = (
                v + 0.5 * h * k1v,
                acc(t + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v),
            );
            let (k3x, k3v) = (
                v + 0.5 * h * k2v,
                acc(t + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v),
            );
            let (k4x, k4v) = (v + h * k3v, acc(t + h, x + h * k3x, v + h * k3v));
            self.theta += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            self.theta_dot += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            self.t += h;
        }
    }

    pub fn y(&self) -> f64 {
        self.linkage.y_of_theta(self.theta)
    }

    pub fn x_f(&self) -> f64 {
        self.linkage.x_f_of_theta(self.theta)
    }

    /// Damping for a damping ratio ζ around θ, from the linear stiffness k_a (∂y/∂θ)².
    pub fn damping_for(&self, zeta: f64, k_a: f64, theta: f64) -> f64 {
        let l = &self.linkage;
        let k_theta = k_a * l.dy_dtheta(theta).powi(2);
        2.0 * zeta * (k_theta * l.mass(theta)).sqrt()
    }
}

/// Isothermal Boyle passive chamber (Eq. 20): P2 = P0 S/(S − y).
pub fn boyle_p2(p0: f64, s: f64, y: f64) -> f64 {
    p0 * s / (s - y)
}

/// Smooth 0 → 1 over [t0, t0 + width] (raised cosine), so the undamped modes are barely excited.
pub fn smooth_step(t: f64, t0: f64, width: f64) -> f64 {
    if t <= t0 {
        0.0
    } else if t >= t0 + width {
        1.0
    } else {
        0.5 * (1.0 - (core::f64::consts::PI * (t - t0) / width).cos())
    }
}

pub const P_ATM: f64 = 101_325.0;
pub const S_PAPER: f64 = 0.058658;

/// One sampled grasp on the default gripper at 1 kHz, true values alongside:
/// - 0–0.35 s inflation (P1 +60 kPa), 0.6 s an object loads both fingers with
///   3 N (smoothly);
/// - 0.8 s both valves close (passive mode: the active chamber is sealed, P1
///   follows Boyle on V1 = A (S1 + y));
/// - 1.0 s the object is pulled out (F_e drops to 0 within 2 ms);
/// - 1.3 s the exhaust opens and P1 falls back to atmospheric by 1.6 s.
///
/// Returns (input, true y, true F_e) per sample.
pub fn grasp_scenario(t_end: f64) -> Vec<(estimator::Input<f64>, f64, f64)> {
    use estimator::Input;
    let dt = 1e-3;
    let linkage = Linkage::default();
    let theta0 = linkage.theta_of_y(0.0).unwrap();
    let a_eff = core::f64::consts::PI * 0.025f64.powi(2) / 4.0;
    let mut plant = Plant::at_rest(linkage, SpringModel::Linear { k_a: 2316.7 }, a_eff, 1.0);
    plant.damping = plant.damping_for(0.7, 2316.7, theta0);
    let p1_inflate = |t: f64| P_ATM + 60_000.0 * smooth_step(t, 0.05, 0.3);
    let f_e = |t: f64| 3.0 * smooth_step(t, 0.6, 0.05) - 3.0 * smooth_step(t, 1.0, 0.002);
    let (t_seal, t_open) = (0.8, 1.3);
    let mut seal: Option<(f64, f64)> = None;
    let mut vent_from: Option<f64> = None;
    let mut out = Vec::new();
    let n = (t_end / dt).round() as usize;
    for k in 0..=n {
        let t = k as f64 * dt;
        let sealed = t >= t_seal - 1e-9 && t < t_open - 1e-9;
        if sealed && seal.is_none() {
            seal = Some((p1_inflate(t), plant.y()));
        }
        if t >= t_open - 1e-9 && vent_from.is_none() {
            let (p1s, ys) = seal.unwrap();
            vent_from = Some(p1s * (S_PAPER + ys) / (S_PAPER + plant.y()));
        }
        let p1_of = |t: f64, y: f64| match (seal, vent_from) {
            (_, Some(pv)) => pv + (P_ATM - pv) * smooth_step(t, t_open, 0.3),
            (Some((p1s, ys)), None) => p1s * (S_PAPER + ys) / (S_PAPER + y),
            _ => p1_inflate(t),
        };
        let y = plant.y();
        out.push((
            Input {
                p1: p1_of(t, y),
                p2: boyle_p2(P_ATM, S_PAPER, y),
                valve_inflate: t < t_seal - 1e-9,
                valve_exhaust: t >= t_open - 1e-9,
                gravity_dir: 1.0,
                dt,
            },
            y,
            f_e(t),
        ));
        let f_a = |t: f64, theta: f64| {
            let y = linkage.y_of_theta(theta);
            a_eff * (p1_of(t, y) - boyle_p2(P_ATM, S_PAPER, y))
        };
        plant.advance(dt, 50, &f_a, &f_e);
    }
    out
}
