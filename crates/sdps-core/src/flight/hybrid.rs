//! The hybrid motor in flight: [`HybridPropulsion`] puts the coupled model
//! ([`crate::propulsion::HybridMotor`]) behind the [`Propulsion`] trait, its
//! states integrated by the flight integrator. The tank contents and the grain
//! it reports are placed on the vehicle by [`crate::vehicle::VehicleMass`].
//!
//! Integrated states ([`HYBRID_FLIGHT_STATES`]), after the rigid body's:
//! 0. tank N2O mass, kg; 1. tank internal energy, J; 2. port radius, m (the
//! motor's own); 3. impulse delivered, N s; 4. oxidiser and 5. fuel expelled, kg
//! (integrals of the reported thrust and flows, for the summary and the
//! conservation checks).

use std::sync::OnceLock;

use nalgebra::Vector3;

use crate::dynamics::models::{PropellantState, Propulsion, PropulsionSample};
use crate::propulsion::{HybridMotor, HybridOutput, TankPhase, TankState, HYBRID_STATE_COUNT};

/// States a [`HybridPropulsion`] integrates.
pub const HYBRID_FLIGHT_STATES: usize = HYBRID_STATE_COUNT + 3;

/// Sea-level pressure used for the nominal thrust, Pa.
const SEA_LEVEL_PA: f64 = 101_325.0;

/// A hybrid motor flying.
#[derive(Debug)]
pub struct HybridPropulsion {
    pub motor: HybridMotor,
    pub ignition_time_s: f64,
    /// Nozzle exit relative to the nose tip, body axes, m.
    pub nozzle_exit_body_m: Vector3<f64>,
    /// Unit thrust direction in body axes (misalignment included).
    pub thrust_direction_body: Vector3<f64>,
    /// Thrust at ignition at sea level, N (the plume coupling's reference).
    pub nominal_thrust_n: f64,
    /// The oxidizer valve closes this long after ignition (an early-burnout
    /// failure of a Monte Carlo sample); infinite normally, s.
    pub cutoff_after_ignition_s: f64,
    fault: OnceLock<String>,
}

impl Clone for HybridPropulsion {
    /// A copy without the recorded fault (a fresh flight).
    fn clone(&self) -> Self {
        HybridPropulsion {
            motor: self.motor.clone(),
            ignition_time_s: self.ignition_time_s,
            nozzle_exit_body_m: self.nozzle_exit_body_m,
            thrust_direction_body: self.thrust_direction_body,
            nominal_thrust_n: self.nominal_thrust_n,
            cutoff_after_ignition_s: self.cutoff_after_ignition_s,
            fault: OnceLock::new(),
        }
    }
}

impl HybridPropulsion {
    pub fn new(
        motor: HybridMotor,
        ignition_time_s: f64,
        nozzle_exit_body_m: Vector3<f64>,
        thrust_direction_body: Vector3<f64>,
    ) -> crate::error::SdpsResult<Self> {
        let nominal = motor.evaluate(0.0, &motor.initial_state(), SEA_LEVEL_PA)?.thrust_n;
        Ok(HybridPropulsion {
            motor,
            ignition_time_s,
            nozzle_exit_body_m,
            thrust_direction_body,
            nominal_thrust_n: nominal,
            cutoff_after_ignition_s: f64::INFINITY,
            fault: OnceLock::new(),
        })
    }

    /// Initial values of the [`HYBRID_FLIGHT_STATES`] states.
    /// The failures a Monte Carlo sample can draw: no ignition (the motor
    /// never lights and keeps its propellant) and an early burnout at
    /// `fraction` of the nominal burn, estimated as the propellant mass over the
    /// mass flow at ignition (the valve closes; what is left stays on board).
    pub fn apply_failures(&mut self, no_ignition: bool, burn_fraction: Option<f64>) {
        if no_ignition {
            self.ignition_time_s = f64::INFINITY;
        }
        if let Some(f) = burn_fraction {
            let y = self.initial();
            let mut d = [0.0; HYBRID_FLIGHT_STATES];
            let at_ignition = self.evaluate(self.ignition_time_s, &y, 101_325.0, &mut d);
            if at_ignition.mass_flow_kg_s > 0.0 {
                self.cutoff_after_ignition_s = f * at_ignition.propellant_mass_kg / at_ignition.mass_flow_kg_s;
            }
        }
    }

    pub fn initial(&self) -> [f64; HYBRID_FLIGHT_STATES] {
        let m = self.motor.initial_state();
        [m[0], m[1], m[2], 0.0, 0.0, 0.0]
    }

    /// Positive while the motor burns (before ignition: the margin it will
    /// light with); its falling zero is the burnout. A model failure gives -1
    /// (and is recorded as the fault).
    pub fn burn_margin(&self, states: &[f64], ambient_pressure_pa: f64) -> f64 {
        match self.motor.burn_margin(states, ambient_pressure_pa) {
            Ok(m) => m,
            Err(e) => {
                let _ = self.fault.set(e.to_string());
                -1.0
            }
        }
    }

    /// Tank mass above the liquid-runout mass, kg; its falling zero is the runout.
    pub fn runout_margin_kg(&self, states: &[f64]) -> f64 {
        states[0] - self.motor.tank.runout.n2o_mass_kg
    }

    /// The propellant state of a model output.
    fn propellant(&self, o: &HybridOutput, port_radius_m: f64) -> PropellantState {
        let rho_l = if o.tank.liquid_density_kg_m3.is_finite() {
            o.tank.liquid_density_kg_m3
        } else {
            *self.motor.tank.path.liquid_density_kg_m3.last().unwrap_or(&1000.0)
        };
        let r = port_radius_m.min(self.motor.config.grain.outer_radius_m);
        PropellantState {
            oxidizer_liquid_kg: o.tank.liquid_mass_kg,
            oxidizer_vapour_kg: o.tank.vapour_mass_kg,
            liquid_density_kg_m3: rho_l,
            oxidizer_liquid_rate_kg_s: o.liquid_mass_rate_kg_s,
            oxidizer_vapour_rate_kg_s: o.vapour_mass_rate_kg_s,
            liquid_density_rate_kg_m3_s: o.liquid_density_rate_kg_m3_s,
            port_radius_m: r,
            port_radius_rate_m_s: if r < self.motor.config.grain.outer_radius_m {
                o.grain.port_radius_rate_m_s
            } else {
                0.0
            },
        }
    }

    /// The contents before ignition: nothing flows. Returns the state and the propellant mass, kg.
    fn idle(&self, states: &[f64]) -> crate::error::SdpsResult<(PropellantState, f64)> {
        let tank = self.motor.tank.evaluate(&TankState {
            n2o_mass_kg: states[0],
            internal_energy_j: states[1],
        })?;
        let g = &self.motor.config.grain;
        let r = states[2].min(g.outer_radius_m);
        let state = PropellantState {
            oxidizer_liquid_kg: tank.liquid_mass_kg,
            oxidizer_vapour_kg: tank.vapour_mass_kg,
            liquid_density_kg_m3: if tank.phase == TankPhase::TwoPhase {
                tank.liquid_density_kg_m3
            } else {
                *self.motor.tank.path.liquid_density_kg_m3.last().unwrap_or(&1000.0)
            },
            port_radius_m: r,
            ..Default::default()
        };
        Ok((state, tank.liquid_mass_kg + tank.vapour_mass_kg + g.fuel_mass_kg(r)))
    }

    fn fail(&self, e: crate::error::SdpsError, d: &mut [f64]) -> PropulsionSample {
        let _ = self.fault.set(format!("hybrid motor: {e}"));
        d.iter_mut().for_each(|x| *x = 0.0);
        PropulsionSample {
            nozzle_exit_body_m: self.nozzle_exit_body_m,
            ..Default::default()
        }
    }
}

impl Propulsion for HybridPropulsion {
    fn state_count(&self) -> usize {
        HYBRID_FLIGHT_STATES
    }

    fn initial_states(&self, out: &mut [f64]) {
        out[..HYBRID_FLIGHT_STATES].copy_from_slice(&self.initial());
    }

    fn evaluate(&self, t_s: f64, states: &[f64], ambient_pressure_pa: f64, d: &mut [f64]) -> PropulsionSample {
        if t_s < self.ignition_time_s || t_s - self.ignition_time_s > self.cutoff_after_ignition_s {
            d.iter_mut().for_each(|x| *x = 0.0);
            return match self.idle(states) {
                Ok((p, mass_kg)) => PropulsionSample {
                    nozzle_exit_body_m: self.nozzle_exit_body_m,
                    propellant_mass_kg: mass_kg,
                    propellant: Some(p),
                    cluster: None,
                    ..Default::default()
                },
                Err(e) => self.fail(e, d),
            };
        }
        let o = match self.motor.evaluate(t_s, states, ambient_pressure_pa) {
            Ok(o) => o,
            Err(e) => return self.fail(e, d),
        };
        d[..HYBRID_STATE_COUNT].copy_from_slice(&o.state_derivatives);
        d[HYBRID_STATE_COUNT] = o.thrust_n;
        d[HYBRID_STATE_COUNT + 1] = o.oxidizer_mass_flow_kg_s;
        d[HYBRID_STATE_COUNT + 2] = o.fuel_mass_flow_kg_s;
        let propellant = self.propellant(&o, states[2]);
        PropulsionSample {
            thrust_body_n: o.thrust_n * self.thrust_direction_body,
            nozzle_exit_body_m: self.nozzle_exit_body_m,
            mass_flow_kg_s: o.mass_flow_kg_s,
            propellant_mass_kg: o.propellant_mass_kg,
            thrust_fraction: if self.nominal_thrust_n > 0.0 {
                (o.thrust_n / self.nominal_thrust_n).min(1.0)
            } else {
                0.0
            },
            burning: o.burning,
            propellant: Some(propellant),
            cluster: None,
        }
    }

    fn fault(&self) -> Option<String> {
        self.fault.get().cloned()
    }
}
