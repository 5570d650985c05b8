//! The equations of the constrained phases of a flight, around the free 6-DOF
//! equations of [`crate::dynamics::SixDof`]:
//!
//! - **Rail**: the vehicle slides along a rail fixed to the (rotating) Earth.
//!   With s the travel along the rail direction u (Earth-fixed), the along-rail
//!   acceleration is s'' = u . (f + g - w x (w x r) - 2 w x v_rel), where f is the
//!   specific force of thrust and aerodynamics; the rail takes the rest. The
//!   vehicle cannot move back into the pad (s'' >= 0 while s <= 0). In the
//!   inertial frame: a = C (s'' u + 2 w x (s' u) + w x (w x r)), and the body turns
//!   with the Earth (its inertial rate is the Earth rate).
//! - **Descent under canopy** (the paper's recovery model): a point mass with the
//!   canopies' drag -1/2 rho V CdS v_air and side force 1/2 rho V^2 CyS across the
//!   relative wind (horizontal, to the right of it), drifting with the wind;
//!   attitude and body rates are frozen, aerodynamic angles taken as zero.

use crate::dynamics::earth_frame::EarthFrame;
use crate::dynamics::eom::{Evaluation, SixDof};
use crate::dynamics::models::AeroSample;
use crate::dynamics::state::{self, RIGID_BODY_STATES};
use crate::env::earth;
use crate::error::SdpsResult;
use crate::integrate::OdeSystem;
use nalgebra::{Matrix3, Vector3};

/// The rail constraint around the 6-DOF model.
pub struct RailSystem<'a> {
    pub six: SixDof<'a>,
    /// Rail direction (toward the vehicle's nose), ECEF (or flat-Earth NED) axes.
    pub direction_ecef: Vector3<f64>,
    /// Position of the CG at rest on the pad, ECEF (or flat NED), m.
    pub start_ecef_m: Vector3<f64>,
}

impl RailSystem<'_> {
    /// Travel along the rail and its rate.
    pub fn travel(&self, t: f64, y: &[f64]) -> (f64, f64) {
        let (r_e, v_e) = self.earth_fixed(t, y);
        (
            (r_e - self.start_ecef_m).dot(&self.direction_ecef),
            v_e.dot(&self.direction_ecef),
        )
    }

    fn earth_fixed(&self, t: f64, y: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let (r_i, v_i) = (state::position(y), state::velocity(y));
        match self.six.env.earth {
            EarthFrame::Round { omega_rad_s, .. } => earth::eci_to_ecef_state(t, omega_rad_s, &r_i, &v_i),
            EarthFrame::Flat { .. } => (r_i, v_i),
        }
    }

    /// Evaluates the constrained model; writes dy/dt when given.
    pub fn evaluate(&self, t: f64, y: &[f64], dydt: Option<&mut [f64]>) -> Evaluation {
        let mut scratch = [0.0; RIGID_BODY_STATES + 32];
        let n = y.len();
        let mut eval = self.six.evaluate(t, y, Some(&mut scratch[..n]));
        let (omega, c_i_e) = match self.six.env.earth {
            EarthFrame::Round { omega_rad_s, .. } => (omega_rad_s, earth::eci_to_ecef(t, omega_rad_s).transpose()),
            EarthFrame::Flat { .. } => (0.0, Matrix3::identity()),
        };
        let w = earth::earth_rotation_vector(omega);
        let (r_e, v_e) = self.earth_fixed(t, y);
        let (s, s_dot) = (
            (r_e - self.start_ecef_m).dot(&self.direction_ecef),
            v_e.dot(&self.direction_ecef),
        );
        let u = self.direction_ecef;
        // Specific force and gravitation in Earth-fixed axes.
        let f_e = c_i_e.transpose() * (eval.acceleration_inertial_m_s2 - eval.gravitation_inertial_m_s2);
        let g_e = c_i_e.transpose() * eval.gravitation_inertial_m_s2;
        let a_rel = f_e + g_e - w.cross(&w.cross(&r_e)) - 2.0 * w.cross(&v_e);
        let mut s_ddot = u.dot(&a_rel);
        if s <= 0.0 && s_dot <= 0.0 && s_ddot < 0.0 {
            s_ddot = 0.0; // resting on the pad
        }
        let v_rail = s_dot * u;
        let a_i = c_i_e * (s_ddot * u + 2.0 * w.cross(&v_rail) + w.cross(&w.cross(&r_e)));
        eval.acceleration_inertial_m_s2 = a_i;
        eval.omega_dot_body_rad_s2 = Vector3::zeros();
        if let Some(dy) = dydt {
            dy.copy_from_slice(&scratch[..n]);
            dy[3..6].copy_from_slice(a_i.as_slice());
            dy[10..13].fill(0.0);
        }
        eval
    }
}

impl OdeSystem for RailSystem<'_> {
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        let e = self.evaluate(t, y, Some(dydt));
        if let Some(cache) = self.six.last_evaluation {
            cache.set(Some(e));
        }
        Ok(())
    }
}

/// Point-mass descent under the deployed canopies.
pub struct DescentSystem<'a> {
    /// The 6-DOF model, used for the environment and the (frozen) mass.
    pub six: SixDof<'a>,
    /// Sum of the deployed canopies' drag areas Cd S, m^2.
    pub cds_m2: f64,
    /// Sum of their side-force areas Cy S, m^2.
    pub cys_m2: f64,
}

impl DescentSystem<'_> {
    /// Evaluates the descent model; writes dy/dt when given.
    pub fn evaluate(&self, t: f64, y: &[f64], dydt: Option<&mut [f64]>) -> Evaluation {
        // The 6-DOF evaluation supplies the local frame, air, wind and mass; its
        // aerodynamics is replaced by the canopies'.
        let mut eval = self.six.evaluate(t, y, None);
        let body_from_ned = eval.ned_from_body().transpose();
        let v_air_ned = eval.local.v_rel_ned_m_s - eval.wind_ned_m_s;
        let v = v_air_ned.norm();
        let rho = eval.air.density_kg_m3;
        let drag_ned = -0.5 * rho * v * self.cds_m2 * v_air_ned;
        let across = v_air_ned.cross(&Vector3::new(0.0, 0.0, 1.0));
        let side_ned = if across.norm() > 1e-9 {
            0.5 * rho * v * v * self.cys_m2 * across.normalize()
        } else {
            Vector3::zeros()
        };
        let force_ned = drag_ned + side_ned;
        let inertial_from_ned = eval.local.ned_from_inertial.transpose();
        let a_i = eval.gravitation_inertial_m_s2 + inertial_from_ned * force_ned / eval.mass.mass_kg;
        eval.aero = AeroSample {
            force_body_n: body_from_ned * force_ned,
            moment_body_n_m: Vector3::zeros(),
            cd: 0.0,
            cl: 0.0,
            cy: 0.0,
            cp_station_m: None,
            out_of_table: false,
        };
        eval.airflow_body = Vector3::x();
        eval.propulsion.thrust_body_n = Vector3::zeros();
        eval.specific_force_body_m_s2 = body_from_ned * force_ned / eval.mass.mass_kg;
        eval.acceleration_inertial_m_s2 = a_i;
        eval.omega_dot_body_rad_s2 = Vector3::zeros();
        if let Some(dy) = dydt {
            dy.fill(0.0);
            dy[0..3].copy_from_slice(state::velocity(y).as_slice());
            dy[3..6].copy_from_slice(a_i.as_slice());
            // Frozen attitude: q and the rates stay as they were at deployment.
        }
        eval
    }
}

impl OdeSystem for DescentSystem<'_> {
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> SdpsResult<()> {
        let e = self.evaluate(t, y, Some(dydt));
        if let Some(cache) = self.six.last_evaluation {
            cache.set(Some(e));
        }
        Ok(())
    }
}
