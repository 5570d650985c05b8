//! The mass model of a vehicle built from components: the rigid parts composed
//! once, plus the fuel grain and the oxidizer tank, whose state follows the
//! motor at every evaluation.
//!
//! # Where the propellant state comes from
//!
//! A motor that integrates its own tank and grain (the hybrid motor) reports
//! them in [`PropulsionSample::propellant`] as a [`PropellantState`]. A
//! thrust-curve or constant-thrust motor reports only the propellant left,
//! m_p = m_p0 (1 − I(t)/I_total); this model then drains oxidizer and fuel in
//! proportion to it (the ratio m_ox0 : m_f0 of the case, i.e. a constant O/F):
//!
//! - fuel: m_f = m_f0 m_p/m_p0, from which the port radius of a uniformly
//!   regressing grain of outer radius R, length L and density ρ is
//!   r = √(R² − m_f/(ρπL)), ṙ = −ṁ_f/(2ρπL r);
//! - oxidizer: m_ox = m_ox0 m_p/m_p0 in a tank of volume V whose liquid and
//!   vapour keep the densities ρ_l, ρ_v they have at ignition (saturated N2O
//!   at the tank temperature, ESDU 91022 via [`crate::propulsion::n2o`]; the
//!   cooling of a real blowdown is the hybrid motor's business). While
//!   m_ox ≥ ρ_v V the tank holds liquid of volume V_l = (m_ox − ρ_v V)/(ρ_l − ρ_v),
//!   settled aft under thrust, and vapour in the rest; so ṁ_l = ρ_l ṁ_ox/(ρ_l − ρ_v)
//!   and the vapour grows by −ρ_v ṁ_ox/(ρ_l − ρ_v) (liquid evaporating into the
//!   ullage). Below that, the tank holds vapour only.
//!
//! At burnout (m_p = 0) both parts are empty, so the mass and CG are the empty
//! vehicle's. Mass, CG, inertia about the CG and its rate follow analytically
//! from [`FuelGrain::state_unchecked`], [`OxidizerTank::state_unchecked`] and
//! the exact composition rule of [`MassState`].
//!
//! # Which way the CG moves
//!
//! The grain burns uniformly along its length, so its own CG stays put and
//! burning it moves the vehicle CG away from the grain (forward for an aft
//! grain). The liquid drains from its free surface, which moves aft: the
//! vehicle CG moves away from that surface, i.e. forward while the surface is
//! aft of the vehicle CG (always so for a tank aft of the CG).

use nalgebra::Matrix3;

use super::parts::VehicleParts;
use crate::dynamics::models::{MassModel, MassSample, PropellantState, PropulsionSample};
use crate::error::{SdpsError, SdpsResult};
use crate::vehicle::{FuelGrain, MassProperties, MassState, OxidizerTank, TankContents};

/// Mass properties of a component-built vehicle with its propellant parts.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentMass {
    /// The rigid parts composed once (the empty vehicle).
    pub dry: MassProperties,
    pub grain: Option<FuelGrain>,
    /// Port radius at ignition, m.
    pub initial_port_radius_m: f64,
    pub tank: Option<OxidizerTank>,
    /// Liquid and vapour densities of the oxidizer at ignition, kg/m^3.
    pub liquid_density_kg_m3: f64,
    pub vapour_density_kg_m3: f64,
    /// Oxidizer and fuel at ignition, kg.
    pub oxidizer_mass_kg: f64,
    pub fuel_mass_kg: f64,
}

impl ComponentMass {
    /// Builds the model from checked parts.
    pub fn from_parts(parts: &VehicleParts) -> SdpsResult<Self> {
        let dry = parts.fixed_mass_properties()?;
        if dry.mass_kg <= 0.0 || !dry.mass_kg.is_finite() {
            return Err(SdpsError::Config(
                "vehicle.components: the vehicle needs at least one rigid component with mass".into(),
            ));
        }
        let grain = parts.grain();
        let tank = parts.tank();
        Ok(ComponentMass {
            dry,
            grain: grain.map(|g| g.1),
            initial_port_radius_m: grain.map_or(0.0, |g| g.2),
            tank: tank.map(|t| t.1),
            liquid_density_kg_m3: tank.map_or(1.0, |t| t.2),
            vapour_density_kg_m3: tank.map_or(0.0, |t| t.3),
            oxidizer_mass_kg: parts.oxidizer_mass_kg,
            fuel_mass_kg: parts.fuel_mass_kg,
        })
    }

    /// Oxidizer plus fuel at ignition, kg.
    pub fn propellant_mass_kg(&self) -> f64 {
        self.oxidizer_mass_kg + self.fuel_mass_kg
    }

    /// Liquid and vapour masses and their rates for `oxidizer_kg` in the tank
    /// at the ignition densities (see the module docs).
    pub fn tank_split(&self, oxidizer_kg: f64, oxidizer_rate_kg_s: f64) -> (f64, f64, f64, f64) {
        let Some(tank) = &self.tank else {
            return (0.0, 0.0, 0.0, 0.0);
        };
        let (l, v) = (self.liquid_density_kg_m3, self.vapour_density_kg_m3);
        let vapour_full = v * tank.volume_m3();
        if oxidizer_kg > vapour_full {
            let liquid = l * (oxidizer_kg - vapour_full) / (l - v);
            let liquid_rate = l / (l - v) * oxidizer_rate_kg_s;
            (
                liquid,
                oxidizer_kg - liquid,
                liquid_rate,
                oxidizer_rate_kg_s - liquid_rate,
            )
        } else {
            (0.0, oxidizer_kg.max(0.0), 0.0, oxidizer_rate_kg_s)
        }
    }

    /// The propellant state when `propellant_kg` is left and `mass_flow_kg_s`
    /// leaves the nozzle, oxidizer and fuel draining in proportion.
    pub fn drained_state(&self, propellant_kg: f64, mass_flow_kg_s: f64) -> PropellantState {
        let total = self.propellant_mass_kg();
        let (fraction, rate) = if total > 0.0 {
            ((propellant_kg / total).clamp(0.0, 1.0), -mass_flow_kg_s / total)
        } else {
            (0.0, 0.0)
        };
        let (liquid, vapour, liquid_rate, vapour_rate) =
            self.tank_split(fraction * self.oxidizer_mass_kg, rate * self.oxidizer_mass_kg);
        let (port, port_rate) = match &self.grain {
            Some(g) => {
                let k = g.density_kg_m3 * std::f64::consts::PI * g.length_m;
                let fuel = fraction * self.fuel_mass_kg;
                let r = (g.outer_radius_m.powi(2) - fuel / k).max(0.0).sqrt();
                let r_rate = if r > 0.0 && r < g.outer_radius_m {
                    -rate * self.fuel_mass_kg / (2.0 * k * r)
                } else {
                    0.0
                };
                (r, r_rate)
            }
            None => (0.0, 0.0),
        };
        PropellantState {
            oxidizer_liquid_kg: liquid,
            oxidizer_vapour_kg: vapour,
            liquid_density_kg_m3: self.liquid_density_kg_m3,
            port_radius_m: port,
            oxidizer_liquid_rate_kg_s: liquid_rate,
            oxidizer_vapour_rate_kg_s: vapour_rate,
            liquid_density_rate_kg_m3_s: 0.0,
            port_radius_rate_m_s: port_rate,
        }
    }

    /// The propellant state at ignition.
    pub fn ignition_state(&self) -> PropellantState {
        self.drained_state(self.propellant_mass_kg(), 0.0)
    }

    /// The propellant state at burnout (nothing left).
    pub fn burnout_state(&self) -> PropellantState {
        self.drained_state(0.0, 0.0)
    }

    /// The grain's mass properties and rates, if there is a grain.
    pub fn grain_state(&self, p: &PropellantState) -> Option<MassState> {
        self.grain.as_ref().map(|g| {
            let r = p.port_radius_m.clamp(0.0, g.outer_radius_m);
            let rate = if r < g.outer_radius_m {
                p.port_radius_rate_m_s
            } else {
                0.0
            };
            g.state_unchecked(r, rate)
        })
    }

    /// The tank contents' mass properties and rates, if there is a tank.
    pub fn tank_state(&self, p: &PropellantState) -> Option<MassState> {
        self.tank.as_ref().map(|t| {
            // A vapour-only tank may report no liquid density; the column is empty then.
            let (rho, rho_rate) = if p.liquid_density_kg_m3.is_finite() && p.liquid_density_kg_m3 > 0.0 {
                (p.liquid_density_kg_m3, p.liquid_density_rate_kg_m3_s)
            } else {
                (self.liquid_density_kg_m3, 0.0)
            };
            t.state_unchecked(&TankContents {
                liquid_mass_kg: p.oxidizer_liquid_kg.max(0.0),
                vapour_mass_kg: p.oxidizer_vapour_kg.max(0.0),
                liquid_density_kg_m3: rho,
                liquid_mass_rate_kg_s: p.oxidizer_liquid_rate_kg_s,
                vapour_mass_rate_kg_s: p.oxidizer_vapour_rate_kg_s,
                liquid_density_rate_kg_m3_s: rho_rate,
            })
        })
    }

    /// The whole vehicle for a propellant state.
    pub fn state(&self, p: &PropellantState) -> MassState {
        let mut s = MassState::constant(self.dry);
        if let Some(g) = self.grain_state(p) {
            s = s + g;
        }
        if let Some(t) = self.tank_state(p) {
            s = s + t;
        }
        s
    }
}

/// A [`MassSample`] of composed mass properties and their inertia rate.
pub fn sample(props: &MassProperties, inertia_rate_kg_m2_s: Matrix3<f64>) -> MassSample {
    MassSample {
        mass_kg: props.mass_kg,
        cg_body_m: props.cg_m,
        inertia_kg_m2: props.inertia_cg_kg_m2,
        inertia_rate_kg_m2_s,
    }
}

impl MassModel for ComponentMass {
    #[inline]
    fn mass_at(&self, _t_s: f64, _states: &[f64], propulsion: &PropulsionSample) -> MassSample {
        let p = match propulsion.propellant {
            Some(p) => p,
            None => self.drained_state(propulsion.propellant_mass_kg, propulsion.mass_flow_kg_s),
        };
        let s = self.state(&p);
        sample(&s.props, s.inertia_rate_kg_m2_s)
    }
}
