//! The runner's part of a staged flight (see [`crate::flight::staging`]): the
//! separation schedule, the split of the state at a separation and the switch
//! to the next phase's models, and the flights of the dropped stages.

use super::{Mode, Runner};
use crate::dynamics::models::{NoThrust, Propulsion, PropulsionSample};
use crate::dynamics::state::RIGID_BODY_STATES;
use crate::env::atmosphere::P0_STANDARD_PA;
use crate::flight::motor::Motor;
use crate::flight::motor_set::UPPER_BODY;
use crate::flight::staging::{self, SeparationRule, StagedSetup};
use crate::flight::{Flight, FlightSetup, FlightWarning};

/// A stage dropped at a separation, to be flown on from there.
pub(crate) struct Separated {
    pub stage: usize,
    /// Which of the stage's bodies (a pod of a parallel stage), from 0.
    pub copy: usize,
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

    /// At a separation: the dropped stage (each pod of a parallel stage) is
    /// kept to fly on, the flight goes on with the next phase's models;
    /// returns the next phase's state. Every thrust-curve motor keeps its burn:
    /// a motor of a stage above lit while attached goes on burning in the next
    /// phase, the dropped stage's motors go with it.
    pub(super) fn separate(&mut self, t: f64, y: &[f64]) -> Vec<f64> {
        let staged = self.staged.expect("a separation needs a staged setup");
        let k = self.phase_index;
        let (next, dropped, sep) = (&staged.phases[k + 1], &staged.dropped[k], &staged.separations[k]);
        let here = staged.bodies[k].as_str();
        let next_body = staged.bodies.get(k + 1).map_or(UPPER_BODY, String::as_str);
        let e = self.evaluate(t, y, None);
        let mut next_motor = next.motor.clone();
        if let Some(m) = next_motor.as_mut() {
            m.after_separation(t, staged.ignite_after_separation[k]);
            if let Some(from) = &self.motor {
                m.take_burn_from(next_body, from, here, |id| id.clone());
            }
        }
        let propulsion = next_motor
            .as_ref()
            .map_or(&NoThrust as &dyn Propulsion, |m| m.as_propulsion());
        let mut next_states = vec![0.0; propulsion.state_count()];
        propulsion.initial_states(&mut next_states);
        let upper_sample = motor_sample_at(next_motor.as_ref(), t, &next_states);
        let upper_mass = next.mass.mass_at(t, &next_states, &upper_sample);
        // The dropped bodies: each with its own motors (a hybrid stage keeps the stack's).
        let placements = &staged.copies[k];
        let n = placements.len();
        let motor_states = &y[RIGID_BODY_STATES..];
        let mut parts = Vec::with_capacity(n);
        let mut motors = Vec::with_capacity(n);
        for (p, placement) in placements.iter().enumerate() {
            let motor = match &self.motor {
                Some(Motor::Hybrid(_)) | None => self.motor.clone(),
                Some(from) => dropped.motor.clone().map(|mut m| {
                    m.take_burn_from(here, from, here, |(b, g, c)| (b.clone(), g.clone(), c * n + p));
                    m
                }),
            };
            let sample = match &self.motor {
                Some(Motor::Hybrid(_)) => e.propulsion,
                _ => motor_sample_at(motor.as_ref(), t, motor_states),
            };
            parts.push(staging::DroppedPart {
                mass: dropped.mass.mass_at(t, motor_states, &sample),
                placement: *placement,
            });
            motors.push(motor);
        }
        let split = staging::split(
            y,
            &e.mass,
            &upper_mass,
            &parts,
            staged.dropped_origin_m[k],
            sep.impulse_n_s,
        );
        if split.mass_mismatch > 1e-6 {
            self.stage_warnings.push(FlightWarning {
                code: "stage_mass_mismatch".into(),
                message: format!(
                    "at the separation of {}: the stack weighs {:.4} kg, the parts {:.4} + {:.4} kg",
                    sep.stage, e.mass.mass_kg, split.upper_mass_kg, split.dropped_mass_kg
                ),
                time_s: Some(t),
            });
        }
        self.event(&format!("separation_{}", sep.stage), t, y);
        for (copy, (state, motor)) in split.dropped.into_iter().zip(motors).enumerate() {
            let burnt_out = match &motor {
                Some(Motor::Hybrid(_)) => self.burnout_done,
                Some(m) => m.scheduled_burnout_time_s().is_some_and(|tb| tb <= t + 1e-12),
                None => true,
            };
            self.separated.push(Separated {
                stage: k,
                copy,
                time_s: t,
                state,
                motor,
                burnt_out,
            });
        }
        self.setup = next;
        self.phase_index = k + 1;
        self.motor = next_motor;
        self.hybrid = self.motor.as_ref().and_then(Motor::hybrid).cloned();
        // A motor carried lit may have burnt out before the separation.
        self.burnout_done = match &self.motor {
            None => true,
            Some(Motor::Hybrid(_)) => false,
            Some(m) => m.scheduled_burnout_time_s().is_some_and(|tb| tb < t - 1e-12),
        };
        self.runout_done = self.hybrid.is_none();
        self.ignition_checked = false;
        self.deployed = vec![false; next.parachutes.len()];
        self.scheduled_deploy = vec![None; next.parachutes.len()];
        self.cds_m2 = 0.0;
        self.cys_m2 = 0.0;
        self.arm_separation();
        let mut state = split.upper;
        state.extend(next_states);
        state
    }

    /// Whether the phase flies motors of the stages above (lit while attached):
    /// its separation at burnout then waits on its own motors only.
    pub(super) fn carries_motors(&self) -> bool {
        matches!(&self.motor, Some(Motor::Set(s)) if s.motors.iter().any(|m| m.origin.is_some()))
    }

    /// A phase carrying the motors above: at the burnout of its own motors its
    /// separation at burnout is due (the set's own burnout is not the stage's).
    pub(super) fn arm_separation_at_own_burnout(&mut self, t: f64) {
        let Some(sep) = self.separation().filter(|s| s.rule == SeparationRule::AfterBurnout) else {
            return;
        };
        if self.separation_due_s.is_some() || self.pending_split || !self.carries_motors() {
            return;
        }
        let Some(Motor::Set(set)) = &self.motor else {
            return;
        };
        if let Some(tb) = set.own_last_burnout_s().filter(|tb| t >= tb - 1e-12) {
            self.separation_due_s = Some(tb + sep.delay_s);
            self.pending_split |= sep.delay_s <= 0.0;
        }
    }
}

/// A motor's sample at `t_s` (thrust-curve motors are functions of time; a
/// hybrid here has not lit yet and reports its loaded propellant).
fn motor_sample_at(motor: Option<&Motor>, t_s: f64, states: &[f64]) -> PropulsionSample {
    match motor {
        None => PropulsionSample::default(),
        Some(m @ Motor::Hybrid(_)) => m.ignition_sample(),
        Some(m) => {
            let mut d = vec![0.0; states.len()];
            m.as_propulsion().evaluate(t_s, states, P0_STANDARD_PA, &mut d)
        }
    }
}
