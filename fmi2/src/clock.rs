//! Time keeping that does not drift.
//!
//! - [`SimTime`]: the instance's communication time as a compensated sum
//!   (Knuth's two-sum), so 10 000 steps of 0.3 ms carry the rounding error
//!   of each addition instead of letting it pile up.
//! - [`TickClock`]: a model that runs at a fixed internal period `dt`
//!   derives the number of periods due from the absolute time, never from a
//!   running remainder, so the fraction of a period left after a
//!   communication step is carried exactly.
use serde::{Deserialize, Serialize};

/// A time as `hi + lo`, with `lo` the rounding error of the sum in `hi`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SimTime {
    hi: f64,
    lo: f64,
}

impl SimTime {
    /// A time of exactly `t`.
    pub fn new(t: f64) -> Self {
        SimTime { hi: t, lo: 0.0 }
    }
    /// The best `f64` for the time.
    pub fn get(&self) -> f64 {
        self.hi + self.lo
    }
    /// Adds `h` (two-sum: the exact error of `hi + h` goes into `lo`).
    pub fn add(&mut self, h: f64) {
        let s = self.hi + h;
        let bp = s - self.hi;
        let err = (self.hi - (s - bp)) + (h - bp);
        self.hi = s;
        self.lo += err;
        // Renormalise so that `lo` stays below one ulp of `hi`.
        let s2 = self.hi + self.lo;
        self.lo -= s2 - self.hi;
        self.hi = s2;
    }
}

/// Whole internal periods of length `dt` elapsed since `t0`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TickClock {
    /// Start time, s.
    pub t0: f64,
    /// Internal period, s (> 0).
    pub dt: f64,
    /// Periods done so far.
    pub ticks: u64,
    /// 1/dt, rounded: [`TickClock::due`]'s quotient without a division
    /// where the product cannot change the count.
    pub inv_dt: f64,
}

/// Fraction of a period by which a time may fall short of a tick and still
/// count as reaching it: absorbs the rounding of `(t - t0)/dt` only.
const TICK_SLACK: f64 = 1e-9;

/// Above this every `f64` is an integer: more periods than any step may run.
const TWO_POW_52: f64 = 4_503_599_627_370_496.0;

/// 2^-49: twice the bound on how far the product form of the elapsed
/// periods may lie from the quotient, relative ([`TickClock::due`]).
const MARGIN_REL: f64 = 1.0 / 562_949_953_421_312.0;

impl TickClock {
    /// A clock at `t0` with period `dt`; `Err` if `dt` is not a positive finite number.
    pub fn new(t0: f64, dt: f64) -> Result<Self, String> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(format!(
                "internal period dt = {dt} s must be a positive finite number"
            ));
        }
        Ok(TickClock { t0, dt, ticks: 0, inv_dt: 1.0 / dt })
    }

    /// Number of periods that are due when time reaches `t_end` (0 if none).
    /// The count is `floor((t_end - t0)/dt)`, taken from the absolute time.
    ///
    /// The quotient is first formed as a product with `inv_dt`: a division
    /// costs a fifth of the FMI layer's time per call (13 ns of some 70,
    /// docs/architecture.md). The product and the quotient differ by at
    /// most 3 rounding errors of 2^-53 relative (the inverse, the product
    /// and the quotient itself), and the sums with the slack by one more
    /// each, so the two values of `x` lie within 2^-50·x of each other. A
    /// product farther than 2^-49·x from an integer therefore has the
    /// quotient's floor; any other falls back to the division. At 1 ms,
    /// a step that ends on a tick (x one slack of 1e-9 above an integer)
    /// takes the fast path for the first 560 000 periods (9 minutes) and
    /// the division after.
    #[inline]
    pub fn due(&self, t_end: f64) -> u64 {
        let x = (t_end - self.t0) * self.inv_dt + TICK_SLACK;
        if x >= 0.0 && x < TWO_POW_52 {
            let n = x as i64;
            // Exact: x and n lie within one of each other below 2^52.
            let frac = x - n as f64;
            let margin = x * MARGIN_REL;
            if frac > margin && frac < 1.0 - margin {
                return (n as u64).saturating_sub(self.ticks);
            }
        }
        self.due_divided(t_end)
    }

    /// [`TickClock::due`] by the division itself.
    #[inline(never)]
    fn due_divided(&self, t_end: f64) -> u64 {
        let x = (t_end - self.t0) / self.dt + TICK_SLACK;
        // For 0 <= x < 2^52 truncation is the floor and a signed conversion is
        // one instruction; `floor` (a libm call without SSE4.1) and `as u64`
        // (a dozen instructions) were a fifth of the cost of an fmi2DoStep.
        // NaN fails both comparisons and gives 0.
        let n = if x >= 0.0 && x < TWO_POW_52 {
            x as i64 as u64
        } else if x >= TWO_POW_52 {
            u64::MAX
        } else {
            0
        };
        n.saturating_sub(self.ticks)
    }

    /// Time of the last period done.
    pub fn last_tick_time(&self) -> f64 {
        self.t0 + self.ticks as f64 * self.dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compensated_sum_beats_naive() {
        let (mut t, mut naive) = (SimTime::new(0.0), 0.0f64);
        for _ in 0..10_000 {
            t.add(0.3e-3);
            naive += 0.3e-3;
        }
        // Exact sum of 10 000 copies of the double nearest 0.3e-3 differs from 3
        // by 2.6e-16; the naive sum is off by far more.
        assert!((t.get() - 3.0).abs() <= 4.5e-16, "{}", t.get() - 3.0);
        assert!((naive - 3.0).abs() > 1e-14, "naive drift {}", naive - 3.0);
    }

    /// The conversion without `floor` against the plain formula it replaces.
    #[test]
    fn due_is_the_floor_of_the_elapsed_periods() {
        let reference = |c: &TickClock, t: f64| {
            let n = ((t - c.t0) / c.dt + TICK_SLACK).floor();
            if n.is_nan() || n <= c.ticks as f64 {
                0
            } else {
                (n as u64).saturating_sub(c.ticks)
            }
        };
        for (t0, dt) in [(0.0, 1e-3), (-2.5, 1e-3), (10.0, 0.3e-3), (1e6, 1e-4)] {
            for ticks in [0u64, 1, 7, 12_345] {
                let c = TickClock { ticks, ..TickClock::new(t0, dt).unwrap() };
                for k in -3i64..20_000 {
                    // Exactly on, just before and just after tick k.
                    let on = t0 + k as f64 * dt;
                    for t in [on, on - 1e-3 * dt, on + 1e-3 * dt, on - 1e-12 * dt] {
                        assert_eq!(
                            c.due(t),
                            reference(&c, t),
                            "t0 {t0} dt {dt} ticks {ticks} t {t}"
                        );
                    }
                }
            }
        }
        let c = TickClock::new(0.0, 1e-3).unwrap();
        assert_eq!(c.due(f64::NAN), 0);
        assert_eq!(c.due(-1.0), 0);
        assert_eq!(c.due(f64::NEG_INFINITY), 0);
        assert_eq!(c.due(f64::INFINITY), u64::MAX);
        assert_eq!(c.due(1e300), u64::MAX);
    }

    /// The product form against the division where they could part: times
    /// within a few ulps of a tick, ticks far from t0 (the fallback), and
    /// periods that are not a power of ten; a small LCG picks them.
    #[test]
    fn due_by_product_agrees_with_the_division_near_every_tick() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut fast, mut slow) = (0u32, 0u32);
        for _ in 0..200_000 {
            let dt = 10f64.powf(-5.0 + 4.0 * next());
            let t0 = if next() < 0.5 { 0.0 } else { (next() - 0.5) * 1e3 };
            let k = (10f64.powf(7.0 * next())) as i64;
            let on = t0 + k as f64 * dt;
            let ulps = (next() * 16.0) as i64 - 8;
            let t = f64::from_bits((on.to_bits() as i64 + if on >= 0.0 { ulps } else { -ulps }) as u64);
            let c = TickClock::new(t0, dt).unwrap();
            assert_eq!(c.due(t), c.due_divided(t), "t0 {t0:e} dt {dt:e} k {k} t {t:e}");
            let x = (t - t0) * c.inv_dt + TICK_SLACK;
            let frac = x - x.trunc();
            if frac > x * MARGIN_REL && frac < 1.0 - x * MARGIN_REL {
                fast += 1;
            } else {
                slow += 1;
            }
        }
        // Both paths were exercised.
        assert!(fast > 10_000 && slow > 10_000, "fast {fast}, slow {slow}");
    }

    #[test]
    fn ticks_from_absolute_time() {
        let mut c = TickClock::new(0.0, 1e-3).unwrap();
        let mut t = SimTime::new(0.0);
        let mut pattern = Vec::new();
        for _ in 0..10_000 {
            t.add(0.3e-3);
            let n = c.due(t.get());
            c.ticks += n;
            pattern.push(n);
        }
        assert_eq!(c.ticks, 3000);
        // 0.3, 0.6, 0.9 ms: none; 1.2 ms: the first tick.
        assert_eq!(&pattern[..4], &[0, 0, 0, 1]);
        assert!(TickClock::new(0.0, 0.0).is_err());
        assert!(TickClock::new(0.0, f64::NAN).is_err());
    }
}
