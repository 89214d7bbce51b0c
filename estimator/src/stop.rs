//! The slider's end stops: knowing when the force on the linkage is the stop's,
//! not an object's.
//!
//! The momentum observer (Eq. 27–34) sees every external generalised force on
//! the linkage as τ_ext and reports it as the contact force F_e. At the ends
//! of the stroke the slider meets a hard stop; the stop's force then enters
//! τ_ext although no object is there, and the impact and the ringing that
//! follows (the fingers bounce on the stop for tens of milliseconds) look like
//! a hard, fast grasp. After a contact loss the fingers close onto the upper
//! stop, so without this module every loss is followed by false contacts.
//!
//! The rule: the slider is *at the stop* while ŷ is within `stop.band` of
//! `stop.y_min` or `stop.y_max`, and for `stop.hold` seconds after it last
//! was (the bounces leave the band briefly). While at the stop
//!
//! - during the impact and the bounces (until ŷ has stayed in the band for
//!   `stop.hold`) F_e is reported as 0 and the observer residual is held at
//!   0: an object that the fingers could grip would have stopped the slider
//!   before it reached the stop, and the impact's force is the stop's;
//! - once the slider rests on the stop the observer runs again from 0, and
//!   what it sees is the stop's force plus any external one. A stop pushes,
//!   never pulls: the upper stop only adds a force that opens the fingers
//!   (F_e > 0), the lower one only one that closes them. So the external
//!   force is at most the estimate at the upper stop and at least it at the
//!   lower one, and that bound, where it is beyond 0, is reported: a hand
//!   squeezing the fingers closed against the upper stop shows as F_e < 0
//!   (Fig. 17), a stop pressed by the actuator as 0;
//! - the residual restarts from 0 when the slider leaves the stop, so nothing
//!   of the stop's force is carried out of it;
//! - contact cannot be declared, and reaching the stop during a contact ends
//!   it: with the exhaust closed as a contact loss (the fingers closed through
//!   the place where the object was), with it open as a release
//!   ([`crate::detection`]).
//!
//! The band must exceed the worst error of ŷ near the stop (the Fig. 12
//! displacement error is 0.23 mm at most on the simulated gripper) and stay
//! clear of the y that grasps reach.
use crate::{c, Real};
use serde::{Deserialize, Serialize};
/// This stage's parameters: declared by their rows in [`crate::schema`], generated in
/// [`crate::params`].
pub use crate::params::StopParams;

/// Whether the slider is at a stop, with the hold-off after it left the band.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct StopMonitor<T> {
    /// At (or bouncing on) a stop.
    pub at_stop: bool,
    /// Time since ŷ was last within the band, s (while `at_stop`).
    pub since: T,
    /// How long ŷ has stayed within the band without a break, s.
    pub resting: T,
    /// The stop last reached is the upper one (`stop.y_max`).
    pub upper: bool,
}

impl<T: Real> StopMonitor<T> {
    /// The slider rests on the stop: in the band for `stop.hold` without a break.
    pub fn resting(&self, p: &StopParams<T>, dt: T) -> bool {
        self.at_stop && self.since == T::zero() && self.resting >= p.hold - dt * c::<T>(0.5)
    }

    /// What of the estimated external force `f` (N per finger, > 0 opening)
    /// is reported while at the stop (module doc): 0 during impact and
    /// bounces, the one-sided bound beyond 0 once resting, `f` off the stop.
    pub fn object_force(&self, f: T, resting: bool) -> T {
        if !self.at_stop {
            f
        } else if !resting {
            T::zero()
        } else if self.upper {
            f.min(T::zero())
        } else {
            f.max(T::zero())
        }
    }

    /// Feeds the sample's ŷ (m) after `dt` (s); returns whether the slider is at a stop.
    pub fn update(&mut self, y: T, dt: T, p: &StopParams<T>) -> bool {
        let in_band = y >= p.y_max - p.band || y <= p.y_min + p.band;
        if in_band {
            self.upper = y >= p.y_max - p.band;
            self.resting = if self.at_stop && self.since == T::zero() {
                self.resting + dt
            } else {
                T::zero()
            };
            self.at_stop = true;
            self.since = T::zero();
        } else if self.at_stop {
            self.resting = T::zero();
            self.since += dt;
            // Half a sample of slack absorbs the rounding of the running sum.
            if self.since >= p.hold - dt * c::<T>(0.5) {
                self.at_stop = false;
                self.since = T::zero();
            }
        }
        self.at_stop
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resting_on_a_stop_reports_only_the_one_sided_bound() {
        let p = StopParams::default();
        let dt = 1e-3;
        let mut m = StopMonitor::<f64>::default();
        // Impact on the upper stop: 0 whatever the estimate, until resting 50 ms.
        for k in 0..49 {
            m.update(9.8e-3, dt, &p);
            assert!(!m.resting(&p, dt), "sample {k}");
            assert_eq!(m.object_force(-2.0, m.resting(&p, dt)), 0.0);
        }
        m.update(9.8e-3, dt, &p);
        m.update(9.8e-3, dt, &p);
        assert!(m.resting(&p, dt));
        // The stop can only push the fingers open: a positive estimate is the
        // stop's, a negative one is an external force closing them.
        assert_eq!(m.object_force(5.0, true), 0.0);
        assert_eq!(m.object_force(-2.5, true), -2.5);
        // A bounce out of the band restarts the count.
        m.update(9.0e-3, dt, &p);
        assert!(m.at_stop && !m.resting(&p, dt));
        m.update(9.8e-3, dt, &p);
        assert!(!m.resting(&p, dt));
        // The lower stop only pushes them closed.
        let mut lo = StopMonitor::<f64>::default();
        for _ in 0..60 {
            lo.update(-14.8e-3, dt, &p);
        }
        assert!(lo.resting(&p, dt));
        assert_eq!(lo.object_force(-3.0, true), 0.0);
        assert_eq!(lo.object_force(1.5, true), 1.5);
        // Off the stop the estimate passes unchanged.
        assert_eq!(StopMonitor::<f64>::default().object_force(1.5, false), 1.5);
    }

    #[test]
    fn band_and_hold() {
        let p = StopParams::default();
        let mut m = StopMonitor::<f64>::default();
        let dt = 1e-3;
        assert!(!m.update(9.4e-3, dt, &p));
        assert!(!m.update(-14.4e-3, dt, &p));
        assert!(m.update(9.6e-3, dt, &p));
        // Bouncing out of the band: still at the stop for 50 ms, then free.
        let mut free_after = None;
        for k in 1..=100 {
            if !m.update(8.0e-3, dt, &p) {
                free_after = Some(k);
                break;
            }
        }
        assert_eq!(free_after, Some(50));
        // A bounce back into the band restarts the hold.
        assert!(m.update(-14.6e-3, dt, &p));
        for _ in 0..30 {
            m.update(0.0, dt, &p);
        }
        assert!(m.update(9.9e-3, dt, &p));
        for _ in 0..49 {
            assert!(m.update(0.0, dt, &p));
        }
        assert!(!m.update(0.0, dt, &p));
    }
}
