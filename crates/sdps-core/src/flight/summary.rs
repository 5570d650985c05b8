//! The summary of a flight: the numbers a designer reads first.

use serde::Serialize;

/// Why a flight ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// Reached the ground (the launch elevation).
    Impact,
    /// Reached the maximum simulated time.
    MaxTime,
    /// Never left the rail: at rest at its foot with the motor burnt out (thrust
    /// below weight, no thrust), or at the maximum time.
    StayedOnRail,
    /// Moved up the rail, then slid back to its foot (the motor burnt out on the rail).
    FellBackOnRail,
    /// The numerical solution failed (the message says why); the partial history is kept.
    Failed(String),
}

impl EndReason {
    pub fn describe(&self) -> String {
        match self {
            EndReason::Impact => "ground impact".into(),
            EndReason::MaxTime => "maximum time reached".into(),
            EndReason::StayedOnRail => "the vehicle never left the rail".into(),
            EndReason::FellBackOnRail => "the vehicle fell back on the rail".into(),
            EndReason::Failed(m) => format!("failed: {m}"),
        }
    }
}

/// A parachute deployment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Deployment {
    pub name: String,
    pub time_s: f64,
    pub altitude_agl_m: f64,
    pub speed_m_s: f64,
}

/// A doubtful aspect of a flight's result (see [`super::warnings`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightWarning {
    /// A stable code (one of [`super::warnings::WARNING_CODES`]).
    pub code: String,
    pub message: String,
    /// The time it refers to, s (None for the whole flight or the case).
    pub time_s: Option<f64>,
}

/// A recorded event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    pub name: String,
    pub time_s: f64,
    pub altitude_agl_m: f64,
}

/// Words for where a family of aerodynamic coefficients came from ([`AeroSources`]).
pub const SOURCE_TABLE: &str = "table";
pub const SOURCE_COMPONENTS: &str = "estimated from the components";
pub const SOURCE_GEOMETRY: &str = "estimated from aerodynamics.geometry";
pub const SOURCE_CONSTANT: &str = "constant";
pub const SOURCE_NONE: &str = "none";

/// Which aerodynamics a flight flew: one word for the whole (`table`,
/// `estimated`, `mixed` or `constant`), the table file when there is one, and
/// the source of each family of coefficients (`SOURCE_*`).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct AeroSources {
    pub kind: String,
    pub table: Option<String>,
    /// The axial force (drag at zero incidence).
    pub drag: String,
    pub normal_force: String,
    pub centre_of_pressure: String,
    /// The damping derivatives Clp, Cmq, Cnr (one word, or one per derivative).
    pub damping: String,
}

/// The flight summary. Quantities that did not occur (no rail, no motor, no
/// impact within the time) are `None`.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Summary {
    pub name: String,
    /// When the vehicle leaves the rail (its aft guide, or its aft end on a rail
    /// without guides) and its speed along the rail then.
    pub rail_exit_time_s: Option<f64>,
    pub rail_exit_speed_m_s: Option<f64>,
    /// When the forward rail guide leaves the rail and the speed then (a rail
    /// with guides only; the tip-off runs from here to the rail exit).
    pub fore_guide_exit_time_s: Option<f64>,
    pub fore_guide_exit_speed_m_s: Option<f64>,
    /// Pitch and yaw rate relative to the Earth, sqrt(q^2 + r^2), at the end of
    /// the tip-off (the rail exit, or a slide back to the forward guide), deg/s.
    pub tip_off_rate_deg_s: Option<f64>,
    /// Angle the body axis turned through during the tip-off, deg.
    pub tip_off_attitude_change_deg: Option<f64>,
    pub burnout_time_s: Option<f64>,
    pub burnout_speed_m_s: Option<f64>,
    pub burnout_altitude_agl_m: Option<f64>,
    pub burnout_mach: Option<f64>,
    /// Liquid runout of a hybrid motor's N2O tank, s.
    pub liquid_runout_time_s: Option<f64>,
    /// Impulse a hybrid motor delivered over the flight, N s.
    pub total_impulse_ns: Option<f64>,
    pub max_mach: f64,
    pub max_mach_time_s: f64,
    pub max_speed_m_s: f64,
    pub max_dynamic_pressure_pa: f64,
    pub max_acceleration_m_s2: f64,
    /// Extremes of the state over the flight (sampled at the integrator's steps):
    /// the total angle of attack in free flight, deg, the largest body rates
    /// |p|, |q|, |r|, deg/s, and the largest horizontal distance from the pad, m.
    pub max_angle_of_attack_deg: f64,
    pub max_roll_rate_deg_s: f64,
    pub max_pitch_rate_deg_s: f64,
    pub max_yaw_rate_deg_s: f64,
    pub max_horizontal_distance_m: f64,
    pub apogee_time_s: Option<f64>,
    pub apogee_agl_m: Option<f64>,
    pub apogee_msl_m: Option<f64>,
    pub apogee_latitude_deg: Option<f64>,
    pub apogee_longitude_deg: Option<f64>,
    pub deployments: Vec<Deployment>,
    pub impact_time_s: Option<f64>,
    pub impact_latitude_deg: Option<f64>,
    pub impact_longitude_deg: Option<f64>,
    pub impact_north_m: Option<f64>,
    pub impact_east_m: Option<f64>,
    pub impact_distance_m: Option<f64>,
    pub impact_bearing_deg: Option<f64>,
    pub impact_speed_m_s: Option<f64>,
    pub under_canopy_at_end: bool,
    pub flight_time_s: f64,
    /// Time spent outside the aerodynamic table (Mach, alpha or beta clamped at its edge), s.
    pub time_outside_aero_table_s: f64,
    pub end_reason: String,
    /// The aerodynamics flown.
    pub aerodynamics: AeroSources,
    /// Static margin (CP - CG) / reference diameter when the vehicle leaves the rail, cal.
    pub static_margin_at_rail_exit_cal: Option<f64>,
    /// Smallest and largest static margin over the powered ascent after the rail, cal.
    pub static_margin_min_powered_cal: Option<f64>,
    pub static_margin_max_powered_cal: Option<f64>,
    /// Defaults the flight assumed where the case was silent, one line each.
    pub assumed_defaults: Vec<String>,
    /// What is physically doubtful about the result, from the case and the flight.
    pub warnings: Vec<FlightWarning>,
    pub steps: u64,
    pub evaluations: u64,
}
