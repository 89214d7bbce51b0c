//! The life of an instance that reads the same in both standards, written
//! once over the live values both instances keep ([`Snapshot`]): the
//! experiment, a reset, one communication step, a model call with its log,
//! and a batch of set values applied with the model's consent. What the
//! standards name differently (the state a step refusal leads to, the
//! function names) is passed in; the state-table check stays with each
//! instance, before these are called.
use crate::clock::SimTime;
use crate::fmu_state::Snapshot;
use crate::logging::LogSink;
use crate::status::{Fmi2Error, Fmi2Res, Fmi2Result};
use crate::{InstantiateContext, Log, Model};

/// Relative tolerance when comparing `currentCommunicationPoint` with the
/// instance time: far above the rounding of an importer that sums its steps
/// naively, far below any step size anyone uses.
pub const TIME_REL_TOL: f64 = 1e-10;

/// Warning if the model warned through `log`, else OK.
fn outcome(log: &Log) -> Fmi2Res {
    if log.warned() {
        Fmi2Res::Warning
    } else {
        Fmi2Res::Ok
    }
}

impl<M: Model, S: Copy> Snapshot<M, S> {
    /// Runs `f` on the model with a log over `sink`; the result carries a
    /// Warning if the model logged one (FMI 2.0.4 §2.1.3, FMI 3.0 §2.2.3).
    #[inline]
    pub fn logged<T>(
        &mut self,
        sink: &dyn LogSink,
        f: impl FnOnce(&mut M, &Log) -> Fmi2Result<T>,
    ) -> Fmi2Result<(T, Fmi2Res)> {
        let log = Log::with_sink(sink);
        let t = f(&mut self.model, &log)?;
        Ok((t, outcome(&log)))
    }

    /// The experiment (`fmi2SetupExperiment`, `fmi3EnterInitializationMode`):
    /// a finite start time and a stop time not before it; the time starts
    /// there. The tolerance is not used: the models run at a fixed period.
    pub fn set_experiment(&mut self, start: f64, stop: Option<f64>) -> Fmi2Result<()> {
        if !start.is_finite() {
            return Err(Fmi2Error::error(format!(
                "startTime = {start} s is not a finite number"
            )));
        }
        if let Some(stop) = stop {
            if !(stop >= start) {
                return Err(Fmi2Error::error(format!(
                    "stopTime = {stop} s is before startTime = {start} s"
                )));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        self.time = SimTime::new(start);
        Ok(())
    }

    /// `Reset`: the start values again (the model is instantiated anew, so
    /// its resources are read again), time 0, no experiment, state `instantiated`.
    pub fn reset(&mut self, ctx: &InstantiateContext, instantiated: S) -> Fmi2Result<()> {
        self.model = M::instantiate(ctx).map_err(Fmi2Error::Error)?;
        self.time = SimTime::new(0.0);
        self.start_time = 0.0;
        self.stop_time = None;
        self.state = instantiated;
        Ok(())
    }

    /// One communication step from `tc` of length `h` (`fmi2DoStep`,
    /// `fmi3DoStep`): `h` positive and finite, `tc` the instance's time
    /// (within [`TIME_REL_TOL`]), the end not past the stop time. The time
    /// advances only if the model's step succeeds; a step the model refuses
    /// (Discard) leaves the time and enters `discarded`.
    #[inline]
    pub fn step(&mut self, tc: f64, h: f64, sink: &dyn LogSink, discarded: S) -> Fmi2Result {
        // Two comparisons (NaN fails both): `is_finite` here cost 13 more
        // instructions per step under callgrind.
        if !(h > 0.0 && h < f64::INFINITY) {
            return Err(Fmi2Error::error(format!(
                "communicationStepSize = {h} s must be a positive finite number"
            )));
        }
        let t = self.time.get();
        let tol = TIME_REL_TOL * t.abs().max(h);
        if !((tc - t).abs() <= tol) {
            return Err(Fmi2Error::error(format!(
                "currentCommunicationPoint = {tc} s does not match the FMU's time {t} s (difference {} s)",
                tc - t
            )));
        }
        let mut end = self.time;
        end.add(h);
        if let Some(stop) = self.stop_time {
            if end.get() > stop + TIME_REL_TOL * stop.abs().max(h) {
                return Err(Fmi2Error::error(format!(
                    "a step of {h} s from {t} s would end at {} s, past stopTime = {stop} s",
                    end.get()
                )));
            }
        }
        let t_end = end.get();
        match self.logged(sink, |m, log| m.do_step(t_end, h, log)) {
            Ok(((), res)) => {
                self.time = end;
                Ok(res)
            }
            Err(e @ Fmi2Error::Discard(_)) => {
                self.state = discarded;
                Err(e)
            }
            Err(e) => Err(e),
        }
    }

    /// Writes a batch of values that have all been checked: with `apply` on
    /// the model, or, when tunable parameters change while stepping
    /// (`through_copy`), on a copy that the model validates
    /// (`Model::parameters_changed`) before it replaces the model, so a
    /// refused change leaves the model as it was.
    pub fn apply_checked(
        &mut self,
        through_copy: bool,
        sink: &dyn LogSink,
        apply: impl Fn(&mut M) -> Fmi2Result<()>,
    ) -> Fmi2Result {
        if through_copy {
            let mut copy = self.model.clone();
            apply(&mut copy)?;
            let log = Log::with_sink(sink);
            copy.parameters_changed(&log)?;
            let res = outcome(&log);
            self.model = copy;
            Ok(res)
        } else {
            apply(&mut self.model)?;
            Ok(Fmi2Res::Ok)
        }
    }
}
