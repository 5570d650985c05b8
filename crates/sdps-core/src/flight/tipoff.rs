//! The tip-off: the phase between the forward rail guide leaving the rail and
//! the aft one leaving it (docs/models/launch-rail.md).
//!
//! The aft guide G, a point of the structure on the body axis at `guide_body_m`,
//! runs along the rail's line (through its position when the forward guide
//! left, direction u, both fixed to the rotating Earth); the body is otherwise
//! free: it slides along the rail and turns about G in pitch, yaw and roll
//! under gravity, thrust and aerodynamics. The guide is frictionless, so the
//! rail acts on the body only by a force F at G perpendicular to u,
//! F = lambda_1 n_1 + lambda_2 n_2 (n_1, n_2 Earth-fixed unit vectors across the
//! rail). With d the vector from the CG to G (body axes), m the mass and I the
//! inertia tensor about the CG:
//!
//!   m a = m a_free + F,    I w_dot = I w_dot_free + d x F
//!
//! (a_free, w_dot_free: the free 6-DOF accelerations of [`SixDof`]). d changes
//! as the burning propellant moves the CG through the structure (d' = -cg',
//! from central differences of the mass model, [`TipOffSystem::cg_motion_body`]),
//! so the guide's inertial velocity and acceleration are
//!
//!   v_G = v + C (w x d + d'),
//!   a_G = a + C (w_dot x d + w x (w x d) + 2 w x d' + d''),
//!
//! and its acceleration relative to the Earth a_G,rel = a_G - 2 W x v_G,rel -
//! W x (W x r_G) (W the Earth's rotation). Keeping the guide on its line while it
//! starts on it at rest across it asks n_j . a_G,rel = 0 (j = 1, 2), which is
//! linear in lambda:
//!
//!   sum_k A_jk lambda_k = -b_j,
//!   A_jk = n_j . n_k / m + (d x n_j)^T I^-1 (d x n_k),   b_j = n_j . a_G,rel,free
//!
//! (n_j in body axes on the right). A is the inverse effective mass of the
//! guide across the rail: symmetric and positive definite, so the 2 x 2 system
//! always has its one solution. This is the standard Lagrange-multiplier form
//! of a rigid body with a point held on a line (the constraint force from the
//! acceleration-level constraint, as in Shabana, Dynamics of Multibody
//! Systems).

use crate::dynamics::earth_frame::EarthFrame;
use crate::dynamics::eom::{Evaluation, SixDof};
use crate::dynamics::state::{self, IDX_RATES, RIGID_BODY_STATES};

/// Time step of the central differences of the CG's motion through the
/// structure, s: the CG moves smoothly over a burn of seconds, so the
/// truncation error (h^2 / 6 times the third derivative) is ~1e-9 of the
/// motion, and the round-off of differencing stations of ~1 m stays at
/// 1e-16 / h^2 ~ 1e-8 m/s^2 in d''.
const CG_RATE_STEP_S: f64 = 1e-4;

/// Most motor states the tip-off handles (as [`SixDof`]).
const MAX_MOTOR_STATES: usize = 32;
use crate::env::earth;
use crate::error::SdpsResult;
use crate::integrate::OdeSystem;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The tip-off constraint around the 6-DOF model.
pub struct TipOffSystem<'a> {
    pub six: SixDof<'a>,
    /// Rail direction u (toward the vehicle's nose), Earth-fixed axes (ECEF, or
    /// the flat Earth's NED).
    pub direction_ecef: Vector3<f64>,
    /// The aft guide's position when the forward guide left the rail: a point
    /// of the line it runs along, Earth-fixed, m.
    pub guide_origin_ecef_m: Vector3<f64>,
    /// The aft guide in body axes from the nose tip, m (on the axis: (-station, 0, 0)).
    pub guide_body_m: Vector3<f64>,
}

/// Rotation Earth-fixed -> inertial at time t and the Earth's rotation vector
/// (identity and zero for the flat, non-rotating Earth).
pub fn earth_axes(earth_frame: &EarthFrame, t: f64) -> (Matrix3<f64>, Vector3<f64>) {
    match *earth_frame {
        EarthFrame::Round { omega_rad_s, .. } => (
            earth::eci_to_ecef(t, omega_rad_s).transpose(),
            earth::earth_rotation_vector(omega_rad_s),
        ),
        EarthFrame::Flat { .. } => (Matrix3::identity(), Vector3::zeros()),
    }
}

/// Rotation body -> inertial of the state y.
fn inertial_from_body(y: &[f64]) -> Matrix3<f64> {
    let q = state::raw_quaternion(y);
    UnitQuaternion::new_unchecked(q / q.norm())
        .to_rotation_matrix()
        .into_inner()
}

/// The body's angular rate relative to the Earth, body axes, rad/s.
pub fn rates_relative_to_earth(earth_frame: &EarthFrame, t: f64, y: &[f64]) -> Vector3<f64> {
    let (inertial_from_ecef, w) = earth_axes(earth_frame, t);
    state::rates(y) - inertial_from_body(y).transpose() * (inertial_from_ecef * w)
}

/// The body's x axis (toward the nose) in Earth-fixed axes.
pub fn body_axis_ecef(earth_frame: &EarthFrame, t: f64, y: &[f64]) -> Vector3<f64> {
    let (inertial_from_ecef, _) = earth_axes(earth_frame, t);
    inertial_from_ecef.transpose() * inertial_from_body(y) * Vector3::x()
}

/// Two Earth-fixed unit vectors across the rail direction u, orthogonal to it
/// and to each other.
pub fn across_rail(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    // The coordinate axis least aligned with u keeps the cross product well conditioned.
    let a = u.abs();
    let helper = if a.x <= a.y && a.x <= a.z {
        Vector3::x()
    } else if a.y <= a.z {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let n1 = u.cross(&helper).normalize();
    (n1, u.cross(&n1).normalize())
}

/// What the tip-off keeps from its start (the forward guide leaving the rail).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TipOffStart {
    /// The aft guide's position then, Earth-fixed, m: a point of its line.
    pub guide_origin_ecef_m: Vector3<f64>,
    /// The aft guide in body axes from the nose tip (on the axis), m.
    pub guide_body_m: Vector3<f64>,
    /// The body axis then, Earth-fixed.
    pub axis_ecef: Vector3<f64>,
}

impl TipOffStart {
    /// The start at (t, y) for the aft guide at `aft_station_m` and the rail
    /// direction u (Earth-fixed).
    pub fn at(six: &SixDof<'_>, direction_ecef: Vector3<f64>, aft_station_m: f64, t: f64, y: &[f64]) -> Self {
        let guide_body_m = Vector3::new(-aft_station_m, 0.0, 0.0);
        let e = six.evaluate(t, y, None);
        let tip = TipOffSystem {
            six: SixDof { ..*six },
            direction_ecef,
            guide_origin_ecef_m: Vector3::zeros(),
            guide_body_m,
        };
        TipOffStart {
            guide_origin_ecef_m: tip.guide_state(t, y, &e.mass.cg_body_m, &Vector3::zeros()).0,
            guide_body_m,
            axis_ecef: body_axis_ecef(&six.env.earth, t, y),
        }
    }

    /// At (t, y): the pitch and yaw rate relative to the Earth, sqrt(q^2 + r^2),
    /// deg/s, and the angle the body axis has turned through since the start, deg.
    pub fn measure(&self, earth_frame: &EarthFrame, t: f64, y: &[f64]) -> (f64, f64) {
        let rates = rates_relative_to_earth(earth_frame, t, y);
        let axis = body_axis_ecef(earth_frame, t, y);
        let turned = axis.cross(&self.axis_ecef).norm().atan2(axis.dot(&self.axis_ecef));
        (rates.y.hypot(rates.z).to_degrees(), turned.to_degrees())
    }
}

impl TipOffSystem<'_> {
    /// Position (Earth-fixed) and Earth-relative velocity of the aft guide, for
    /// the CG at `cg_body_m` moving through the structure at `cg_rate_body_m_s`
    /// (body axes from the nose tip).
    pub fn guide_state(
        &self,
        t: f64,
        y: &[f64],
        cg_body_m: &Vector3<f64>,
        cg_rate_body_m_s: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let (inertial_from_ecef, w) = earth_axes(&self.six.env.earth, t);
        let ecef_from_inertial = inertial_from_ecef.transpose();
        let c = inertial_from_body(y);
        let d = self.guide_body_m - cg_body_m;
        let r_i = state::position(y) + c * d;
        let v_i = state::velocity(y) + c * (state::rates(y).cross(&d) - cg_rate_body_m_s);
        let r_e = ecef_from_inertial * r_i;
        // v_rel = C (v_i - W x r_i) = C v_i - W x r_e (C turns about W).
        (r_e, ecef_from_inertial * v_i - w.cross(&r_e))
    }

    /// The aft guide's travel along the rail since the tip-off began, from an
    /// evaluation at (t, y), m.
    pub fn guide_travel_m(&self, t: f64, y: &[f64], e: &Evaluation) -> f64 {
        let (r_e, _) = self.guide_state(t, y, &e.mass.cg_body_m, &Vector3::zeros());
        (r_e - self.guide_origin_ecef_m).dot(&self.direction_ecef)
    }

    /// Distance of the aft guide from its line, m (zero but for the
    /// integration's error: a check of the constraint).
    pub fn guide_offset_m(&self, t: f64, y: &[f64], e: &Evaluation) -> f64 {
        let (r_e, _) = self.guide_state(t, y, &e.mass.cg_body_m, &Vector3::zeros());
        let rel = r_e - self.guide_origin_ecef_m;
        (rel - rel.dot(&self.direction_ecef) * self.direction_ecef).norm()
    }

    /// The CG's velocity and acceleration through the structure, body axes, m/s
    /// and m/s^2: central differences of the mass model at t -/+ h, the motor's
    /// states moved along their derivative `dy` (zero without a burning motor).
    pub fn cg_motion_body(&self, t: f64, y: &[f64], dy: &[f64], e: &Evaluation) -> (Vector3<f64>, Vector3<f64>) {
        let n_motor = (y.len() - RIGID_BODY_STATES).min(MAX_MOTOR_STATES);
        let cg_at = |dt: f64| {
            let (mut motor, mut d_motor) = ([0.0; MAX_MOTOR_STATES], [0.0; MAX_MOTOR_STATES]);
            for (i, m) in motor.iter_mut().take(n_motor).enumerate() {
                *m = y[RIGID_BODY_STATES + i] + dt * dy[RIGID_BODY_STATES + i];
            }
            let motor = &motor[..n_motor];
            let thrust = self
                .six
                .propulsion
                .evaluate(t + dt, motor, e.air.pressure_pa, &mut d_motor[..n_motor]);
            self.six.mass.mass_at(t + dt, motor, &thrust).cg_body_m
        };
        let h = CG_RATE_STEP_S;
        let (before, after) = (cg_at(-h), cg_at(h));
        (
            (after - before) / (2.0 * h),
            (after - 2.0 * e.mass.cg_body_m + before) / (h * h),
        )
    }

    /// The rail's force on the aft guide, body axes, N, given the free
    /// evaluation at (t, y) and the CG's motion through the structure: the
    /// solution of the 2 x 2 system of the module docs.
    pub fn constraint_force_body_n(
        &self,
        t: f64,
        y: &[f64],
        free: &Evaluation,
        cg_motion: (Vector3<f64>, Vector3<f64>),
    ) -> Vector3<f64> {
        let (inertial_from_ecef, w) = earth_axes(&self.six.env.earth, t);
        let ecef_from_inertial = inertial_from_ecef.transpose();
        let c = free.inertial_from_body;
        let m = free.mass.mass_kg;
        let inertia_inv = free
            .mass
            .inertia_kg_m2
            .try_inverse()
            .unwrap_or_else(|| Matrix3::repeat(f64::NAN));
        let omega = free.omega_body_rad_s;
        let d = self.guide_body_m - free.mass.cg_body_m;
        let (cg_rate, cg_acceleration) = cg_motion;
        let (r_g, v_g) = self.guide_state(t, y, &free.mass.cg_body_m, &cg_rate);
        // The guide's acceleration without the rail, inertial (d' = -cg',
        // d'' = -cg''), then relative to the Earth.
        let a_g_i = free.acceleration_inertial_m_s2
            + c * (free.omega_dot_body_rad_s2.cross(&d) + omega.cross(&omega.cross(&d))
                - 2.0 * omega.cross(&cg_rate)
                - cg_acceleration);
        let a_g_rel = ecef_from_inertial * a_g_i - 2.0 * w.cross(&v_g) - w.cross(&w.cross(&r_g));
        let (n1, n2) = across_rail(&self.direction_ecef);
        let body_from_ecef = c.transpose() * inertial_from_ecef;
        let nb = [body_from_ecef * n1, body_from_ecef * n2];
        let arm = [d.cross(&nb[0]), d.cross(&nb[1])];
        let a = |j: usize, k: usize| nb[j].dot(&nb[k]) / m + arm[j].dot(&(inertia_inv * arm[k]));
        let (a00, a01, a11) = (a(0, 0), a(0, 1), a(1, 1));
        let (b0, b1) = (n1.dot(&a_g_rel), n2.dot(&a_g_rel));
        // Cramer's rule on the symmetric positive-definite 2 x 2 system A lambda = -b.
        let det = a00 * a11 - a01 * a01;
        let lambda0 = (-b0 * a11 + b1 * a01) / det;
        let lambda1 = (-b1 * a00 + b0 * a01) / det;
        lambda0 * nb[0] + lambda1 * nb[1]
    }

    /// Evaluates the constrained model; writes dy/dt when given.
    pub fn evaluate(&self, t: f64, y: &[f64], dydt: Option<&mut [f64]>) -> Evaluation {
        let mut scratch = [0.0; RIGID_BODY_STATES + 32];
        let n = y.len();
        let mut eval = self.six.evaluate(t, y, Some(&mut scratch[..n]));
        let cg_motion = self.cg_motion_body(t, y, &scratch[..n], &eval);
        let force_b = self.constraint_force_body_n(t, y, &eval, cg_motion);
        let m = eval.mass.mass_kg;
        let d = self.guide_body_m - eval.mass.cg_body_m;
        let inertia_inv = eval
            .mass
            .inertia_kg_m2
            .try_inverse()
            .unwrap_or_else(|| Matrix3::repeat(f64::NAN));
        eval.acceleration_inertial_m_s2 += eval.inertial_from_body * force_b / m;
        eval.omega_dot_body_rad_s2 += inertia_inv * d.cross(&force_b);
        // An accelerometer at the CG feels the rail's push too.
        eval.specific_force_body_m_s2 += force_b / m;
        if let Some(dy) = dydt {
            dy.copy_from_slice(&scratch[..n]);
            dy[3..6].copy_from_slice(eval.acceleration_inertial_m_s2.as_slice());
            dy[IDX_RATES..IDX_RATES + 3].copy_from_slice(eval.omega_dot_body_rad_s2.as_slice());
        }
        eval
    }
}

impl OdeSystem for TipOffSystem<'_> {
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        let e = self.evaluate(t, y, Some(dydt));
        if let Some(cache) = self.six.last_evaluation {
            cache.set(Some(e));
        }
        Ok(())
    }
}
