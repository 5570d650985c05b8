//! The runner's part of a staged flight (see [`crate::flight::staging`]): the
//! separation schedule, the split of the state at a separation and the switch
//! to the next phase's models, and the flights of the dropped stages.

use super::{Mode, Runner};
use crate::dynamics::models::{NoThrust, Propulsion};
use crate::flight::motor::Motor;
use crate::flight::staging::{self, SeparationRule, StagedSetup};
use crate::flight::{Flight, FlightSetup, FlightWarning};

/// A stage dropped at a separation, to be flown on from there.
pub(crate) struct Separated {
    pub stage: usize,
    pub time_s: f64,
    pub state: Vec<f64>,
    pub motor: Option<Motor>,
    pub burnt_out: bool,
}

/// Flies a staged flight's phases to the end; returns the flight of the upper
/// stage (from the pad) and the dropped stages to fly on.
pub(crate) fn run_phases(staged: &StagedSetup, record: bool) -> (Flight, Vec<Separated>) {
    let mut runner = Runner::new(&staged.phases[0], record);
    runner.staged = Some(staged);
    // The flight is the upper stage's, from the pad: it carries the case's name.
    if let Some(upper) = staged.phases.last() {
        runner.summary.name = upper.name.clone();
    }
    runner.arm_separation();
    runner.run_inner()
}

/// Flies a dropped stage from its separation: the setup's models from (t, y),
/// with the motor as it was then.
pub(crate) fn run_from_state(setup: &FlightSetup, dropped: Separated, record: bool) -> Flight {
    let mut runner = Runner::new(setup, record);
    runner.mode = Mode::Free;
    runner.motor = dropped.motor;
    runner.hybrid = runner.motor.as_ref().and_then(Motor::hybrid).cloned();
    runner.burnout_done = dropped.burnt_out || runner.motor.is_none();
    runner.runout_done = runner.burnout_done || runner.hybrid.is_none();
    runner.start_state = Some((dropped.time_s, dropped.state));
    runner.run_inner().0
}

impl<'a> Runner<'a> {
    /// The separation of the current phase, if it has one.
    pub(super) fn separation(&self) -> Option<&'a staging::Separation> {
        self.staged.and_then(|s| s.separations.get(self.phase_index))
    }

    /// Schedules the current phase's separation when its time is known now.
    pub(super) fn arm_separation(&mut self) {
        self.separation_due_s = match self.separation() {
            Some(sep) => match sep.rule {
                SeparationRule::AtTime(t) => Some(t + sep.delay_s),
                _ => None,
            },
            None => None,
        };
    }

    /// At a separation: the dropped stage is kept to fly on, the flight goes on
    /// with the next phase's models; returns the next phase's state.
    pub(super) fn separate(&mut self, t: f64, y: &[f64]) -> Vec<f64> {
        let staged = self.staged.expect("a separation needs a staged setup");
        let k = self.phase_index;
        let (next, dropped, sep) = (&staged.phases[k + 1], &staged.dropped[k], &staged.separations[k]);
        let e = self.evaluate(t, y, None);
        let mut next_motor = next.motor.clone();
        if let Some(m) = next_motor.as_mut() {
            m.after_separation(t, staged.ignite_after_separation[k]);
        }
        let propulsion = next_motor
            .as_ref()
            .map_or(&NoThrust as &dyn Propulsion, |m| m.as_propulsion());
        let mut next_states = vec![0.0; propulsion.state_count()];
        propulsion.initial_states(&mut next_states);
        let upper_sample = next_motor.as_ref().map(Motor::ignition_sample).unwrap_or_default();
        let parts = staging::split(
            t,
            y,
            &e.mass,
            next.mass.as_ref(),
            &next_states,
            &upper_sample,
            dropped.mass.as_ref(),
            &e.propulsion,
            staged.dropped_origin_m[k],
            sep.impulse_n_s,
        );
        if parts.mass_mismatch > 1e-6 {
            self.stage_warnings.push(FlightWarning {
                code: "stage_mass_mismatch".into(),
                message: format!(
                    "at the separation of {}: the stack weighs {:.4} kg, the parts {:.4} + {:.4} kg",
                    sep.stage, e.mass.mass_kg, parts.upper_mass_kg, parts.dropped_mass_kg
                ),
                time_s: Some(t),
            });
        }
        self.event(&format!("separation_{}", sep.stage), t, y);
        self.separated.push(Separated {
            stage: k,
            time_s: t,
            state: parts.dropped,
            motor: self.motor.clone(),
            burnt_out: self.burnout_done,
        });
        self.setup = next;
        self.phase_index = k + 1;
        self.motor = next_motor;
        self.hybrid = self.motor.as_ref().and_then(Motor::hybrid).cloned();
        self.burnout_done = self.motor.is_none();
        self.runout_done = self.hybrid.is_none();
        self.ignition_checked = false;
        self.deployed = vec![false; next.parachutes.len()];
        self.scheduled_deploy = vec![None; next.parachutes.len()];
        self.cds_m2 = 0.0;
        self.cys_m2 = 0.0;
        self.arm_separation();
        let mut state = parts.upper;
        state.extend(next_states);
        state
    }
}
