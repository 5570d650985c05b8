//! The per-flight table: one row per sample with its index, the values set,
//! the failures, the status, the outcomes and the count of each warning code
//! (`warn.<code>`). Missing outcomes (no impact, a failed sample) are NaN.

use super::runner::{Plan, SampleResult};
use crate::flight::warnings::WARNING_CODES;
use crate::flight::Summary;
use serde_json::Value;

/// A named column.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    F64(Vec<f64>),
    I64(Vec<i64>),
    Bool(Vec<bool>),
    Str(Vec<String>),
}

type Outcome = (&'static str, fn(&Summary) -> Option<f64>);

/// The outcome columns, from a flight's summary.
pub const OUTCOMES: &[Outcome] = &[
    ("apogee_agl_m", |s| s.apogee_agl_m),
    ("apogee_msl_m", |s| s.apogee_msl_m),
    ("apogee_time_s", |s| s.apogee_time_s),
    ("max_mach", |s| Some(s.max_mach)),
    ("max_speed_m_s", |s| Some(s.max_speed_m_s)),
    ("max_dynamic_pressure_pa", |s| Some(s.max_dynamic_pressure_pa)),
    ("max_acceleration_m_s2", |s| Some(s.max_acceleration_m_s2)),
    ("burnout_time_s", |s| s.burnout_time_s),
    ("burnout_speed_m_s", |s| s.burnout_speed_m_s),
    ("burnout_altitude_agl_m", |s| s.burnout_altitude_agl_m),
    ("rail_exit_time_s", |s| s.rail_exit_time_s),
    ("rail_exit_speed_m_s", |s| s.rail_exit_speed_m_s),
    ("impact_latitude_deg", |s| s.impact_latitude_deg),
    ("impact_longitude_deg", |s| s.impact_longitude_deg),
    ("impact_east_m", |s| s.impact_east_m),
    ("impact_north_m", |s| s.impact_north_m),
    ("impact_distance_m", |s| s.impact_distance_m),
    ("impact_bearing_deg", |s| s.impact_bearing_deg),
    ("impact_speed_m_s", |s| s.impact_speed_m_s),
    ("flight_time_s", |s| Some(s.flight_time_s)),
    ("max_angle_of_attack_deg", |s| Some(s.max_angle_of_attack_deg)),
    ("max_roll_rate_deg_s", |s| Some(s.max_roll_rate_deg_s)),
    ("max_pitch_rate_deg_s", |s| Some(s.max_pitch_rate_deg_s)),
    ("max_yaw_rate_deg_s", |s| Some(s.max_yaw_rate_deg_s)),
    ("max_horizontal_distance_m", |s| Some(s.max_horizontal_distance_m)),
];

/// The outcome columns of a dropped stage (its apogee and landing point).
pub const BODY_OUTCOMES: &[Outcome] = &[
    ("apogee_agl_m", |s| s.apogee_agl_m),
    ("impact_latitude_deg", |s| s.impact_latitude_deg),
    ("impact_longitude_deg", |s| s.impact_longitude_deg),
    ("impact_east_m", |s| s.impact_east_m),
    ("impact_north_m", |s| s.impact_north_m),
    ("impact_distance_m", |s| s.impact_distance_m),
    ("impact_speed_m_s", |s| s.impact_speed_m_s),
];

/// The table of `results` (in their order) for `plan`.
pub fn table(plan: &Plan, results: &[SampleResult]) -> Vec<(String, Column)> {
    let mut cols = Vec::new();
    cols.push((
        "sample".to_string(),
        Column::I64(results.iter().map(|r| r.index as i64).collect()),
    ));
    for (j, name) in plan.input_names().into_iter().enumerate() {
        let values: Vec<&Value> = results.iter().map(|r| &r.draw.inputs[j]).collect();
        let column = if values.iter().all(|v| v.is_number()) {
            Column::F64(values.iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect())
        } else {
            Column::Str(
                values
                    .iter()
                    .map(|v| match v {
                        Value::String(s) => s.clone(),
                        other => other.to_string(),
                    })
                    .collect(),
            )
        };
        cols.push((name, column));
    }
    for (j, name) in plan.failure_names.iter().enumerate() {
        cols.push((
            format!("fail.{name}"),
            Column::Bool(results.iter().map(|r| r.draw.failed[j]).collect()),
        ));
    }
    if plan.has_burn_fraction() {
        cols.push((
            "burn_fraction".into(),
            Column::F64(
                results
                    .iter()
                    .map(|r| r.draw.burn_fraction.unwrap_or(f64::NAN))
                    .collect(),
            ),
        ));
    }
    cols.push((
        "status".into(),
        Column::Str(results.iter().map(|r| r.status.name().to_string()).collect()),
    ));
    cols.push((
        "reason".into(),
        Column::Str(results.iter().map(|r| r.reason.clone()).collect()),
    ));
    for (name, get) in OUTCOMES {
        cols.push((
            name.to_string(),
            Column::F64(
                results
                    .iter()
                    .map(|r| r.summary.as_ref().and_then(get).unwrap_or(f64::NAN))
                    .collect(),
            ),
        ));
    }
    cols.push((
        "under_canopy".into(),
        Column::Bool(
            results
                .iter()
                .map(|r| r.summary.as_ref().is_some_and(|s| s.under_canopy_at_end))
                .collect(),
        ),
    ));
    // A staged vehicle's dropped stages: their landing columns, `<stage>.<outcome>`.
    for (k, body) in plan.body_names.iter().enumerate() {
        for (name, get) in BODY_OUTCOMES {
            cols.push((
                format!("{body}.{name}"),
                Column::F64(
                    results
                        .iter()
                        .map(|r| {
                            r.bodies
                                .get(k)
                                .and_then(Option::as_ref)
                                .and_then(get)
                                .unwrap_or(f64::NAN)
                        })
                        .collect(),
                ),
            ));
        }
        cols.push((
            format!("{body}.under_canopy"),
            Column::Bool(
                results
                    .iter()
                    .map(|r| {
                        r.bodies
                            .get(k)
                            .and_then(Option::as_ref)
                            .is_some_and(|s| s.under_canopy_at_end)
                    })
                    .collect(),
            ),
        ));
    }
    // How often each warning was given in each flight (see flight::warnings).
    for code in WARNING_CODES {
        cols.push((
            format!("warn.{code}"),
            Column::I64(
                results
                    .iter()
                    .map(|r| {
                        r.summary
                            .as_ref()
                            .map_or(0, |s| s.warnings.iter().filter(|w| w.code == code).count() as i64)
                    })
                    .collect(),
            ),
        ));
    }
    cols.push((
        "steps".into(),
        Column::I64(
            results
                .iter()
                .map(|r| r.summary.as_ref().map_or(0, |s| s.steps as i64))
                .collect(),
        ),
    ));
    cols
}
