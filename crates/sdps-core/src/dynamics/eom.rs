//! Six-degree-of-freedom equations of motion of a rigid body of varying mass
//! on a round, rotating Earth (or a flat one), in the inertial frame.
//!
//! Translation (the paper's Eq. 1, written in inertial axes where the
//! transport term vanishes):
//!   dr/dt = v,   m dv/dt = m g(r) + C_ib (F_aero + F_thrust)
//! Rotation (the paper's Eq. 3, Euler's equation with the full inertia tensor
//! including the products D, E, F, plus the variable-mass terms of Zipfel Ch. 10 /
//! Cornelisse et al., Rocket Propulsion and Spaceflight Dynamics, Eq. 11.20):
//!   I dw/dt = M_aero + M_thrust - w x (I w) - (dI/dt) w + M_jet
//!   M_jet = -mdot r_e x (w x r_e)  (jet damping; r_e from the CG to the nozzle exit)
//! Attitude: dq/dt = 1/2 q (x) (0, w), q body -> inertial (Hamilton), with a
//! small constraint-stabilising term lambda (1 - |q|^2) q that keeps |q| = 1
//! without changing the rotation.
//!
//! Air data: the air-relative velocity is the Earth-relative velocity minus the
//! wind, v_air = v_rel - w_wind, resolved in body axes (u, v, w);
//! alpha = atan2(w, u), beta = asin(v / V), Mach = V / a, q = rho V^2 / 2.

use super::earth_frame::{EarthFrame, Local};
use super::models::{AeroInput, AeroModel, AeroSample, MassModel, MassSample, Propulsion, PropulsionSample};
use super::state::{self, IDX_QUATERNION, IDX_RATES, RIGID_BODY_STATES};
use crate::env::{AirState, Atmosphere, Gravity, Wind};
use crate::error::{SdpsError, SdpsResult};
use crate::integrate::OdeSystem;
use nalgebra::{Matrix3, Quaternion, Vector3};
use std::cell::Cell;

/// Gain of the quaternion-norm stabilisation, 1/s.
const QUATERNION_NORM_GAIN: f64 = 1.0;
/// Below this airspeed the aerodynamic angles are undefined and set to zero, m/s.
const MIN_AIRSPEED_FOR_ANGLES_M_S: f64 = 1e-6;

/// The environment a flight is computed in.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    pub atmosphere: Atmosphere,
    pub wind: Wind,
    pub gravity: Gravity,
    pub earth: EarthFrame,
}

/// Options of the rigid-body equations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DynamicsOptions {
    /// Until this time the aerodynamic angles are taken as zero (the paper's
    /// start-up trick for strong winds at low speed), s.
    pub suppress_aero_angles_until_s: f64,
    /// Until this time the wind is taken as zero, s.
    pub suppress_wind_until_s: f64,
}

/// Everything computed in one evaluation of the equations of motion; the
/// recorder turns it into a history row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    pub t_s: f64,
    pub local: Local,
    pub air: AirState,
    pub wind_ned_m_s: Vector3<f64>,
    /// Air-relative velocity in body axes (u, v, w), m/s.
    pub v_air_body_m_s: Vector3<f64>,
    pub airspeed_m_s: f64,
    pub mach: f64,
    pub dynamic_pressure_pa: f64,
    /// Unit air-relative velocity in body axes ((1, 0, 0) when the angles are suppressed).
    pub airflow_body: Vector3<f64>,
    /// Rotation body -> inertial.
    pub inertial_from_body: Matrix3<f64>,
    pub omega_body_rad_s: Vector3<f64>,
    pub mass: MassSample,
    pub aero: AeroSample,
    pub propulsion: PropulsionSample,
    /// Gravitation, inertial axes, m/s^2.
    pub gravitation_inertial_m_s2: Vector3<f64>,
    /// Acceleration of the CG, inertial axes, m/s^2.
    pub acceleration_inertial_m_s2: Vector3<f64>,
    /// Specific force (what an accelerometer at the CG reads), body axes, m/s^2.
    pub specific_force_body_m_s2: Vector3<f64>,
    pub omega_dot_body_rad_s2: Vector3<f64>,
}

impl Evaluation {
    /// 3-2-1 Euler angles (yaw psi, pitch theta, roll phi) of the body relative
    /// to local NED, rad. psi and phi in (-pi, pi], theta in [-pi/2, pi/2].
    pub fn euler_angles_rad(&self) -> Vector3<f64> {
        euler_321_from_dcm(&self.ned_from_body())
    }

    /// Rotation body -> local NED.
    pub fn ned_from_body(&self) -> Matrix3<f64> {
        self.local.ned_from_inertial * self.inertial_from_body
    }

    /// Angle of attack atan2(w, u), rad.
    pub fn alpha_rad(&self) -> f64 {
        self.airflow_body.z.atan2(self.airflow_body.x)
    }

    /// Sideslip asin(v / V), rad.
    pub fn beta_rad(&self) -> f64 {
        self.airflow_body.y.clamp(-1.0, 1.0).asin()
    }
}

/// 3-2-1 Euler angles (yaw, pitch, roll) from the rotation body -> NED
/// (C = Rz(psi) Ry(theta) Rx(phi)), rad.
pub fn euler_321_from_dcm(c: &Matrix3<f64>) -> Vector3<f64> {
    let theta = (-c[(2, 0)]).clamp(-1.0, 1.0).asin();
    let psi = c[(1, 0)].atan2(c[(0, 0)]);
    let phi = c[(2, 1)].atan2(c[(2, 2)]);
    Vector3::new(psi, theta, phi)
}

/// Rotation body -> NED from 3-2-1 Euler angles (yaw, pitch, roll), rad.
pub fn dcm_from_euler_321(yaw: f64, pitch: f64, roll: f64) -> Matrix3<f64> {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sr, cr) = roll.sin_cos();
    Matrix3::new(
        cp * cy,
        sr * sp * cy - cr * sy,
        cr * sp * cy + sr * sy,
        cp * sy,
        sr * sp * sy + cr * cy,
        cr * sp * sy - sr * cy,
        -sp,
        sr * cp,
        cr * cp,
    )
}

/// The 6-DOF right-hand side.
pub struct SixDof<'a> {
    pub env: &'a Environment,
    pub mass: &'a dyn MassModel,
    pub aero: &'a dyn AeroModel,
    pub propulsion: &'a dyn Propulsion,
    pub options: DynamicsOptions,
    /// When given, every derivative call stores its evaluation here. The
    /// integrators end each step with a call at the new state, so after a step
    /// this holds the evaluation there, which the flight loop reuses for its
    /// events and extremes instead of evaluating the model again.
    pub last_evaluation: Option<&'a Cell<Option<Evaluation>>>,
}

impl<'a> SixDof<'a> {
    /// Number of states: 13 rigid-body states plus the propulsion's.
    pub fn dimension(&self) -> usize {
        RIGID_BODY_STATES + self.propulsion.state_count()
    }

    /// Evaluates the model at (t, y); writes dy/dt when `dydt` is given.
    #[inline]
    pub fn evaluate(&self, t: f64, y: &[f64], dydt: Option<&mut [f64]>) -> Evaluation {
        let r_i = state::position(y);
        let v_i = state::velocity(y);
        let q_raw = state::raw_quaternion(y);
        let q_norm2 = q_raw.norm_squared();
        let q_unit = q_raw / q_norm2.sqrt();
        let omega = state::rates(y);
        let extra = &y[RIGID_BODY_STATES..];

        let local = self.env.earth.local(t, &r_i, &v_i);
        let alt = local.altitude_m;
        let air = self.env.atmosphere.at_unchecked(alt);
        let wind = if t < self.options.suppress_wind_until_s {
            Vector3::zeros()
        } else {
            self.env.wind.velocity_ned(alt)
        };
        let v_air_ned = local.v_rel_ned_m_s - wind;

        let inertial_from_body = nalgebra::UnitQuaternion::new_unchecked(q_unit)
            .to_rotation_matrix()
            .into_inner();
        let v_air_body = inertial_from_body.transpose() * (local.ned_from_inertial.transpose() * v_air_ned);
        let airspeed = v_air_body.norm();
        let mut airflow = if airspeed > MIN_AIRSPEED_FOR_ANGLES_M_S {
            v_air_body / airspeed
        } else {
            Vector3::x()
        };
        if t < self.options.suppress_aero_angles_until_s {
            airflow = Vector3::x();
        }
        let mach = airspeed / air.speed_of_sound_m_s;
        let qbar = 0.5 * air.density_kg_m3 * airspeed * airspeed;

        let (mut d_extra_buf, n_extra) = ([0.0f64; 32], extra.len());
        let propulsion = self
            .propulsion
            .evaluate(t, extra, air.pressure_pa, &mut d_extra_buf[..n_extra.min(32)]);
        let mass = self.mass.mass_at(t, extra, &propulsion);
        let aero = self.aero.evaluate(&AeroInput {
            mach,
            airflow_body: airflow,
            airspeed_m_s: airspeed,
            dynamic_pressure_pa: qbar,
            density_kg_m3: air.density_kg_m3,
            viscosity_pa_s: air.viscosity_pa_s,
            altitude_m: alt,
            omega_body_rad_s: omega,
            cg_body_m: mass.cg_body_m,
            thrust_fraction: propulsion.thrust_fraction,
        });

        // Translation.
        let force_body = aero.force_body_n + propulsion.thrust_body_n;
        let specific_force_body = force_body / mass.mass_kg;
        let g_i = self.env.earth.gravitation_inertial(&self.env.gravity, t, &local);
        let accel_i = g_i + inertial_from_body * specific_force_body;

        // Rotation about the CG.
        let r_exit = propulsion.nozzle_exit_body_m - mass.cg_body_m;
        let mut thrust_moment = r_exit.cross(&propulsion.thrust_body_n);
        let mut jet_damping = -propulsion.mass_flow_kg_s * r_exit.cross(&omega.cross(&r_exit));
        if let Some(c) = &propulsion.cluster {
            // Motors off the flow-weighted centre (see `ClusterTerms`).
            thrust_moment += c.thrust_moment_about_exit_n_m;
            jet_damping -= c.jet_damping_spread_kg_m2_s * omega;
        }
        let i_omega = mass.inertia_kg_m2 * omega;
        let torque = aero.moment_body_n_m + thrust_moment + jet_damping
            - omega.cross(&i_omega)
            - mass.inertia_rate_kg_m2_s * omega;
        let omega_dot = solve_inertia(&mass.inertia_kg_m2, &torque);

        if let Some(dy) = dydt {
            dy[0..3].copy_from_slice(v_i.as_slice());
            dy[3..6].copy_from_slice(accel_i.as_slice());
            let q_dot = q_raw * Quaternion::new(0.0, omega.x, omega.y, omega.z) * 0.5
                + q_raw * (QUATERNION_NORM_GAIN * (1.0 - q_norm2));
            dy[IDX_QUATERNION] = q_dot.w;
            dy[IDX_QUATERNION + 1] = q_dot.i;
            dy[IDX_QUATERNION + 2] = q_dot.j;
            dy[IDX_QUATERNION + 3] = q_dot.k;
            dy[IDX_RATES..IDX_RATES + 3].copy_from_slice(omega_dot.as_slice());
            dy[RIGID_BODY_STATES..].copy_from_slice(&d_extra_buf[..n_extra]);
        }

        Evaluation {
            t_s: t,
            local,
            air,
            wind_ned_m_s: wind,
            v_air_body_m_s: v_air_body,
            airspeed_m_s: airspeed,
            mach,
            dynamic_pressure_pa: qbar,
            airflow_body: airflow,
            inertial_from_body,
            omega_body_rad_s: omega,
            mass,
            aero,
            propulsion,
            gravitation_inertial_m_s2: g_i,
            acceleration_inertial_m_s2: accel_i,
            specific_force_body_m_s2: specific_force_body,
            omega_dot_body_rad_s2: omega_dot,
        }
    }
}

/// Solves I w_dot = torque for a symmetric positive-definite inertia tensor.
#[inline]
fn solve_inertia(inertia: &Matrix3<f64>, torque: &Vector3<f64>) -> Vector3<f64> {
    // Diagonal tensors (axisymmetric vehicles, the NASA bricks) skip the inverse.
    if inertia[(0, 1)] == 0.0 && inertia[(0, 2)] == 0.0 && inertia[(1, 2)] == 0.0 {
        return Vector3::new(
            torque.x / inertia[(0, 0)],
            torque.y / inertia[(1, 1)],
            torque.z / inertia[(2, 2)],
        );
    }
    inertia
        .try_inverse()
        .map(|inv| inv * torque)
        .unwrap_or_else(|| Vector3::repeat(f64::NAN))
}

impl OdeSystem for SixDof<'_> {
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        if y.len() > RIGID_BODY_STATES + 32 {
            return Err(SdpsError::Simulation(format!(
                "{} model states exceed the supported 32",
                y.len() - RIGID_BODY_STATES
            )));
        }
        let e = self.evaluate(t, y, Some(dydt));
        if let Some(cache) = self.last_evaluation {
            cache.set(Some(e));
        }
        Ok(())
    }
}
