//! Staged flights: the stack flies as one rigid body until a separation, then
//! the state splits, the flight goes on with the upper part and the dropped
//! stage flies on alone from the same instant to its own landing point.
//!
//! The split (every body shares the stack's body frame, stations from the upper
//! stage's nose tip): with the stack's CG at c, the body's CG at c_k, the
//! attitude C (body to inertial) and the angular velocity w (body axes),
//!   r_k = r + C (c_k - c),   v_k = v + C (w x (c_k - c)),
//! and the attitude and rates are the stack's. Because m_u (c_u - c) +
//! m_d (c_d - c) = 0 for the two parts of the stack, the total momentum and the
//! angular momentum about the common CG are unchanged. A separation impulse J
//! along the body x axis adds +J/m_u to the upper part and -J/m_d to the dropped
//! one (equal and opposite: the momentum is still conserved).

use nalgebra::{UnitQuaternion, Vector3};

use super::{Flight, FlightSetup};
use crate::dynamics::models::MassModel;
use crate::dynamics::state::RIGID_BODY_STATES;

/// What ends a stack's phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeparationRule {
    /// The phase's motor burns out (plus the delay).
    AfterBurnout,
    /// At this time after the launch, s (plus the delay).
    AtTime(f64),
    /// Climbing through this height above the pad, m (plus the delay).
    AtAltitude(f64),
}

/// The separation of one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct Separation {
    pub stage: String,
    pub rule: SeparationRule,
    pub delay_s: f64,
    pub impulse_n_s: f64,
}

/// The setups of a staged flight: `phases[k]` flies until `separations[k]`
/// (the last phase, the upper stage, to the end), `dropped[k]` is the stage
/// separated then. `ignite_after_separation[k]`: phase k + 1's motor lights
/// this long after separation k (None: at its own time from the launch).
pub struct StagedSetup {
    pub phases: Vec<FlightSetup>,
    pub dropped: Vec<FlightSetup>,
    pub separations: Vec<Separation>,
    pub ignite_after_separation: Vec<Option<f64>>,
    /// Where each dropped stage's station 0 lies in the stack's stations, m
    /// (its models are measured from its own front face).
    pub dropped_origin_m: Vec<f64>,
}

/// The rigid-body state of a part of the stack: `y` the stack's state, `cg`
/// the stack's CG and `cg_part` the part's (body axes from the nose tip, m),
/// `dv_body_m_s` the part's velocity change along the body axes.
pub fn part_state(y: &[f64], cg: &Vector3<f64>, cg_part: &Vector3<f64>, dv_body_m_s: &Vector3<f64>) -> Vec<f64> {
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(y[6], y[7], y[8], y[9]));
    let inertial_from_body = q.to_rotation_matrix();
    let omega = Vector3::new(y[10], y[11], y[12]);
    let d = cg_part - cg;
    let r = Vector3::new(y[0], y[1], y[2]) + inertial_from_body * d;
    let v = Vector3::new(y[3], y[4], y[5]) + inertial_from_body * (omega.cross(&d) + dv_body_m_s);
    let mut out = y[..RIGID_BODY_STATES].to_vec();
    out[0..3].copy_from_slice(r.as_slice());
    out[3..6].copy_from_slice(v.as_slice());
    out
}

/// The states of the two parts at a separation, each with its mass: the stack
/// at (t, y) with `stack` its mass model, the upper part's mass model and
/// motor states (unlit), the dropped part's (with the stack's motor states).
pub(crate) struct Split {
    pub upper: Vec<f64>,
    pub dropped: Vec<f64>,
    pub upper_mass_kg: f64,
    pub dropped_mass_kg: f64,
    /// |m_stack - m_upper - m_dropped| / m_stack: the bodies' mass models
    /// against the stack's (0 to round-off when the stages are consistent).
    pub mass_mismatch: f64,
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn split(
    t: f64,
    y: &[f64],
    stack: &crate::dynamics::models::MassSample,
    upper_mass: &dyn MassModel,
    upper_motor_states: &[f64],
    upper_sample: &crate::dynamics::models::PropulsionSample,
    dropped_mass: &dyn MassModel,
    dropped_sample: &crate::dynamics::models::PropulsionSample,
    dropped_origin_m: f64,
    impulse_n_s: f64,
) -> Split {
    let mu = upper_mass.mass_at(t, upper_motor_states, upper_sample);
    let mut md = dropped_mass.mass_at(t, &y[RIGID_BODY_STATES..], dropped_sample);
    md.cg_body_m.x -= dropped_origin_m;
    let x = Vector3::x();
    let upper = part_state(y, &stack.cg_body_m, &mu.cg_body_m, &(x * (impulse_n_s / mu.mass_kg)));
    let mut dropped = part_state(y, &stack.cg_body_m, &md.cg_body_m, &(-x * (impulse_n_s / md.mass_kg)));
    dropped.extend_from_slice(&y[RIGID_BODY_STATES..]);
    Split {
        upper,
        dropped,
        upper_mass_kg: mu.mass_kg,
        dropped_mass_kg: md.mass_kg,
        mass_mismatch: ((stack.mass_kg - mu.mass_kg - md.mass_kg) / stack.mass_kg).abs(),
    }
}

impl StagedSetup {
    /// Flies the stack and the upper stage to the end, then each dropped stage
    /// from its separation; the dropped stages are the flight's `bodies`.
    pub fn run(&self, record: bool) -> Flight {
        let (mut flight, separated) = super::runner::run_phases(self, record);
        for dropped in separated {
            let k = dropped.stage;
            let mut body = super::runner::run_from_state(&self.dropped[k], dropped, record);
            // Its stations as the case gives them (from the upper stage's nose tip).
            for name in ["cg_station_m", "cp_station_m"] {
                let c = super::history::column(name);
                for station in body.history.column_at_mut(c) {
                    *station += self.dropped_origin_m[k];
                }
            }
            flight.bodies.push(body);
        }
        flight
    }
}
