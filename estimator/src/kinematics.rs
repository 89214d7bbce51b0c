//! Kinematics of the symmetric 6-bar linkage (Appendix 1, Eq. A1–A11, ERRATA 7).
//!
//! Sketch of the right half (gripper frame, y along the slider):
//!
//! ```text
//!            D ●────────── finger (link 5) ── tip at x_f
//!             /
//!          l / θ0      B
//!           /     R  ●
//!        C ●───────/   \  L
//!   (0,y_C)       θ     \
//!                        ● A (0, y)  slider (link 1), pushed by the bellows
//! ```
//!
//! A6 (L sin α = R sin θ) puts the crank pivot C on the slider axis, x_C = 0
//! (ERRATA 7). Closing the loop C–B–A gives y = R cos θ + y_C − c with
//! c = √(L² − R² sin² θ) (A7). The finger CD is fixed to the crank at θ0, so the
//! fingertip is x_f = l sin(θ − θ0) + x_tip. Inflation (y > 0) turns θ down and
//! closes the fingers (x_f decreases).
use crate::{c, Real};
use serde::{Deserialize, Serialize};
/// This stage's parameters: declared by their rows in [`crate::schema`], generated in
/// [`crate::params`].
pub use crate::params::Linkage;


/// Sine and cosine of the linkage's fixed angles, taken once per parameter set
/// so that a pose ([`LinkagePoint`]) costs no trigonometric call.
///
/// With them sin(θ − θ0) and sin(θ − θ0 + β0) follow from sin θ and cos θ by the
/// angle-addition formulas.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct FixedAngles<T> {
    /// sin θ0 and cos θ0 (finger CD against crank CB).
    pub sin_theta_0: T,
    pub cos_theta_0: T,
    /// sin and cos of θ0 − β0 (crank CB against link 3's centre of mass).
    pub sin_com_3: T,
    pub cos_com_3: T,
}

/// One pose θ of the linkage with the trigonometry every per-sample quantity
/// shares: ∂y/∂θ (A11), ∂x/∂θ, x_f, J and J′ (A17, ERRATA 8), g (A29).
///
/// The estimator evaluates all of them at the same θ each sample; computing
/// sin θ, cos θ, c and the finger angles once ([`Linkage::point_of_y`], no
/// sine or cosine at all) instead of in every function removes a dozen
/// trigonometric calls per sample. The per-θ functions of [`Linkage`] for
/// ∂y/∂θ, J, J′ and g build a point with [`Linkage::point`] and call the
/// methods here, so both paths share one formula.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkagePoint<T> {
    /// Crank angle θ, rad.
    pub theta: T,
    /// sin θ.
    pub sin: T,
    /// cos θ.
    pub cos: T,
    /// c = √(L² − R² sin² θ) = L cos α (A7), m.
    pub c: T,
    /// sin(θ − θ0): the finger angle (A5).
    pub sin_phi: T,
    /// cos(θ − θ0).
    pub cos_phi: T,
    /// sin(θ − θ0 + β0): link 3's centre of mass (A20).
    pub sin_com_3: T,
}

impl<T: Real> LinkagePoint<T> {
    /// Slider displacement y(θ), A7, m.
    pub fn y(&self, l: &Linkage<T>) -> T {
        l.R * self.cos + l.y_C - self.c
    }

    /// ∂y/∂θ (A11), m/rad; see [`Linkage::dy_dtheta`].
    pub fn dy_dtheta(&self, l: &Linkage<T>) -> T {
        l.R * l.R * self.sin * self.cos / self.c - l.R * self.sin
    }

    /// ∂²y/∂θ², m/rad²; see [`Linkage::d2y_dtheta2`].
    pub fn d2y_dtheta2(&self, l: &Linkage<T>) -> T {
        let (s, co, cc) = (self.sin, self.cos, self.c);
        let r2 = l.R * l.R;
        r2 * (co * co - s * s) / cc + r2 * r2 * s * s * co * co / (cc * cc * cc) - l.R * co
    }

    /// Right fingertip position x_f = l sin(θ − θ0) + x_tip, m.
    pub fn x_f(&self, l: &Linkage<T>) -> T {
        l.l * self.sin_phi + l.x_tip
    }

    /// ∂x/∂θ = l cos(θ − θ0), m/rad.
    pub fn dx_dtheta(&self, l: &Linkage<T>) -> T {
        l.l * self.cos_phi
    }

    /// ∂²x/∂θ² = −l sin(θ − θ0), m/rad².
    pub fn d2x_dtheta2(&self, l: &Linkage<T>) -> T {
        -l.l * self.sin_phi
    }
}

impl<T: Real> Linkage<T> {
    /// c(θ) = √(L² − R² sin² θ) = L cos α.
    ///
    /// Written as √((L − R sin θ)(L + R sin θ)); with L > R it never vanishes,
    /// which is what keeps cos α > 0 on the whole branch.
    pub fn c(&self, theta: T) -> T {
        self.c_of_sin(theta.sin())
    }

    /// c from sin θ (see [`Linkage::c`]).
    fn c_of_sin(&self, sin_theta: T) -> T {
        let rs = self.R * sin_theta;
        ((self.L - rs) * (self.L + rs)).sqrt()
    }

    /// The fixed angles' sine and cosine, for [`Linkage::point_from_cos`] and
    /// [`Linkage::point_of_y`].
    pub fn fixed_angles(&self) -> FixedAngles<T> {
        let (sin_theta_0, cos_theta_0) = self.theta_0.sin_cos();
        let (sin_com_3, cos_com_3) = (self.theta_0 - self.beta_0).sin_cos();
        FixedAngles {
            sin_theta_0,
            cos_theta_0,
            sin_com_3,
            cos_com_3,
        }
    }

    /// The pose at θ, every sine and cosine evaluated directly (three calls).
    pub fn point(&self, theta: T) -> LinkagePoint<T> {
        let (sin, cos) = theta.sin_cos();
        let phi = theta - self.theta_0;
        let (sin_phi, cos_phi) = phi.sin_cos();
        LinkagePoint {
            theta,
            sin,
            cos,
            c: self.c_of_sin(sin),
            sin_phi,
            cos_phi,
            sin_com_3: (phi + self.beta_0).sin(),
        }
    }

    /// The pose at θ on the branch θ ∈ (0, π) from cos θ alone, without a
    /// trigonometric call: sin θ = √((1 − cos θ)(1 + cos θ)) ≥ 0 there, and the
    /// finger angles by angle addition with the `fixed` angles. Agrees with
    /// [`Linkage::point`] to rounding (a few ulp).
    pub fn point_from_cos(&self, fixed: &FixedAngles<T>, theta: T, cos: T) -> LinkagePoint<T> {
        let one = T::one();
        let sin = ((one - cos) * (one + cos)).sqrt();
        LinkagePoint {
            theta,
            sin,
            cos,
            c: self.c_of_sin(sin),
            sin_phi: sin * fixed.cos_theta_0 - cos * fixed.sin_theta_0,
            cos_phi: cos * fixed.cos_theta_0 + sin * fixed.sin_theta_0,
            sin_com_3: sin * fixed.cos_com_3 - cos * fixed.sin_com_3,
        }
    }

    /// Slider displacement y(θ), A7.
    pub fn y_of_theta(&self, theta: T) -> T {
        self.R * theta.cos() + self.y_C - self.c(theta)
    }

    /// Closed-form inverse of A7 on the branch θ ∈ (0, π), cos α > 0:
    /// with w = y_C − y, cos θ = (L² − R² − w²)/(2 R w). `None` outside the linkage's reach.
    ///
    /// Squaring A6 and A7 removes α: R² + 2 R w cos θ + w² = L². The branch
    /// θ ∈ (0, π) is the right half (x_B = R sin θ > 0); on it A from A7 is
    /// w + R cos θ = (w² + L² − R²)/(2w) = L cos α > 0, so the slider stays below
    /// B as in the sketch. The reach is the open interval L − R < w < L + R
    /// (see [`Linkage::y_reach`]); its ends are the dead points θ = 0, π where
    /// ∂y/∂θ = 0 and θ is not observable from y.
    pub fn theta_of_y(&self, y: T) -> Option<T> {
        self.cos_theta_of_y(y).map(|ct| ct.acos())
    }

    /// cos θ of the inverse of A7 (see [`Linkage::theta_of_y`]), in [−1, 1].
    fn cos_theta_of_y(&self, y: T) -> Option<T> {
        let w = self.y_C - y;
        if !(w > self.L - self.R && w < self.L + self.R) {
            return None;
        }
        let two = c::<T>(2.0);
        let ct = ((self.L - self.R) * (self.L + self.R) - w * w) / (two * self.R * w);
        Some(ct.clamp(-T::one(), T::one()))
    }

    /// The pose at y (inverse of A7, same branch and reach as
    /// [`Linkage::theta_of_y`]): the closed form gives cos θ directly, so the
    /// only transcendental call is the acos for θ itself.
    pub fn point_of_y(&self, fixed: &FixedAngles<T>, y: T) -> Option<LinkagePoint<T>> {
        let ct = self.cos_theta_of_y(y)?;
        Some(self.point_from_cos(fixed, ct.acos(), ct))
    }

    /// The open interval of y that [`Linkage::theta_of_y`] accepts:
    /// (y_C − L − R, y_C − L + R), the dead points θ = π and θ = 0.
    pub fn y_reach(&self) -> (T, T) {
        (self.y_C - self.L - self.R, self.y_C - self.L + self.R)
    }

    /// θ interval (θ(y_max), θ(y_min)) covered by a stroke y_min ≤ y ≤ y_max
    /// (θ decreases as y grows); `None` if part of the stroke is out of reach.
    pub fn theta_range_for_stroke(&self, y_min: T, y_max: T) -> Option<(T, T)> {
        Some((self.theta_of_y(y_max)?, self.theta_of_y(y_min)?))
    }

    /// Angle α of link AB from A6: sin α = R sin θ / L.
    pub fn alpha_of_theta(&self, theta: T) -> T {
        (self.R * theta.sin()).atan2(self.c(theta))
    }

    /// ∂y/∂θ (A11): R² sin θ cos θ / c − R sin θ.
    ///
    /// Equal to −R sin θ (1 − R cos θ / c); since c > R |cos θ| when L > R, it is
    /// strictly negative on (0, π): the slider and θ never lose each other.
    pub fn dy_dtheta(&self, theta: T) -> T {
        self.point(theta).dy_dtheta(self)
    }

    /// ∂²y/∂θ² = R² cos 2θ / c + R⁴ sin² θ cos² θ / c³ − R cos θ (derivative of A11).
    pub fn d2y_dtheta2(&self, theta: T) -> T {
        self.point(theta).d2y_dtheta2(self)
    }

    /// Right fingertip position x_f(θ) = l sin(θ − θ0) + x_tip.
    ///
    /// The finger (link 5) is the coupler of the parallelogram C-D-F-E, so it
    /// translates with joint D = C + l (sin(θ − θ0), cos(θ − θ0)) (A5) and the tip
    /// keeps a fixed x offset from D.
    pub fn x_f_of_theta(&self, theta: T) -> T {
        self.l * (theta - self.theta_0).sin() + self.x_tip
    }

    /// ∂x/∂θ = l cos(θ − θ0).
    pub fn dx_dtheta(&self, theta: T) -> T {
        self.l * (theta - self.theta_0).cos()
    }

    /// ∂²x/∂θ² = −l sin(θ − θ0).
    pub fn d2x_dtheta2(&self, theta: T) -> T {
        -self.l * (theta - self.theta_0).sin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lk() -> Linkage<f64> {
        Linkage::default()
    }

    const STROKE: f64 = 0.010;

    #[test]
    fn rest_pose() {
        let k = lk();
        assert!(k.y_of_theta(core::f64::consts::FRAC_PI_2).abs() < 1e-17);
        assert!((k.x_f_of_theta(k.theta_0) - 0.040).abs() < 1e-17);
        let th = k.theta_of_y(0.0).unwrap();
        assert!((th - core::f64::consts::FRAC_PI_2).abs() < 1e-15, "{th}");
    }

    #[test]
    fn round_trip_y_theta_y_over_the_stroke() {
        let k = lk();
        for i in -1000..=1000 {
            let y = STROKE * i as f64 / 1000.0;
            let th = k.theta_of_y(y).expect("stroke inside reach");
            assert!(th > 0.0 && th < core::f64::consts::PI);
            assert!((k.y_of_theta(th) - y).abs() < 1e-15, "y={y}");
        }
    }

    #[test]
    fn round_trip_theta_y_theta_on_the_whole_branch() {
        let k = lk();
        for i in 1..180 {
            let th = i as f64 * core::f64::consts::PI / 180.0;
            let back = k.theta_of_y(k.y_of_theta(th)).unwrap();
            // Near the dead points ∂y/∂θ → 0 amplifies rounding; 1e-6 rad at 1°.
            assert!((back - th).abs() < 1e-6, "theta={th}: {back}");
            if (30..=150).contains(&i) {
                assert!((back - th).abs() < 1e-12, "theta={th}: {back}");
            }
        }
    }

    #[test]
    fn loop_closure_a6_a7_and_a10() {
        let k = lk();
        for i in 10..=170 {
            let th = i as f64 * core::f64::consts::PI / 180.0;
            let a = k.alpha_of_theta(th);
            assert!(a.cos() > 0.0);
            assert!((k.L * a.sin() - k.R * th.sin()).abs() < 1e-17, "A6");
            assert!(
                (k.y_of_theta(th) + k.L * a.cos() - k.y_C - k.R * th.cos()).abs() < 1e-17,
                "A7"
            );
            // A10: dα/dθ = R cos θ / c.
            let h = 1e-6;
            let fd = (k.alpha_of_theta(th + h) - k.alpha_of_theta(th - h)) / (2.0 * h);
            assert!((fd - k.R * th.cos() / k.c(th)).abs() < 1e-8, "A10");
            // |AB| = L from the coordinates themselves.
            let (bx, by) = (k.R * th.sin(), k.y_C + k.R * th.cos());
            let ay = k.y_of_theta(th);
            assert!(((bx * bx + (by - ay) * (by - ay)).sqrt() - k.L).abs() < 1e-16);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let k = lk();
        let h = 1e-5;
        for i in 20..=160 {
            let th = i as f64 * core::f64::consts::PI / 180.0;
            let fd1 = (k.y_of_theta(th + h) - k.y_of_theta(th - h)) / (2.0 * h);
            assert!((fd1 - k.dy_dtheta(th)).abs() < 1e-11, "dy at {th}");
            let fd2 = (k.dy_dtheta(th + h) - k.dy_dtheta(th - h)) / (2.0 * h);
            assert!((fd2 - k.d2y_dtheta2(th)).abs() < 1e-10, "d2y at {th}");
            let fx1 = (k.x_f_of_theta(th + h) - k.x_f_of_theta(th - h)) / (2.0 * h);
            assert!((fx1 - k.dx_dtheta(th)).abs() < 1e-11, "dx at {th}");
            let fx2 = (k.dx_dtheta(th + h) - k.dx_dtheta(th - h)) / (2.0 * h);
            assert!((fx2 - k.d2x_dtheta2(th)).abs() < 1e-10, "d2x at {th}");
        }
    }

    #[test]
    fn inflation_closes_the_fingers_and_the_stroke_is_regular() {
        let k = lk();
        let (th_lo, th_hi) = k.theta_range_for_stroke(-STROKE, STROKE).unwrap();
        assert!(
            (th_lo.to_degrees() - 45.4).abs() < 0.05 && (th_hi.to_degrees() - 115.0).abs() < 0.05
        );
        let mut last_x = f64::INFINITY;
        let (mut min_dy, mut min_dx) = (f64::INFINITY, f64::INFINITY);
        for i in -100..=100 {
            let y = STROKE * i as f64 / 100.0;
            let th = k.theta_of_y(y).unwrap();
            let x = k.x_f_of_theta(th);
            assert!(x < last_x, "x_f must decrease as y grows (y={y})");
            last_x = x;
            min_dy = min_dy.min(-k.dy_dtheta(th));
            min_dx = min_dx.min(k.dx_dtheta(th));
            assert!(k.dy_dtheta(th) < 0.0 && k.dx_dtheta(th) > 0.0);
        }
        // Far from singular: the smallest |∂y/∂θ| and ∂x/∂θ are at full
        // inflation (θ = 45.39°): R sin θ (1 − R cos θ / c) = 6.665 mm/rad and
        // l cos(θ − θ0) = 35.60 mm/rad (hand calculation).
        assert!((min_dy - 6.665e-3).abs() < 0.001e-3, "{min_dy}");
        assert!((min_dx - 35.60e-3).abs() < 0.01e-3, "{min_dx}");
        let x_closed = k.x_f_of_theta(th_lo);
        let x_open = k.x_f_of_theta(th_hi);
        assert!(x_closed > 0.0, "fingertips must not cross: {x_closed}");
        assert!(
            (x_closed - 0.00489).abs() < 0.00001 && (x_open - 0.06114).abs() < 0.00001,
            "{x_closed} {x_open}"
        );
    }

    #[test]
    fn out_of_reach_is_none() {
        let k = lk();
        let (lo, hi) = k.y_reach();
        assert!((hi - 0.012_360_68).abs() < 1e-8 && (lo + 0.027_639_32).abs() < 1e-8);
        assert!(k.theta_of_y(hi).is_none());
        assert!(k.theta_of_y(lo).is_none());
        assert!(k.theta_of_y(hi - 1e-9).is_some());
        assert!(k.theta_of_y(f64::NAN).is_none());
        assert!(k.theta_of_y(0.05).is_none());
        assert!(k.theta_range_for_stroke(-0.01, 0.016).is_none());
    }

    #[test]
    fn trig_free_pose_agrees_with_the_direct_one() {
        // sin θ = √((1 − cos θ)(1 + cos θ)) has an absolute error of about
        // ε cos θ / sin θ: 2.2e-15 at the estimator's closest approach to a
        // dead point (θ = 0.05 rad); the angle additions add a few ε.
        let k = lk();
        let fixed = k.fixed_angles();
        let margin = 0.05;
        for i in 0..=1000 {
            let th = margin + (core::f64::consts::PI - 2.0 * margin) * i as f64 / 1000.0;
            let a = k.point(th);
            let b = k.point_from_cos(&fixed, th, th.cos());
            for (name, x, y) in [
                ("sin", a.sin, b.sin),
                ("c", a.c / k.L, b.c / k.L),
                ("sin_phi", a.sin_phi, b.sin_phi),
                ("cos_phi", a.cos_phi, b.cos_phi),
                ("sin_com_3", a.sin_com_3, b.sin_com_3),
            ] {
                assert!((x - y).abs() < 1e-14, "{name} at θ = {th}: {x} vs {y}");
            }
            // The inverse of A7 lands on the same pose.
            let c = k.point_of_y(&fixed, k.y_of_theta(th)).unwrap();
            assert!((c.theta - th).abs() < 1e-9 && (c.sin_phi - a.sin_phi).abs() < 1e-9);
            assert!(
                (c.dy_dtheta(&k) - k.dy_dtheta(th)).abs() < 1e-11,
                "θ = {th}"
            );
        }
        assert!(k.point_of_y(&fixed, k.y_reach().1).is_none());
    }

    #[test]
    fn works_in_f32() {
        let k: Linkage<f32> = lk().cast();
        for i in -10..=10 {
            let y = i as f32 * 1e-3;
            let th = k.theta_of_y(y).unwrap();
            assert!((k.y_of_theta(th) - y).abs() < 1e-7, "{y}");
        }
    }
}
