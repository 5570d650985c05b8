//! The hybrid motor's sections of a case (`[motor] kind = "hybrid"`):
//! `[motor.tank]`, `[motor.injector]`, `[motor.grain]`, `[motor.nozzle]` and
//! `motor.c_star_efficiency`. Their key paths (`motor.tank.n2o_mass_kg`,
//! `motor.injector.cd`, ...) are stable names for Monte Carlo; their checks and
//! the conversion to the propulsion model's configuration are in
//! [`crate::build::motor`].
//!
//! Stations (`position_m`) are the fore ends of the tank's inside and of the
//! grain, in m aft of the nose tip, as for vehicle components.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The self-pressurised N2O run tank. Give its inside as two of `volume_m3`,
/// `inner_diameter_m`, `length_m` (a volume alone is taken as a cylinder of the
/// vehicle's reference diameter, for placing the contents).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TankSection {
    /// Internal volume, m^3.
    #[serde(default)]
    pub volume_m3: Option<f64>,
    /// Inner diameter, m.
    #[serde(default)]
    pub inner_diameter_m: Option<f64>,
    /// Inner length, m.
    #[serde(default)]
    pub length_m: Option<f64>,
    /// N2O loaded (liquid and vapour), kg.
    pub n2o_mass_kg: f64,
    /// Temperature of the saturated N2O at ignition, K (183 to 309.5 K).
    pub temperature_k: f64,
    /// Station of the fore end of the tank's inside, m aft of the nose tip.
    pub position_m: f64,
    /// Ratio of specific heats of the vapour blowdown after liquid runout.
    #[serde(default = "default_vapour_gamma")]
    pub vapour_gamma: f64,
}

fn default_vapour_gamma() -> f64 {
    crate::propulsion::tank::DEFAULT_VAPOUR_GAMMA
}

/// Two-phase flow model of the injector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum InjectorModelName {
    /// Single-phase incompressible liquid.
    Spi,
    /// Homogeneous equilibrium (isentropic flash, critical flow).
    Hem,
    /// Dyer's non-equilibrium blend of SPI and HEM (default).
    #[default]
    Dyer,
}

/// The injector plate: identical round holes.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InjectorSection {
    #[serde(default)]
    pub model: InjectorModelName,
    /// Number of holes.
    pub holes: u32,
    pub hole_diameter_m: f64,
    /// Discharge coefficient of a hole, in (0, 1].
    pub cd: f64,
}

/// Fuel of the grain (with N2O).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum FuelName {
    /// Paraffin wax: rdot = 0.155 mm/s (G in kg/(m^2 s))^0.5, 924 kg/m^3.
    Paraffin,
    /// HTPB: Doran et al. (2007), 930 kg/m^3.
    Htpb,
}

/// The fuel grain: `ports` identical cylindrical segments burning in parallel,
/// each with one circular port (one port: the usual single-port grain).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GrainSection {
    pub propellant: FuelName,
    /// Burning length, m.
    pub length_m: f64,
    /// Outer diameter of the fuel (of each segment), m.
    pub outer_diameter_m: f64,
    /// Initial port diameter, m.
    pub port_diameter_m: f64,
    #[serde(default = "one_port")]
    pub ports: u32,
    /// Station of the grain's fore end, m aft of the nose tip.
    pub position_m: f64,
    /// Override of the regression coefficient a, m/s per (kg/(m^2 s))^n.
    #[serde(default)]
    pub regression_a_si: Option<f64>,
    /// Override of the regression exponent n.
    #[serde(default)]
    pub regression_n: Option<f64>,
    /// Override of the fuel density, kg/m^3.
    #[serde(default)]
    pub density_kg_m3: Option<f64>,
}

fn one_port() -> u32 {
    1
}

/// The nozzle (conical divergence).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NozzleSection {
    pub throat_diameter_m: f64,
    pub exit_diameter_m: f64,
    /// Divergence half-angle, deg (0 for an ideal bell; thrust factor (1 + cos a)/2).
    #[serde(default = "default_half_angle")]
    pub divergence_half_angle_deg: f64,
}

fn default_half_angle() -> f64 {
    15.0
}

/// Default delivered / ideal c*.
pub const DEFAULT_C_STAR_EFFICIENCY: f64 = 0.95;
