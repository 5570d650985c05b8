//! The case file: one serde struct per section, `deny_unknown_fields`
//! everywhere, so the schema is owned here once. A case is read from TOML (or
//! JSON, which is how Python passes a dict), then checked by [`Case::validate`],
//! which names the key path, the value and what was expected for every mistake.
//!
//! This room holds the types, the parsing, the checks of values that need
//! nothing but the case ([`check`]) and the quantities derived from it alone
//! ([`derived`]). It builds no model and reads no file but the case itself:
//! that is [`crate::build`]'s job (which also owns [`Case::from_path`] and
//! [`Case::validate`], because some checks convert components and motor sections).
//!
//! Angles in case files are in degrees and say so in the key; everything else
//! is SI. Relative file paths are resolved against the case file's folder.

pub mod bounds;
pub mod check;
pub mod derived;
pub mod montecarlo;
pub mod motor;
pub mod stages;
pub mod vehicle;

use crate::env::GravityModel;
use crate::error::{SdpsError, SdpsResult};
use crate::integrate::IntegratorKind;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A complete case: where, in what air, which vehicle, how to simulate.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// A name for reports.
    #[serde(default = "default_name")]
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    pub launch: LaunchConfig,
    /// Start in free flight from a given state instead of on the rail
    /// (verification cases, air starts).
    #[serde(default)]
    pub initial: Option<InitialConfig>,
    #[serde(default)]
    pub environment: EnvironmentConfig,
    pub vehicle: VehicleConfig,
    #[serde(default)]
    pub aerodynamics: AeroConfig,
    #[serde(default)]
    pub motor: MotorConfig,
    /// More motors of the upper stage, each a thrust curve (or constant
    /// thrust) with its own place, copies and ignition: a cluster of
    /// different motors, motors lit in the air ([`cluster`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub motors: Vec<MotorConfig>,
    #[serde(default)]
    pub recovery: RecoveryConfig,
    /// Lower stages, in the order they separate (the first burns from the
    /// pad); each flies on to its own landing point ([`stages`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stages: Vec<stages::StageConfig>,
    #[serde(default)]
    pub simulation: SimulationConfig,
    /// Monte Carlo dispersion settings (`sdps montecarlo`); a single flight ignores them.
    #[serde(default)]
    pub montecarlo: Option<montecarlo::MonteCarloConfig>,
    /// A design study (`sdps optimize`: design variables, objectives, constraints), read and
    /// checked by the Python package (docs/optimize.md); kept as written, a flight ignores it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimize: Option<serde_json::Value>,
    /// Folder that relative file paths refer to (the case file's folder).
    #[serde(skip)]
    #[schemars(skip)]
    pub base_dir: PathBuf,
}

fn default_name() -> String {
    "unnamed case".to_string()
}

/// The launch site and the rail.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LaunchConfig {
    /// Geodetic latitude of the pad, deg (north positive).
    pub latitude_deg: f64,
    /// Longitude of the pad, deg (east positive).
    pub longitude_deg: f64,
    /// Height of the pad above the ellipsoid (or sphere), m. The ground is at this height.
    #[serde(default)]
    pub elevation_m: f64,
    /// Launch date and time (ISO 8601), for reports only.
    #[serde(default)]
    pub datetime: Option<String>,
    #[serde(default)]
    pub rail: Option<RailConfig>,
}

/// The launch rail: the vehicle slides along it until its aft end leaves the
/// rail, or, given the rail guides' stations, until the forward guide leaves,
/// then pivots about the aft guide until that one leaves (the tip-off;
/// docs/models/launch-rail.md).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RailConfig {
    /// Without guide stations: the travel along the rail until the vehicle is
    /// free, m. With them: the rail's length from its foot, where the
    /// vehicle's aft end rests, m.
    pub length_m: f64,
    /// Rail elevation above the horizontal, deg (90 = vertical).
    pub elevation_deg: f64,
    /// Direction the rail points, deg clockwise from true north.
    #[serde(default)]
    pub azimuth_deg: f64,
    /// Station of the forward rail guide (a button, or a lug's forward end), m
    /// aft of the nose tip; given with `aft_guide_station_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fore_guide_station_m: Option<f64>,
    /// Station of the aft rail guide (a button, or a lug's aft end), m aft of
    /// the nose tip: aft of the forward guide, at most the vehicle's aft end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aft_guide_station_m: Option<f64>,
}

/// A free-flight initial state.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InitialConfig {
    /// Height above the reference surface, m (default: the launch elevation).
    #[serde(default)]
    pub altitude_m: Option<f64>,
    /// Velocity relative to the Earth in local north, east, down, m/s.
    #[serde(default)]
    pub velocity_ned_m_s: [f64; 3],
    /// Attitude as 3-2-1 Euler angles [yaw, pitch, roll] relative to local NED, deg.
    #[serde(default)]
    pub euler_deg: [f64; 3],
    /// Body angular rates [p, q, r] relative to the inertial frame, deg/s.
    #[serde(default)]
    pub body_rates_deg_s: [f64; 3],
}

/// The Earth model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum EarthKind {
    /// The WGS 84 ellipsoid.
    #[default]
    Wgs84,
    /// A sphere of `environment.sphere_radius_m`.
    Sphere,
    /// A flat, non-rotating Earth (for comparisons with flat-Earth tools).
    Flat,
}

/// Atmosphere, gravity, Earth and wind.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentConfig {
    #[serde(default)]
    pub atmosphere: AtmosphereConfig,
    /// "j2" (default), "normal", "spherical" or "constant".
    #[serde(default)]
    pub gravity: GravityModel,
    /// "wgs84" (default), "sphere" or "flat".
    #[serde(default)]
    pub earth: EarthKind,
    /// Whether the (round) Earth rotates, at 7.292115e-5 rad/s.
    #[serde(default = "yes")]
    pub earth_rotation: bool,
    /// Radius of the spherical Earth, m (default 6371008.8, the IUGG mean radius).
    #[serde(default)]
    pub sphere_radius_m: Option<f64>,
    #[serde(default)]
    pub wind: WindConfig,
    /// A weather file for the wind and the atmosphere (instead of `wind`).
    #[serde(default)]
    pub weather: Option<WeatherConfig>,
    /// Dryden or von Karman turbulence and a 1-cosine gust added to the wind.
    #[serde(default)]
    pub turbulence: Option<crate::env::TurbulenceConfig>,
}

/// A weather file: an ERA5 or GFS reanalysis or forecast (netCDF, GRIB) or a
/// radiosonde ascent (University of Wyoming or IGRA text). The Python package
/// (`sdps run`, `sdps.load_case`) reads it, interpolates it to the launch site
/// (bilinear) and time (linear) and writes the profile CSVs listed in
/// `profiles`; the core flies profile `member` as a sounding (wind,
/// temperature, pressure; the US 1976 atmosphere continued above its top).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WeatherConfig {
    /// The weather file (relative to the case file).
    pub file: String,
    /// Launch time, ISO 8601 UTC ("2020-02-22T13:00:00Z"); default: the file's only time.
    #[serde(default)]
    pub time: Option<String>,
    /// An ensemble of profiles for Monte Carlo: "members" (every member of a
    /// forecast ensemble at `time`) or "times" (every time of the file, of
    /// `month` and at `hour_utc` when given: all days of a month of a reanalysis).
    #[serde(default)]
    pub ensemble: Option<String>,
    /// With ensemble = "times": only the times of this month (1 to 12).
    #[serde(default)]
    pub month: Option<u32>,
    /// With ensemble = "times": only the times at this hour, UTC (0 to 23).
    #[serde(default)]
    pub hour_utc: Option<u32>,
    /// The profile CSVs made from the file (written by the Python package).
    #[serde(default)]
    pub profiles: Vec<String>,
    /// Which profile to fly: a 0-based index into `profiles`, floored (so Monte
    /// Carlo can draw it uniformly from [0, n)); default 0.
    #[serde(default)]
    pub member: Option<f64>,
    /// Multiplies the profile's wind speeds (a perturbation for Monte Carlo).
    #[serde(default = "one")]
    pub wind_scale: f64,
    /// Turns the profile's wind directions clockwise, deg (a perturbation for Monte Carlo).
    #[serde(default)]
    pub wind_rotation_deg: f64,
}

impl Default for EnvironmentConfig {
    fn default() -> Self {
        EnvironmentConfig {
            atmosphere: AtmosphereConfig::default(),
            gravity: GravityModel::default(),
            earth: EarthKind::default(),
            earth_rotation: true,
            sphere_radius_m: None,
            wind: WindConfig::default(),
            weather: None,
            turbulence: None,
        }
    }
}

fn yes() -> bool {
    true
}

/// The standard atmosphere with optional launch-day offsets.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereConfig {
    /// Only "us1976" (the US Standard Atmosphere 1976).
    #[serde(default)]
    pub model: AtmosphereModel,
    /// Sea-level temperature minus 288.15 K, K.
    #[serde(default)]
    pub temperature_offset_k: f64,
    /// Sea-level pressure, Pa (default 101325).
    #[serde(default)]
    pub sea_level_pressure_pa: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
pub enum AtmosphereModel {
    #[default]
    #[serde(rename = "us1976")]
    Us1976,
}

/// The wind: calm when empty. Give one of: a constant (`speed_m_s`, `from_deg`),
/// a `profile`, a `sounding` file, or a power law (`speed_m_s` at
/// `reference_height_m` with `exponent`, from `from_deg`).
/// Directions are meteorological: where the wind comes FROM, deg from north.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    #[serde(default)]
    pub speed_m_s: Option<f64>,
    #[serde(default)]
    pub from_deg: Option<f64>,
    /// Rows of [altitude_m (MSL), speed_m_s, from_deg].
    #[serde(default)]
    pub profile: Option<Vec<[f64; 3]>>,
    /// A sounding CSV (altitude_m,speed_m_s,from_deg[,temperature_k,pressure_pa]);
    /// temperature and pressure, when present, replace the standard atmosphere.
    #[serde(default)]
    pub sounding: Option<String>,
    /// Power law: height above ground where `speed_m_s` applies, m.
    #[serde(default)]
    pub reference_height_m: Option<f64>,
    /// Power law exponent (1/7 over open land).
    #[serde(default)]
    pub exponent: Option<f64>,
}

/// The vehicle: reference dimensions, and its mass properties either built
/// from `[[vehicle.components]]` (see `ComponentConfig`) or given directly
/// as `[vehicle.mass]` (exactly one of the two).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleConfig {
    /// Reference (maximum body) diameter, m; the reference area is pi d^2 / 4.
    #[serde(default)]
    pub reference_diameter_m: Option<f64>,
    /// Reference area, m^2 (instead of the diameter).
    #[serde(default)]
    pub reference_area_m2: Option<f64>,
    /// Overall length, m (for reports and rail exit).
    #[serde(default)]
    pub length_m: Option<f64>,
    /// Mass properties of the vehicle without propellant, given directly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<MassConfig>,
    /// The vehicle as an ordered list of components (nose, tubes, fins, point
    /// masses, propellant parts ...), stations in m aft of the nose tip.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub components: Vec<vehicle::ComponentConfig>,
    /// Pod sets: bodies beside the main body, made of the components that name them in `pod`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pods: Vec<vehicle::PodSetConfig>,
    /// Extra or replaced materials for the components: name = density in kg/m^3.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub materials: std::collections::BTreeMap<String, f64>,
}

/// Mass properties given directly.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MassConfig {
    pub mass_kg: f64,
    /// Centre of mass, m aft of the nose tip.
    #[serde(default)]
    pub cg_station_m: f64,
    /// Moments of inertia about the CG [Ixx (roll), Iyy (pitch), Izz (yaw)], kg m^2.
    pub inertia_kg_m2: [f64; 3],
    /// Products of inertia about the CG [Ixy, Ixz, Iyz] = [F, E, D] of the paper
    /// (Ixy = integral of x y dm), kg m^2.
    #[serde(default)]
    pub products_of_inertia_kg_m2: [f64; 3],
}

/// Aerodynamics: a coefficient table, a geometry to estimate one from, or constant coefficients.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroConfig {
    /// A coefficient table: sdps CSV, a RASAero II export, or a headerless Mach,CD
    /// curve (see docs/models/aerodynamics.md). With `power_on_table`, the power-off set.
    #[serde(default)]
    pub table: Option<String>,
    /// The power-on set (same formats), blended with `table` by the motor's thrust fraction.
    #[serde(default)]
    pub power_on_table: Option<String>,
    /// The outer geometry: the table is then estimated from it (`sdps aero` writes it).
    #[serde(default)]
    pub geometry: Option<crate::aero::AeroGeometry>,
    /// Altitude whose air sets the Reynolds number of the estimated table, m.
    #[serde(default)]
    pub estimate_altitude_m: f64,
    /// Constant drag coefficient (when no table is given).
    #[serde(default)]
    pub cd: Option<f64>,
    /// Normal-force (lift) slope, per rad.
    #[serde(default)]
    pub cn_alpha_per_rad: Option<f64>,
    /// Centre of pressure, m aft of the nose tip.
    #[serde(default)]
    pub cp_station_m: Option<f64>,
    /// Roll, pitch and yaw damping derivatives (Clp, Cmq, Cnr), per rad.
    #[serde(default)]
    pub clp: Option<f64>,
    #[serde(default)]
    pub cmq: Option<f64>,
    #[serde(default)]
    pub cnr: Option<f64>,
    /// Station of the point the table's rate derivatives (cmq, cnr, cn_q, cy_r and
    /// the constants cmq, cnr) are about, m aft of the nose tip: the flight moves
    /// them to the current CG (docs/models/aero-rates.md). Default: they are taken
    /// about the current CG as they are.
    #[serde(default)]
    pub damping_reference_m: Option<f64>,
    /// Reference lengths for roll, pitch and yaw moments, m (default: the reference diameter).
    #[serde(default)]
    pub reference_lengths_m: Option<[f64; 3]>,
    #[serde(default)]
    pub scale: AeroScale,
}

/// Per-flight factors on the coefficient families (perturbed by Monte Carlo).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroScale {
    #[serde(default = "one")]
    pub cd: f64,
    /// Normal and side force.
    #[serde(default = "one")]
    pub cn: f64,
    /// Static moments (through the centre of pressure).
    #[serde(default = "one")]
    pub cm: f64,
    /// Damping derivatives.
    #[serde(default = "one")]
    pub damping: f64,
}

impl Default for AeroScale {
    fn default() -> Self {
        AeroScale {
            cd: 1.0,
            cn: 1.0,
            cm: 1.0,
            damping: 1.0,
        }
    }
}

fn one() -> f64 {
    1.0
}

/// Kinds of motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MotorKind {
    /// No motor (a glider or a check case).
    #[default]
    None,
    /// Constant thrust for a duration.
    ConstantThrust,
    /// A thrust curve from a file (.eng, .rse or CSV time_s,thrust_n).
    Curve,
    /// The coupled N2O hybrid model: `[motor.tank]`, `[motor.injector]`,
    /// `[motor.grain]`, `[motor.nozzle]` (see examples/phoenix-hybrid.toml).
    Hybrid,
}

/// The motor.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorConfig {
    #[serde(default)]
    pub kind: MotorKind,
    /// Constant thrust, N.
    #[serde(default)]
    pub thrust_n: Option<f64>,
    /// Burn time of the constant thrust, s.
    #[serde(default)]
    pub burn_time_s: Option<f64>,
    /// Thrust-curve file.
    #[serde(default)]
    pub file: Option<String>,
    /// Which motor of a file holding several (default: the first); without a
    /// `file`, a motor of the motor database ("AeroTech J570W", `sdps motors search`).
    #[serde(default)]
    pub designation: Option<String>,
    /// Propellant mass, kg (or give oxidizer and fuel separately).
    #[serde(default)]
    pub propellant_mass_kg: Option<f64>,
    #[serde(default)]
    pub oxidizer_mass_kg: Option<f64>,
    #[serde(default)]
    pub fuel_mass_kg: Option<f64>,
    /// Centre of mass of the propellant, m aft of the nose tip (a curve
    /// motor: default the motor's middle).
    #[serde(default)]
    pub propellant_cg_station_m: Option<f64>,
    /// A curve motor's hardware (case, closures, nozzle), kg, added to the
    /// vehicle at the motor (default: the curve file's loaded mass less its
    /// propellant; 0 when the vehicle's mass already includes the motor case).
    #[serde(default)]
    pub hardware_mass_kg: Option<f64>,
    /// A curve motor's length, m (default: the curve file's).
    #[serde(default)]
    pub length_m: Option<f64>,
    /// Nozzle exit, m aft of the nose tip (default: the vehicle's length).
    #[serde(default)]
    pub nozzle_exit_station_m: Option<f64>,
    /// Ignition time after the start of the simulation (or after the
    /// separation of the stage below, with `ignition_after = "separation"`), s.
    #[serde(default)]
    pub ignition_time_s: f64,
    /// What `ignition_time_s` counts from: the launch, the separation of
    /// the stage below (a staged case's upper motors), the burnout of another
    /// motor of the stage, or an altitude.
    #[serde(default)]
    pub ignition_after: stages::IgnitionAfter,
    /// With `ignition_after = "burnout"`: the motor whose burnout lights this
    /// one (the `name` of one of the stage's `motors`; default the stage's `motor`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ignition_after_motor: Option<String>,
    /// With `ignition_after = "altitude"`: lit `ignition_time_s` after climbing
    /// through this height above the pad, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ignition_altitude_m: Option<f64>,
    /// A name for the motor in events, failures and results (an entry of
    /// `motors`; default "motor2", "motor3", ... in order; the stage's `motor` is "motor").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Identical copies of this motor, evenly spaced on a ring of
    /// `radial_offset_m` about the body axis (a cluster), default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
    /// Distance of each copy's axis from the body axis, m (default 0: on the axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radial_offset_m: Option<f64>,
    /// Angle of the first copy about the body axis, from body +y toward +z, deg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// Thrust misalignment [pitch, yaw], deg.
    #[serde(default)]
    pub misalignment_deg: [f64; 2],
    /// Hybrid motor: the N2O run tank.
    #[serde(default)]
    pub tank: Option<motor::TankSection>,
    /// Hybrid motor: the injector.
    #[serde(default)]
    pub injector: Option<motor::InjectorSection>,
    /// Hybrid motor: the fuel grain.
    #[serde(default)]
    pub grain: Option<motor::GrainSection>,
    /// Hybrid motor: the nozzle.
    #[serde(default)]
    pub nozzle: Option<motor::NozzleSection>,
    /// Hybrid motor: delivered / ideal c* (default 0.95).
    #[serde(default)]
    pub c_star_efficiency: Option<f64>,
}

impl MotorKind {
    /// The name written in the case file.
    pub fn name(self) -> &'static str {
        match self {
            MotorKind::None => "none",
            MotorKind::ConstantThrust => "constant_thrust",
            MotorKind::Curve => "curve",
            MotorKind::Hybrid => "hybrid",
        }
    }
}

/// The motors of a stage's set in order, as (group, label): the stage's
/// `motor` is the group "motor", each entry of `motors` its `name` (default
/// "motor2", "motor3", ...); the copies of a group of `count` > 1 are
/// labelled "<group>_1" .. "<group>_<count>", a single copy by its group.
pub fn motor_labels(motor: &MotorConfig, motors: &[MotorConfig]) -> Vec<(String, String)> {
    let groups = std::iter::once(("motor".to_string(), motor))
        .chain(motors.iter().enumerate().map(|(i, m)| (motor_group_name(i, m), m)));
    let mut out = Vec::new();
    for (group, m) in groups {
        let n = m.copies();
        for j in 0..n {
            let label = if n == 1 {
                group.clone()
            } else {
                format!("{group}_{}", j + 1)
            };
            out.push((group.clone(), label));
        }
    }
    out
}

/// The name of entry `i` of a stage's `motors`: its `name`, default "motor2", "motor3", ...
pub fn motor_group_name(i: usize, m: &MotorConfig) -> String {
    m.name.clone().unwrap_or_else(|| format!("motor{}", i + 2))
}

impl MotorConfig {
    /// The identical copies of this motor (`count`, default 1).
    pub fn copies(&self) -> u32 {
        self.count.unwrap_or(1)
    }

    /// Whether this motor alone is one motor on the axis lit by time: the
    /// single-motor model, not a set of motors.
    pub fn is_single_on_axis(&self) -> bool {
        self.copies() == 1
            && self.radial_offset_m.unwrap_or(0.0) == 0.0
            && matches!(
                self.ignition_after,
                stages::IgnitionAfter::Launch | stages::IgnitionAfter::Separation
            )
    }

    /// The keys of a thrust-curve or constant-thrust motor's propellant and
    /// thrust, with whether each is given (for the checks of which kind uses which).
    pub fn given_curve_keys(&self) -> [(&'static str, bool); 8] {
        [
            ("thrust_n", self.thrust_n.is_some()),
            ("burn_time_s", self.burn_time_s.is_some()),
            ("file", self.file.is_some()),
            ("designation", self.designation.is_some()),
            ("propellant_mass_kg", self.propellant_mass_kg.is_some()),
            ("oxidizer_mass_kg", self.oxidizer_mass_kg.is_some()),
            ("fuel_mass_kg", self.fuel_mass_kg.is_some()),
            ("propellant_cg_station_m", self.propellant_cg_station_m.is_some()),
        ]
    }
}

/// Recovery devices.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RecoveryConfig {
    #[serde(default)]
    pub parachutes: Vec<ParachuteConfig>,
}

/// What deploys a parachute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Trigger {
    /// `delay_s` after apogee.
    #[default]
    Apogee,
    /// On descent through `altitude_m` above the ground (plus `delay_s`).
    Altitude,
    /// At `time_s` after the start (plus `delay_s`).
    Time,
}

/// A parachute: Cd and diameter, or CdS directly.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParachuteConfig {
    pub name: String,
    #[serde(default)]
    pub cd: Option<f64>,
    #[serde(default)]
    pub diameter_m: Option<f64>,
    /// Drag area Cd * S, m^2 (instead of cd and diameter_m).
    #[serde(default)]
    pub cds_m2: Option<f64>,
    /// Side-force coefficient of the canopy (on the same area), acting across the relative wind.
    #[serde(default)]
    pub cy: f64,
    #[serde(default)]
    pub trigger: Trigger,
    #[serde(default)]
    pub delay_s: f64,
    /// Deployment altitude above the ground for `trigger = "altitude"`, m.
    #[serde(default)]
    pub altitude_m: Option<f64>,
    /// Deployment time for `trigger = "time"`, s.
    #[serde(default)]
    pub time_s: Option<f64>,
}

/// When a flight ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StopCondition {
    /// At ground impact (the launch elevation) or the maximum time.
    #[default]
    Ground,
    /// Only at the maximum time (verification cases).
    MaxTime,
}

/// Numerical settings.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// "ros34pw2" (default: the Rosenbrock-W method, adaptive, not held by the
    /// weathercock oscillation's stability limit), "dopri45" (adaptive,
    /// explicit), "rk4" or "euler" (fixed step).
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Step of the fixed-step methods (initial step of the adaptive one), s.
    #[serde(default = "default_step")]
    pub step_s: f64,
    /// Relative and absolute error tolerances of the adaptive methods. The
    /// defaults (1e-6, 1e-4) hold apogee, impact point and maximum Mach within
    /// 0.01 % of the converged answer (docs/validation/timestep-study.md).
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// Largest step of the adaptive method, s.
    #[serde(default = "default_max_step")]
    pub max_step_s: f64,
    #[serde(default = "default_max_time")]
    pub max_time_s: f64,
    /// Spacing of the recorded history, s (0: every integrator step).
    #[serde(default = "default_output_step")]
    pub output_step_s: f64,
    /// Take the aerodynamic angles as zero for this long after launch, s (the paper's start-up option).
    #[serde(default)]
    pub suppress_aero_angles_s: f64,
    /// Take the wind as zero for this long after launch, s.
    #[serde(default)]
    pub suppress_wind_s: f64,
    #[serde(default)]
    pub stop: StopCondition,
}

fn default_step() -> f64 {
    0.01
}
fn default_rtol() -> f64 {
    1e-6
}
fn default_atol() -> f64 {
    1e-4
}
/// Under the canopy the Rosenbrock method's step is set by the tolerance
/// alone, 3-10 s; 1 s held the parachute flight to 1,300 steps (395 at 10 s).
fn default_max_step() -> f64 {
    10.0
}
fn default_max_time() -> f64 {
    3600.0
}
fn default_output_step() -> f64 {
    0.1
}

impl Default for SimulationConfig {
    fn default() -> Self {
        SimulationConfig {
            integrator: IntegratorKind::default(),
            step_s: default_step(),
            rtol: default_rtol(),
            atol: default_atol(),
            max_step_s: default_max_step(),
            max_time_s: default_max_time(),
            output_step_s: default_output_step(),
            suppress_aero_angles_s: 0.0,
            suppress_wind_s: 0.0,
            stop: StopCondition::default(),
        }
    }
}

impl Case {
    /// Parses TOML text without checking its values; `base_dir` resolves
    /// relative file paths. [`Case::from_toml_str`] parses and checks.
    pub fn parse_toml_str(text: &str, base_dir: &Path) -> SdpsResult<Case> {
        let de = toml::Deserializer::new(text);
        let mut case: Case = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            let line = inner
                .span()
                .map(|s| 1 + text[..s.start.min(text.len())].matches('\n').count());
            config_error(&path, inner.message(), line)
        })?;
        case.base_dir = base_dir.to_path_buf();
        let raw: toml::Value = toml::from_str(text).map_err(|e| config_error("", e.message(), None))?;
        check_array_lengths(&case, &serde_json::to_value(&raw).unwrap_or_default())?;
        Ok(case)
    }

    /// Parses JSON text (how the Python API passes a dict) without checking its values.
    ///
    /// Like [`Case::parse_toml_str`], it refuses an array with more elements
    /// than its key takes (serde would drop the extra ones without a word).
    pub fn parse_json_str(text: &str, base_dir: &Path) -> SdpsResult<Case> {
        let mut de = serde_json::Deserializer::from_str(text);
        let mut case: Case = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            // serde_json appends " at line L column C"; keep only the message.
            let msg = inner.to_string();
            let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
            config_error(&path, &msg, None)
        })?;
        case.base_dir = base_dir.to_path_buf();
        let raw: serde_json::Value = serde_json::from_str(text).unwrap_or_default();
        check_array_lengths(&case, &raw)?;
        Ok(case)
    }

    /// Resolves a path written in the case relative to the case file's folder.
    pub fn resolve(&self, file: &str) -> PathBuf {
        let p = Path::new(file);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base_dir.join(p)
        }
    }

    /// The JSON Schema of the case file.
    pub fn json_schema() -> String {
        let schema = schemars::schema_for!(Case);
        serde_json::to_string_pretty(&schema).expect("a schema serialises")
    }
}

/// Refuses arrays of the case text that have more elements than the parsed
/// case kept: a fixed-length key (`inertia_kg_m2 = [a, b, c, d]`) would
/// otherwise drop the extra ones silently.
fn check_array_lengths(case: &Case, raw: &serde_json::Value) -> SdpsResult<()> {
    let parsed = serde_json::to_value(case).unwrap_or_default();
    walk_arrays("", raw, &parsed)
}

fn walk_arrays(path: &str, raw: &serde_json::Value, parsed: &serde_json::Value) -> SdpsResult<()> {
    use serde_json::Value;
    match (raw, parsed) {
        (Value::Object(r), Value::Object(p)) => {
            for (k, rv) in r {
                if let Some(pv) = p.get(k) {
                    let key = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk_arrays(&key, rv, pv)?;
                }
            }
            Ok(())
        }
        (Value::Array(r), Value::Array(p)) => {
            if r.len() > p.len() {
                return Err(SdpsError::Config(format!(
                    "{path}: {} elements given, the key takes {}",
                    r.len(),
                    p.len()
                )));
            }
            for (i, (rv, pv)) in r.iter().zip(p).enumerate() {
                walk_arrays(&format!("{path}[{i}]"), rv, pv)?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// One-line message for a deserialisation error: the full key path, then the reason.
fn config_error(path: &str, message: &str, line: Option<usize>) -> SdpsError {
    // One line: the TOML parser's messages may span several.
    let one_line = message.trim().lines().map(str::trim).collect::<Vec<_>>().join(": ");
    let message = one_line.as_str();
    let mut key = if path == "." { String::new() } else { path.to_string() };
    let mut reason = message.to_string();
    // serde reports a missing or unknown key at its parent; name the key itself.
    for prefix in ["missing field `", "unknown field `"] {
        if let Some(rest) = message.strip_prefix(prefix) {
            if let Some(end) = rest.find('`') {
                let field = &rest[..end];
                // serde_path_to_error already ends the path with an unknown key.
                let named = key == field || key.ends_with(&format!(".{field}"));
                if !named {
                    key = if key.is_empty() {
                        field.to_string()
                    } else {
                        format!("{key}.{field}")
                    };
                }
                reason = if prefix.starts_with("missing") {
                    "missing: this key is required".to_string()
                } else {
                    format!("unknown key{}", &rest[end + 1..])
                };
            }
        }
    }
    let at = line.map(|l| format!(" (line {l})")).unwrap_or_default();
    if key.is_empty() {
        SdpsError::Config(format!("{reason}{at}"))
    } else {
        SdpsError::Config(format!("{key}: {reason}{at}"))
    }
}
