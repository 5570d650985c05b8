//! A case's set of motors ([`MotorSet`]): the stage's `[motor]` and its
//! `[[motors]]`, each with `count` identical copies evenly spaced on a ring of
//! `radial_offset_m` about the body axis, the first at `angle_deg` from body
//! +y toward +z. Each copy is a thrust-curve (or constant-thrust) motor built
//! as the single motor of a case would be ([`super::motor`]), moved off the
//! axis: its nozzle, its hardware (a thin-walled cylinder, [`super::curve_motor`])
//! and its propellant (a point at the motor's propellant station) sit at the
//! copy's place. Per-motor keys (`propellant_mass_kg`, `hardware_mass_kg`)
//! are each copy's own.
//!
//! A case with one motor on the axis lit by time flies the single-motor model
//! (bit for bit as before sets existed); anything else flies a set.

use nalgebra::Vector3;

use super::stages::rename;
use crate::case::stages::IgnitionAfter;
use crate::case::{Case, MotorConfig, MotorKind};
use crate::dynamics::models::MAX_SET_MOTORS;
use crate::error::{SdpsError, SdpsResult};
use crate::flight::motor::Motor;
use crate::flight::motor_set::{IgnitionRule, MotorSet, SetMotor};
use crate::vehicle::{MassProperties, PropellantPart};

/// Whether the case's motors are a set (more than one motor, a motor off the
/// axis, or a motor lit by an event other than the launch or a separation).
pub fn is_motor_set(case: &Case) -> bool {
    !case.motors.is_empty() || (case.motor.kind != MotorKind::None && !case.motor.is_single_on_axis())
}

/// One entry of the set as the case gives it: its key path, its name and its keys.
struct Group<'a> {
    key: String,
    name: String,
    config: &'a MotorConfig,
}

fn groups(case: &Case) -> Vec<Group<'_>> {
    let mut out = vec![Group {
        key: "motor".into(),
        name: "motor".into(),
        config: &case.motor,
    }];
    for (i, m) in case.motors.iter().enumerate() {
        out.push(Group {
            key: format!("motors[{i}]"),
            name: crate::case::motor_group_name(i, m),
            config: m,
        });
    }
    out
}

/// The case with `config` as its only motor (for the single-motor builders).
fn single_motor_case(case: &Case, config: &MotorConfig) -> Case {
    let mut c = case.clone();
    c.motor = config.clone();
    c.motor.count = None;
    c.motor.radial_offset_m = None;
    c.motor.angle_deg = None;
    c.motor.ignition_after = IgnitionAfter::Launch;
    c.motors.clear();
    c
}

/// The offsets of a group's copies from the axis (body y, z), m.
fn copy_offsets(m: &MotorConfig) -> Vec<Vector3<f64>> {
    let n = m.copies();
    let r = m.radial_offset_m.unwrap_or(0.0);
    let a0 = m.angle_deg.unwrap_or(0.0);
    (0..n)
        .map(|j| {
            let a = (a0 + 360.0 * j as f64 / n as f64).to_radians();
            Vector3::new(0.0, r * a.cos(), r * a.sin())
        })
        .collect()
}

/// The checks of the set's keys that the single-motor checks do not make.
pub fn check_motor_set(case: &Case) -> SdpsResult<()> {
    if !case.motors.is_empty() && case.motor.kind == MotorKind::None {
        return Err(SdpsError::Config(
            "motors: more motors need the stage's own [motor] (give the first one there)".into(),
        ));
    }
    let groups = groups(case);
    let names: Vec<&str> = groups.iter().map(|g| g.name.as_str()).collect();
    let mut total = 0usize;
    for (gi, g) in groups.iter().enumerate() {
        let m = g.config;
        let key = &g.key;
        if gi > 0 && g.name.trim().is_empty() {
            return Err(SdpsError::invalid(format!("{key}.name"), "\"\"", "a non-empty name"));
        }
        if names[..gi].contains(&g.name.as_str()) {
            return Err(SdpsError::invalid(
                format!("{key}.name"),
                format!("\"{}\"", g.name),
                "a name no other motor of the stage has",
            ));
        }
        if gi > 0 && !matches!(m.kind, MotorKind::Curve | MotorKind::ConstantThrust) {
            return Err(SdpsError::invalid(
                format!("{key}.kind"),
                format!("\"{}\"", m.kind.name()),
                "\"curve\" or \"constant_thrust\" (a hybrid motor flies alone, as the stage's [motor])",
            ));
        }
        if m.count == Some(0) {
            return Err(SdpsError::invalid(format!("{key}.count"), "0", "at least 1"));
        }
        if let Some(r) = m.radial_offset_m {
            crate::error::require_non_negative(&format!("{key}.radial_offset_m"), r)?;
        }
        if m.copies() > 1 && m.radial_offset_m.unwrap_or(0.0) <= 0.0 {
            return Err(SdpsError::invalid(
                format!("{key}.radial_offset_m"),
                format!("{}", m.radial_offset_m.unwrap_or(0.0)),
                format!("> 0 m: the {} copies sit on a ring about the axis", m.copies()),
            ));
        }
        if let Some(a) = m.angle_deg {
            crate::error::require_finite(&format!("{key}.angle_deg"), a)?;
        }
        if m.kind == MotorKind::Hybrid && !m.is_single_on_axis() {
            return Err(SdpsError::Config(format!(
                "{key}.count: a hybrid motor flies alone on the axis, lit at a time or after a separation"
            )));
        }
        match m.ignition_after {
            IgnitionAfter::Burnout => {
                let of = m.ignition_after_motor.as_deref().unwrap_or("motor");
                if of == g.name {
                    return Err(SdpsError::invalid(
                        format!("{key}.ignition_after_motor"),
                        format!("\"{of}\""),
                        "another motor of the stage (a motor cannot wait on its own burnout)",
                    ));
                }
                if !names.contains(&of) {
                    return Err(SdpsError::invalid(
                        format!("{key}.ignition_after_motor"),
                        format!("\"{of}\""),
                        format!("one of the stage's motors ({})", names.join(", ")),
                    ));
                }
            }
            IgnitionAfter::Altitude => {
                let h = m.ignition_altitude_m.ok_or_else(|| {
                    SdpsError::Config(format!(
                        "{key}.ignition_altitude_m: missing: ignition_after = \"altitude\" needs the height \
                         above the pad (m)"
                    ))
                })?;
                crate::error::require_positive(&format!("{key}.ignition_altitude_m"), h)?;
            }
            _ => {}
        }
        if m.ignition_after_motor.is_some() && m.ignition_after != IgnitionAfter::Burnout {
            return Err(SdpsError::Config(format!(
                "{key}.ignition_after_motor: only used with ignition_after = \"burnout\""
            )));
        }
        if m.ignition_altitude_m.is_some() && m.ignition_after != IgnitionAfter::Altitude {
            return Err(SdpsError::Config(format!(
                "{key}.ignition_altitude_m: only used with ignition_after = \"altitude\""
            )));
        }
        if gi > 0 {
            single_motor_case(case, m)
                .validate_motor(|_| Ok(()))
                .map_err(|e| rename(e, "motor", key))?;
        }
        total += m.copies() as usize;
    }
    if is_motor_set(case) && total > MAX_SET_MOTORS {
        return Err(SdpsError::invalid(
            "motors",
            format!("{total} motors"),
            format!("at most {MAX_SET_MOTORS} motors in a stage"),
        ));
    }
    // Burnout chains must end at a motor lit otherwise.
    for g in &groups {
        let mut seen = vec![g.name.as_str()];
        let mut at = g.config;
        while at.ignition_after == IgnitionAfter::Burnout {
            let of = at.ignition_after_motor.as_deref().unwrap_or("motor");
            if seen.contains(&of) {
                return Err(SdpsError::Config(format!(
                    "{}.ignition_after_motor: the burnouts that light the motors go round in a circle ({} -> {of})",
                    g.key,
                    seen.join(" -> ")
                )));
            }
            seen.push(of);
            at = groups.iter().find(|x| x.name == of).map(|x| x.config).unwrap_or(at);
        }
    }
    Ok(())
}

/// The set of motors of a checked case.
pub fn motor_set(case: &Case) -> SdpsResult<MotorSet> {
    let groups = groups(case);
    // Index of each group's first copy, for burnout rules.
    let mut first_index = Vec::with_capacity(groups.len());
    let mut n = 0usize;
    for g in &groups {
        first_index.push(n);
        n += g.config.copies() as usize;
    }
    let labels = crate::case::motor_labels(&case.motor, &case.motors);
    let mut labels = labels.into_iter().map(|(_, label)| label);
    let mut members = Vec::with_capacity(n);
    for g in &groups {
        let single = single_motor_case(case, g.config);
        let motor = super::single_motor(&single).map_err(|e| rename(e, "motor", &g.key))?;
        let Some(Motor::Curve(curve)) = motor else {
            return Err(SdpsError::Config(format!(
                "{}.kind: expected \"curve\" or \"constant_thrust\" in a set of motors",
                g.key
            )));
        };
        let m = g.config;
        let delay = m.ignition_time_s;
        let rule = match m.ignition_after {
            IgnitionAfter::Launch => IgnitionRule::AtTime,
            IgnitionAfter::Separation => IgnitionRule::AfterSeparation { delay_s: delay },
            IgnitionAfter::Burnout => {
                let of = m.ignition_after_motor.as_deref().unwrap_or("motor");
                let gi = groups.iter().position(|x| x.name == of).unwrap_or(0);
                IgnitionRule::AfterBurnout {
                    of: first_index[gi],
                    delay_s: delay,
                }
            }
            IgnitionAfter::Altitude => IgnitionRule::AtAltitude {
                altitude_agl_m: m.ignition_altitude_m.unwrap_or(0.0),
                delay_s: delay,
            },
        };
        let offsets = copy_offsets(m);
        for (j, offset) in offsets.iter().enumerate() {
            let mut c = curve.clone();
            c.nozzle_exit_body_m += offset;
            members.push(SetMotor {
                label: labels.next().unwrap_or_else(|| format!("{}_{}", g.name, j + 1)),
                group: g.name.clone(),
                motor: c,
                rule,
                ignition_known: false,
                never_lit: false,
                origin: None,
            });
        }
    }
    Ok(MotorSet::new(members))
}

/// The set's hardware (each copy's case as a thin-walled cylinder at its
/// place) and propellant parts (a point per copy), for the mass model.
pub fn motor_set_mass(case: &Case) -> SdpsResult<(MassProperties, Vec<PropellantPart>)> {
    let mut hardware = MassProperties::ZERO;
    let mut parts = Vec::new();
    let mut index = 0usize;
    for g in groups(case) {
        let single = single_motor_case(case, g.config);
        let on_axis_hardware = super::curve_motor::hardware(&single).map_err(|e| rename(e, "motor", &g.key))?;
        let station = if g.config.kind == MotorKind::Curve {
            super::curve_motor::propellant_station_m(&single).map_err(|e| rename(e, "motor", &g.key))?
        } else {
            g.config.propellant_cg_station_m.ok_or_else(|| {
                SdpsError::Config(format!(
                    "{}.propellant_cg_station_m: missing: where the propellant sits (m aft of the nose tip)",
                    g.key
                ))
            })?
        };
        for offset in copy_offsets(g.config) {
            if let Some(h) = &on_axis_hardware {
                hardware =
                    hardware + MassProperties::new(h.body.mass_kg, h.body.cg_m + offset, h.body.inertia_cg_kg_m2);
            }
            parts.push(PropellantPart::MotorPoint {
                motor_index: index,
                position_body_m: super::on_axis(station) + offset,
            });
            index += 1;
        }
    }
    Ok((hardware, parts))
}

/// Each copy's hardware in the set (a thin-walled cylinder at its place) with
/// its label and the note of where its mass comes from, for the vehicle's budget.
pub fn motor_set_hardware(case: &Case) -> SdpsResult<Vec<(String, MassProperties, String)>> {
    let labels = crate::case::motor_labels(&case.motor, &case.motors);
    let mut labels = labels.into_iter().map(|(_, label)| label);
    let mut out = Vec::new();
    for g in groups(case) {
        let single = single_motor_case(case, g.config);
        let on_axis = super::curve_motor::hardware(&single).map_err(|e| rename(e, "motor", &g.key))?;
        for offset in copy_offsets(g.config) {
            let label = labels.next().unwrap_or_else(|| g.name.clone());
            if let Some(h) = &on_axis {
                let at = MassProperties::new(h.body.mass_kg, h.body.cg_m + offset, h.body.inertia_cg_kg_m2);
                out.push((label, at, format!("{}: {}", g.key, h.line)));
            }
        }
    }
    Ok(out)
}
