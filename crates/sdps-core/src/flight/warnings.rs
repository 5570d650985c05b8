//! Sanity warnings: a flight that ran to its end but whose result is
//! physically doubtful says so, each warning with a stable code, a one-line
//! message and the time it refers to. The thresholds and their reasons:
//!
//! | code | when | why |
//! |---|---|---|
//! | `low_rail_exit_speed` | rail exit below 15 m/s | too slow for the fins to hold the vehicle against a crosswind; 15 m/s is the usual minimum, 30 m/s in wind |
//! | `low_static_margin` | below 1 calibre at rail exit, or later in the powered ascent | marginal stability (the CP too close to the CG) |
//! | `high_static_margin` | above 6 calibres at rail exit | overstable: it weathercocks into the wind |
//! | `high_angle_of_attack` | above 10 deg in powered flight | the aerodynamics of most tables and estimates assume small angles there; a sign of weathercocking or instability |
//! | `tumbling` | above 90 deg before apogee | the vehicle flew tail first |
//! | `fast_deployment` | a parachute opens above 50 m/s | opening shock beyond what typical recovery hardware takes |
//! | `high_acceleration` | above 30 g | beyond a typical rating of avionics and structure |
//! | `outside_aero_table` | any time outside the table | the coefficients were held at the table's edge |
//! | `large_tip_off` | the body turned more than 1 deg about the aft rail guide during the tip-off | the tip-off leaves out the body's contact with the rail: 1 deg moves the body ~14 mm at 0.8 m from the guide, more than a button's standoff, so a real body would have touched the rail (a typical tip-off turns it by a few hundredths of a degree) |
//!
//! Warnings from the case itself (no propellant, a curve whose propellant the
//! case replaces, an undamped axis, a key the motor kind does not use) are made
//! by [`crate::build`] and carried by the [`super::FlightSetup`].

use super::summary::{FlightWarning, Summary};

/// Rail-exit speed below which a warning is given, m/s.
pub const MIN_RAIL_EXIT_SPEED_M_S: f64 = 15.0;
/// Static margin at rail exit below which a warning is given, calibres.
pub const MIN_STATIC_MARGIN_CAL: f64 = 1.0;
/// Static margin at rail exit above which a warning is given, calibres.
pub const MAX_STATIC_MARGIN_CAL: f64 = 6.0;
/// Total angle of attack in powered flight above which a warning is given, deg.
pub const MAX_POWERED_ANGLE_OF_ATTACK_DEG: f64 = 10.0;
/// Total angle of attack before apogee above which the vehicle is tumbling, deg.
pub const TUMBLING_ANGLE_OF_ATTACK_DEG: f64 = 90.0;
/// Deployment speed above which a warning is given, m/s.
pub const MAX_DEPLOYMENT_SPEED_M_S: f64 = 50.0;
/// Peak acceleration above which a warning is given, in standard gravities.
pub const MAX_ACCELERATION_G: f64 = 30.0;
/// Angle the body may turn through during the tip-off before a warning, deg.
pub const MAX_TIP_OFF_ATTITUDE_CHANGE_DEG: f64 = 1.0;
/// Standard gravity, m/s^2.
const G0_M_S2: f64 = 9.80665;

/// Every warning code, in a fixed order (the Monte Carlo table has a column for each).
pub const WARNING_CODES: [&str; 13] = [
    "low_rail_exit_speed",
    "low_static_margin",
    "high_static_margin",
    "high_angle_of_attack",
    "tumbling",
    "fast_deployment",
    "high_acceleration",
    "outside_aero_table",
    "no_propellant",
    "curve_propellant_replaced",
    "undamped",
    "unused_key",
    "large_tip_off",
];

/// Extremes the runner tracks for the warnings beyond those in the summary.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tracked {
    /// Largest total angle of attack in powered free flight and when, deg and s.
    pub max_powered_aoa: Option<(f64, f64)>,
    /// Largest total angle of attack in free flight before apogee and when.
    pub max_ascent_aoa: Option<(f64, f64)>,
    /// Time of the peak acceleration, s.
    pub max_acceleration_time_s: f64,
    /// When the tip-off ended (rail exit or slide back), s.
    pub tip_off_end_time_s: Option<f64>,
}

fn warning(code: &'static str, message: String, time_s: Option<f64>) -> FlightWarning {
    FlightWarning {
        code: code.to_string(),
        message,
        time_s,
    }
}

/// The warnings of a finished flight, from its summary and the tracked extremes.
pub fn flight_warnings(s: &Summary, tracked: &Tracked) -> Vec<FlightWarning> {
    let mut out = Vec::new();
    if let (Some(v), Some(t)) = (s.rail_exit_speed_m_s, s.rail_exit_time_s) {
        if v < MIN_RAIL_EXIT_SPEED_M_S {
            out.push(warning(
                "low_rail_exit_speed",
                format!(
                    "rail exit at {v:.1} m/s, below {MIN_RAIL_EXIT_SPEED_M_S:.0} m/s: the fins may not hold the \
                     vehicle against a crosswind (a longer rail or more thrust helps)"
                ),
                Some(t),
            ));
        }
    }
    if let Some(m) = s.static_margin_at_rail_exit_cal {
        let t = s.rail_exit_time_s;
        if m < 0.0 {
            out.push(warning(
                "low_static_margin",
                format!("statically unstable at rail exit: static margin {m:.2} cal (the CP is ahead of the CG)"),
                t,
            ));
        } else if m < MIN_STATIC_MARGIN_CAL {
            out.push(warning(
                "low_static_margin",
                format!(
                    "marginally stable at rail exit: static margin {m:.2} cal, below {MIN_STATIC_MARGIN_CAL:.0} cal"
                ),
                t,
            ));
        } else if m > MAX_STATIC_MARGIN_CAL {
            out.push(warning(
                "high_static_margin",
                format!(
                    "overstable at rail exit: static margin {m:.2} cal, above {MAX_STATIC_MARGIN_CAL:.0} cal \
                     (it weathercocks into the wind)"
                ),
                t,
            ));
        }
    }
    // The margin falls as the CG moves or the Mach number changes: warn when it
    // drops below the limit later in the powered ascent too.
    let warned_at_exit = out.iter().any(|w| w.code == "low_static_margin");
    if let Some(m) = s.static_margin_min_powered_cal {
        if !warned_at_exit && m < MIN_STATIC_MARGIN_CAL {
            out.push(warning(
                "low_static_margin",
                format!(
                    "{} during the powered ascent: static margin down to {m:.2} cal",
                    if m < 0.0 {
                        "statically unstable"
                    } else {
                        "marginally stable"
                    }
                ),
                None,
            ));
        }
    }
    if let Some((aoa, t)) = tracked.max_powered_aoa {
        if aoa > MAX_POWERED_ANGLE_OF_ATTACK_DEG {
            out.push(warning(
                "high_angle_of_attack",
                format!(
                    "angle of attack {aoa:.1} deg in powered flight, above {MAX_POWERED_ANGLE_OF_ATTACK_DEG:.0} deg"
                ),
                Some(t),
            ));
        }
    }
    if let Some((aoa, t)) = tracked.max_ascent_aoa {
        if aoa > TUMBLING_ANGLE_OF_ATTACK_DEG {
            out.push(warning(
                "tumbling",
                format!("tumbling before apogee: angle of attack {aoa:.0} deg (the vehicle flew tail first)"),
                Some(t),
            ));
        }
    }
    for d in &s.deployments {
        if d.speed_m_s > MAX_DEPLOYMENT_SPEED_M_S {
            out.push(warning(
                "fast_deployment",
                format!(
                    "parachute {} opened at {:.1} m/s, above {MAX_DEPLOYMENT_SPEED_M_S:.0} m/s",
                    d.name, d.speed_m_s
                ),
                Some(d.time_s),
            ));
        }
    }
    let g = s.max_acceleration_m_s2 / G0_M_S2;
    if g > MAX_ACCELERATION_G {
        out.push(warning(
            "high_acceleration",
            format!("peak acceleration {g:.1} g, above {MAX_ACCELERATION_G:.0} g"),
            Some(tracked.max_acceleration_time_s),
        ));
    }
    if let Some(turned) = s.tip_off_attitude_change_deg {
        if turned > MAX_TIP_OFF_ATTITUDE_CHANGE_DEG {
            out.push(warning(
                "large_tip_off",
                format!(
                    "the body turned {turned:.2} deg about the aft rail guide during the tip-off, above \
                     {MAX_TIP_OFF_ATTITUDE_CHANGE_DEG:.0} deg: it would have touched the rail, which the model leaves \
                     out (more speed at the rail's end helps)"
                ),
                tracked.tip_off_end_time_s,
            ));
        }
    }
    if s.time_outside_aero_table_s > 0.0 {
        out.push(warning(
            "outside_aero_table",
            format!(
                "the flight spent {:.2} s outside its aerodynamic table (coefficients held at the table's edge); \
                 extend the table's Mach or alpha range",
                s.time_outside_aero_table_s
            ),
            None,
        ));
    }
    out
}
