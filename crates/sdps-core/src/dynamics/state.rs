//! The rigid-body state that the integrator advances.
//!
//! Layout of the flat vector (`to_vector` / `from_vector`):
//!
//! | index  | quantity                                                     | unit  |
//! |--------|--------------------------------------------------------------|-------|
//! | 0..3   | position of the centre of mass, inertial frame               | m     |
//! | 3..6   | velocity of the centre of mass, inertial frame               | m/s   |
//! | 6..10  | quaternion body -> inertial, Hamilton, scalar first (w,x,y,z)| -     |
//! | 10..13 | angular rate of the body w.r.t. the inertial frame, body axes (p, q, r) | rad/s |
//! | 13..   | extra states integrated by the models (motor, ...)          | -     |
//!
//! "Inertial" is ECI for a round Earth and the pad's fixed NED frame for a
//! flat Earth (see [`super::earth_frame`]).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Number of rigid-body states before the extra (model) states.
pub const RIGID_BODY_STATES: usize = 13;

/// Index of the first velocity component in the state vector (the position is 0..3).
pub const IDX_VELOCITY: usize = 3;
/// Index of the first quaternion component in the state vector.
pub const IDX_QUATERNION: usize = 6;
/// Index of the first angular-rate component in the state vector.
pub const IDX_RATES: usize = 10;

/// The named rigid-body state.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBodyState {
    pub position_inertial_m: Vector3<f64>,
    pub velocity_inertial_m_s: Vector3<f64>,
    /// Rotation taking body-frame components to inertial-frame components.
    pub q_body_to_inertial: UnitQuaternion<f64>,
    /// Body angular rate w.r.t. the inertial frame, body axes, rad/s.
    pub omega_body_rad_s: Vector3<f64>,
    /// Extra states of the models (for example a motor's tank and grain states).
    pub extra: Vec<f64>,
}

impl RigidBodyState {
    /// Length of the flat vector.
    pub fn len(&self) -> usize {
        RIGID_BODY_STATES + self.extra.len()
    }

    /// Always false: a state has at least the 13 rigid-body components.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Writes the state into a flat vector of length `self.len()`.
    pub fn to_vector(&self, y: &mut [f64]) {
        debug_assert_eq!(y.len(), self.len());
        y[0..3].copy_from_slice(self.position_inertial_m.as_slice());
        y[3..6].copy_from_slice(self.velocity_inertial_m_s.as_slice());
        let q = self.q_body_to_inertial.quaternion();
        y[6] = q.w;
        y[7] = q.i;
        y[8] = q.j;
        y[9] = q.k;
        y[10..13].copy_from_slice(self.omega_body_rad_s.as_slice());
        y[13..].copy_from_slice(&self.extra);
    }

    /// Allocates and returns the flat vector.
    pub fn to_vec(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.len()];
        self.to_vector(&mut y);
        y
    }

    /// Reads a flat vector; the quaternion is normalised.
    pub fn from_vector(y: &[f64]) -> Self {
        RigidBodyState {
            position_inertial_m: position(y),
            velocity_inertial_m_s: velocity(y),
            q_body_to_inertial: attitude(y),
            omega_body_rad_s: rates(y),
            extra: y[RIGID_BODY_STATES..].to_vec(),
        }
    }
}

/// Position from a flat state vector (no allocation).
#[inline]
pub fn position(y: &[f64]) -> Vector3<f64> {
    Vector3::new(y[0], y[1], y[2])
}

/// Velocity from a flat state vector.
#[inline]
pub fn velocity(y: &[f64]) -> Vector3<f64> {
    Vector3::new(y[3], y[4], y[5])
}

/// The raw (not normalised) quaternion of a flat state vector.
#[inline]
pub fn raw_quaternion(y: &[f64]) -> Quaternion<f64> {
    Quaternion::new(y[6], y[7], y[8], y[9])
}

/// The normalised attitude quaternion body -> inertial of a flat state vector.
#[inline]
pub fn attitude(y: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(raw_quaternion(y))
}

/// Body rates w.r.t. the inertial frame from a flat state vector.
#[inline]
pub fn rates(y: &[f64]) -> Vector3<f64> {
    Vector3::new(y[10], y[11], y[12])
}
