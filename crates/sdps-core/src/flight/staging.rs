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
//!
//! A parallel stage (strap-on boosters: its components in one pod set) drops
//! one body per pod. Pod p sits at roll angle phi_p with its axis at
//! (0, r cos phi_p, r sin phi_p); a vector of the pod's own axes is R_x(phi_p)
//! times itself in the stack's axes, so the pod's attitude is
//! q_p = q (x) q_x(phi_p), its rates R_x(phi_p)^T w and its CG
//! c_p = R_x(phi_p) c_own + the offset; the split above holds with the sum
//! over the pods (the stack's mass model composes the same copies).

use nalgebra::{UnitQuaternion, Vector3};

use super::{Flight, FlightSetup};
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

/// Where a dropped body sits in the stack: a pod of a parallel stage is
/// turned by `roll_rad` about the stack's axis and its axis is offset by
/// (y, z), m; an axial stage is [`Placement::ON_AXIS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub roll_rad: f64,
    pub offset_y_m: f64,
    pub offset_z_m: f64,
}

impl Placement {
    pub const ON_AXIS: Placement = Placement {
        roll_rad: 0.0,
        offset_y_m: 0.0,
        offset_z_m: 0.0,
    };

    /// A vector of the body's own axes in the stack's axes.
    pub fn to_stack(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = self.roll_rad.sin_cos();
        Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z)
    }

    /// A point of the body's own axes (its stations moved to the stack's) in the stack's axes.
    pub fn point_to_stack(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.to_stack(p) + Vector3::new(0.0, self.offset_y_m, self.offset_z_m)
    }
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
    /// The bodies each separation drops (one per pod of a parallel stage).
    pub copies: Vec<Vec<Placement>>,
    /// Each lower stage's name, the body its motors belong to.
    pub bodies: Vec<String>,
}

/// The rigid-body state of a part of the stack: `y` the stack's state, `cg`
/// the stack's CG and `cg_part` the part's (stack's body axes from the nose
/// tip, m), `dv_body_m_s` the part's velocity change along the body axes and
/// `placement` how the part's own axes lie in the stack's.
pub fn part_state(
    y: &[f64],
    cg: &Vector3<f64>,
    cg_part: &Vector3<f64>,
    dv_body_m_s: &Vector3<f64>,
    placement: &Placement,
) -> Vec<f64> {
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(y[6], y[7], y[8], y[9]));
    let inertial_from_body = q.to_rotation_matrix();
    let omega = Vector3::new(y[10], y[11], y[12]);
    let d = cg_part - cg;
    let r = Vector3::new(y[0], y[1], y[2]) + inertial_from_body * d;
    let v = Vector3::new(y[3], y[4], y[5]) + inertial_from_body * (omega.cross(&d) + dv_body_m_s);
    let mut out = y[..RIGID_BODY_STATES].to_vec();
    out[0..3].copy_from_slice(r.as_slice());
    out[3..6].copy_from_slice(v.as_slice());
    if placement.roll_rad != 0.0 {
        let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), placement.roll_rad);
        let qp = q * turn;
        out[6..10].copy_from_slice(&[qp.w, qp.i, qp.j, qp.k]);
        let w = turn.inverse_transform_vector(&omega);
        out[10..13].copy_from_slice(w.as_slice());
    }
    out
}

/// The states of the parts at a separation: the upper part and each body
/// dropped (one per pod of a parallel stage).
pub(crate) struct Split {
    pub upper: Vec<f64>,
    pub dropped: Vec<Vec<f64>>,
    pub upper_mass_kg: f64,
    pub dropped_mass_kg: f64,
    /// |m_stack - m_upper - sum m_dropped| / m_stack: the bodies' mass models
    /// against the stack's (0 to round-off when the stages are consistent).
    pub mass_mismatch: f64,
}

/// A dropped body's mass at the separation, in its own axes, and where it sits.
pub(crate) struct DroppedPart {
    pub mass: crate::dynamics::models::MassSample,
    pub placement: Placement,
}

/// Splits the stack at (t, y), `stack` its mass sample, `upper` the upper
/// part's, `dropped` each dropped body's (its stations from `dropped_origin_m`
/// in the stack's), `impulse_n_s` the separation impulse on each pair.
pub(crate) fn split(
    y: &[f64],
    stack: &crate::dynamics::models::MassSample,
    upper: &crate::dynamics::models::MassSample,
    dropped: &[DroppedPart],
    dropped_origin_m: f64,
    impulse_n_s: f64,
) -> Split {
    let x = Vector3::x();
    let n = dropped.len().max(1) as f64;
    let upper_state = part_state(
        y,
        &stack.cg_body_m,
        &upper.cg_body_m,
        &(x * (n * impulse_n_s / upper.mass_kg)),
        &Placement::ON_AXIS,
    );
    let mut states = Vec::with_capacity(dropped.len());
    let mut dropped_mass = 0.0;
    for part in dropped {
        let mut own = part.mass.cg_body_m;
        own.x -= dropped_origin_m;
        let cg = part.placement.point_to_stack(&own);
        let mut state = part_state(
            y,
            &stack.cg_body_m,
            &cg,
            &(-x * (impulse_n_s / part.mass.mass_kg)),
            &part.placement,
        );
        state.extend_from_slice(&y[RIGID_BODY_STATES..]);
        states.push(state);
        dropped_mass += part.mass.mass_kg;
    }
    Split {
        upper: upper_state,
        dropped: states,
        upper_mass_kg: upper.mass_kg,
        dropped_mass_kg: dropped_mass,
        mass_mismatch: ((stack.mass_kg - upper.mass_kg - dropped_mass) / stack.mass_kg).abs(),
    }
}

impl StagedSetup {
    /// Flies the stack and the upper stage to the end, then each dropped stage
    /// from its separation; the dropped stages are the flight's `bodies`.
    pub fn run(&self, record: bool) -> Flight {
        let (mut flight, separated) = super::runner::run_phases(self, record);
        for dropped in separated {
            let k = dropped.stage;
            let copies = self.copies[k].len();
            let copy = dropped.copy;
            let mut body = super::runner::run_from_state(&self.dropped[k], dropped, record);
            if copies > 1 {
                body.summary.name = format!("{}_{}", body.summary.name, copy + 1);
            }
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

    /// The names of the bodies the separations drop, in order: a stage's name,
    /// or `<stage>_1`, `<stage>_2`, ... for the pods of a parallel stage.
    pub fn body_names(&self) -> Vec<String> {
        body_names(&self.bodies, &self.copies)
    }
}

/// The dropped bodies' names of stages `stages`, each dropping `copies[k]` bodies.
pub fn body_names(stages: &[String], copies: &[Vec<Placement>]) -> Vec<String> {
    let mut out = Vec::new();
    for (name, c) in stages.iter().zip(copies) {
        if c.len() > 1 {
            out.extend((1..=c.len()).map(|i| format!("{name}_{i}")));
        } else {
            out.push(name.clone());
        }
    }
    out
}
