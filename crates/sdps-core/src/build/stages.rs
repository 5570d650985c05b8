//! A staged case as single-body cases: the stack before each separation, the
//! upper stage after the last, and each dropped stage on its own.
//!
//! Stage k (0-based, in `[[stages]]` order) separates from the stack above it.
//! Before that separation the stack is the upper stage's components and those
//! of stages k, k+1, ...; it flies stage k's motor, and carries the motors of
//! the stages above as fixed loaded masses (their mass at ignition, found as
//! the difference between each body's mass model with and without its motor).
//! Every body's aerodynamics is estimated from its own components (a coefficient
//! table or constant coefficients describe one body and are refused with
//! stages). Stations stay measured from the upper stage's nose tip, so the
//! bodies share one body frame and the split of the state is a change of the
//! reference point (`crate::flight::staging`).

use nalgebra::Vector3;

use super::FlightSetup;
use crate::case::stages::{IgnitionAfter, SeparationTrigger};
use crate::case::{AeroConfig, Case, MotorConfig, MotorKind, RecoveryConfig};
use crate::dynamics::models::{MassModel, PropulsionSample};
use crate::error::{SdpsError, SdpsResult};
use crate::flight::motor::Motor;
use crate::flight::motor_set::{IgnitionRule, MotorOrigin, MotorSet, SetMotor, UPPER_BODY};
use crate::flight::staging::{Placement, Separation, SeparationRule, StagedSetup};
use crate::vehicle::MassProperties;

/// The single-body cases of a staged case.
#[derive(Debug, Clone)]
pub struct StageCases {
    /// `stack[k]`: the vehicle before the separation of stage k.
    pub stack: Vec<Case>,
    /// The upper stage after the last separation.
    pub upper: Case,
    /// `dropped[k]`: stage k alone after its separation, with a blunt front
    /// face at station 0 ([`with_front_face`]).
    pub dropped: Vec<Case>,
    /// Where each dropped stage's station 0 lies in the stack's stations, m.
    pub dropped_origin_m: Vec<f64>,
    /// `carried[k]`: the motors of the stages above that stack k flies (lit
    /// while stage k is attached), as (entry name in stack k, whose motor it is).
    pub carried: Vec<Vec<(String, MotorOrigin)>>,
    /// `unlit_motors[j]`: body j (the stages in order, then the upper stage)
    /// in the stack's stations with only its motors that ride unlit until a
    /// separation (those carried lit are in the stacks' own sets).
    pub unlit_motors: Vec<Case>,
    /// `copies[k]`: the bodies stage k drops, one per pod of a parallel stage
    /// (its components all in one pod set), else one on the axis.
    pub copies: Vec<Vec<Placement>>,
}

/// The case reduced to the components whose stage `keep` accepts, with a motor
/// and a recovery; aerodynamics estimated from the components.
fn body_case(
    case: &Case,
    name: &str,
    keep: impl Fn(Option<&str>) -> bool,
    motor: &MotorConfig,
    motors: &[MotorConfig],
    recovery: RecoveryConfig,
) -> Case {
    let mut out = case.clone();
    out.name = name.to_string();
    out.stages.clear();
    out.vehicle.components.retain(|c| keep(c.stage.as_deref()));
    for c in &mut out.vehicle.components {
        c.stage = None;
    }
    out.vehicle.length_m = None;
    out.motor = motor.clone();
    // Absolute ignition times are set when the flight reaches the separation.
    if out.motor.ignition_after == IgnitionAfter::Separation {
        out.motor.ignition_after = IgnitionAfter::Launch;
    }
    // A set's other motors keep their own rules (a set lights those waiting on a separation).
    out.motors = motors.to_vec();
    out.recovery = recovery;
    out.aerodynamics = AeroConfig {
        scale: case.aerodynamics.scale,
        estimate_altitude_m: case.aerodynamics.estimate_altitude_m,
        ..AeroConfig::default()
    };
    out.montecarlo = None;
    // A body that starts from a separation (the upper stage alone, a dropped stage) is
    // never on the rail: its rail and guides do not apply (its start is the split state).
    if !keep(None) || case.stages.iter().all(|s| !keep(Some(s.name.as_str()))) {
        out.launch.rail = None;
        out.initial = Some(crate::case::InitialConfig {
            altitude_m: None,
            velocity_ned_m_s: [0.0; 3],
            euler_deg: [0.0; 3],
            body_rates_deg_s: [0.0; 3],
        });
    }
    out
}

/// Checks the `[[stages]]` of a case: unique names, each with components,
/// the components' `stage`, the separation's keys, and each body's motor and
/// recovery as the single-body checks see them.
pub fn validate_stages(case: &Case) -> SdpsResult<()> {
    use crate::error::{require_non_negative, require_positive};
    let names: Vec<&str> = case.stages.iter().map(|s| s.name.as_str()).collect();
    for (i, st) in case.stages.iter().enumerate() {
        let key = format!("stages[{i}]");
        if st.name.trim().is_empty() {
            return Err(SdpsError::Config(format!("{key}.name: expected a non-empty name")));
        }
        if names[..i].contains(&st.name.as_str()) {
            return Err(SdpsError::invalid(
                format!("{key}.name"),
                &st.name,
                "a name no other stage has",
            ));
        }
        if !case
            .vehicle
            .components
            .iter()
            .any(|c| c.stage.as_deref() == Some(st.name.as_str()))
        {
            return Err(SdpsError::Config(format!(
                "{key}: stage {:?} has no components: give its components stage = {:?}",
                st.name, st.name
            )));
        }
        let s = &st.separation;
        require_non_negative(&format!("{key}.separation.delay_s"), s.delay_s)?;
        require_non_negative(&format!("{key}.separation.impulse_n_s"), s.impulse_n_s)?;
        match s.trigger {
            SeparationTrigger::Time => require_non_negative(
                &format!("{key}.separation.time_s"),
                s.time_s.ok_or_else(|| {
                    SdpsError::Config(format!("{key}.separation.time_s: missing: trigger = \"time\" needs it"))
                })?,
            )
            .map(|_| ())?,
            SeparationTrigger::Altitude => require_positive(
                &format!("{key}.separation.altitude_m"),
                s.altitude_m.ok_or_else(|| {
                    SdpsError::Config(format!(
                        "{key}.separation.altitude_m: missing: trigger = \"altitude\" needs it"
                    ))
                })?,
            )
            .map(|_| ())?,
            SeparationTrigger::Burnout if st.motor.kind == MotorKind::None => {
                return Err(SdpsError::Config(format!(
                    "{key}.separation.trigger: \"burnout\" needs a motor in the stage"
                )))
            }
            SeparationTrigger::Burnout => {}
        }
        if i == 0 && st.motor.ignition_after == IgnitionAfter::Separation {
            return Err(SdpsError::invalid(
                format!("{key}.motor.ignition_after"),
                "separation",
                "\"launch\": the first stage has no stage below it",
            ));
        }
    }
    for c in &case.vehicle.components {
        if let Some(stage) = &c.stage {
            if !names.contains(&stage.as_str()) {
                return Err(SdpsError::invalid(
                    format!("vehicle.components.{}.stage", c.name),
                    stage,
                    format!("one of the [[stages]] names ({})", names.join(", ")),
                ));
            }
        }
    }
    if names.is_empty() {
        if let Some(i) = case
            .motors
            .iter()
            .position(|m| m.ignition_after == IgnitionAfter::Separation)
        {
            return Err(SdpsError::invalid(
                format!("motors[{i}].ignition_after"),
                "separation",
                "\"launch\", \"burnout\" or \"altitude\": the case has no [[stages]] to separate",
            ));
        }
    }
    if names.is_empty() && case.motor.ignition_after == IgnitionAfter::Separation {
        return Err(SdpsError::invalid(
            "motor.ignition_after",
            "separation",
            "\"launch\": the case has no [[stages]] to separate",
        ));
    }
    if names.is_empty() {
        return Ok(());
    }
    // Each body as the single-body checks see it, its keys named as in the staged case.
    let cases = stage_cases(case)?;
    for (i, c) in cases.dropped.iter().enumerate() {
        c.validate()
            .map_err(|e| rename(e, "motor", &format!("stages[{i}].motor")))?;
    }
    cases.upper.validate()?;
    Ok(())
}

/// An error of a derived case with its key path as the staged case spells it.
pub(super) fn rename(e: SdpsError, from: &str, to: &str) -> SdpsError {
    match e {
        SdpsError::InvalidValue { field, value, expected } if field.starts_with(from) => SdpsError::InvalidValue {
            field: format!("{to}{}", &field[from.len()..]),
            value,
            expected,
        },
        SdpsError::Config(m) if m.starts_with(from) => SdpsError::Config(format!("{to}{}", &m[from.len()..])),
        other => other,
    }
}

/// The single-body cases of a case with `[[stages]]` (checked: names, the
/// components' stages and the aerodynamics).
pub fn stage_cases(case: &Case) -> SdpsResult<StageCases> {
    let names: Vec<&str> = case.stages.iter().map(|s| s.name.as_str()).collect();
    let a = &case.aerodynamics;
    if a.table.is_some() || a.power_on_table.is_some() || a.geometry.is_some() || a.cd.is_some() {
        return Err(SdpsError::Config(
            "aerodynamics: a staged case estimates each body's aerodynamics from its components; \
             a table, a geometry or constant coefficients describe one body only"
                .into(),
        ));
    }
    let stack = (0..names.len())
        .map(|k| {
            let keep = |s: Option<&str>| s.is_none_or(|s| names[k..].contains(&s));
            let name = format!("{} (stack, stage {})", case.name, names[k]);
            let mut c = body_case(
                case,
                &name,
                keep,
                &case.stages[k].motor,
                &case.stages[k].motors,
                RecoveryConfig::default(),
            );
            // Propellant held by components belongs to the motor of its own stage: the
            // other stages' is in their loaded motors (below).
            let own = |st: &Option<String>| st.as_deref() == Some(names[k]);
            let stages_of: Vec<Option<String>> = case
                .vehicle
                .components
                .iter()
                .filter(|x| keep(x.stage.as_deref()))
                .map(|x| x.stage.clone())
                .collect();
            let mut i = 0;
            c.vehicle.components.retain(|x| {
                let ok = !is_propellant(x) || own(&stages_of[i]);
                i += 1;
                ok
            });
            // The motors of the stages above that light with this one attached fly in its set.
            let mut tags = Vec::new();
            for j in k + 1..=names.len() {
                for (mut m, origin) in carried_entries(case, j) {
                    if m.kind == MotorKind::Hybrid || c.motor.kind == MotorKind::Hybrid {
                        return Err(SdpsError::Config(format!(
                            "{}: the {} motor lights while stage {:?} is attached, and a hybrid motor flies \
                             alone: light it after the separation (ignition_after = \"separation\")",
                            motor_key(case, j, &origin.group),
                            origin.body,
                            names[k]
                        )));
                    }
                    let entry = carried_name(&origin.body, &origin.group);
                    if m.ignition_after == IgnitionAfter::Burnout {
                        let of = m.ignition_after_motor.as_deref().unwrap_or("motor");
                        m.ignition_after_motor = Some(carried_name(&origin.body, of));
                    }
                    if c.motor.kind == MotorKind::None {
                        // A stage without a motor of its own: the first carried one is the set's `motor`.
                        m.name = None;
                        c.motor = m;
                        tags.push(("motor".to_string(), origin));
                    } else {
                        m.name = Some(entry.clone());
                        c.motors.push(m);
                        tags.push((entry, origin));
                    }
                }
            }
            Ok((c, tags))
        })
        .collect::<SdpsResult<Vec<_>>>()?;
    let (stack, carried): (Vec<Case>, Vec<_>) = stack.into_iter().unzip();
    let upper = body_case(
        case,
        &case.name,
        |s| s.is_none(),
        &case.motor,
        &case.motors,
        case.recovery.clone(),
    );
    let mut dropped = Vec::new();
    let mut dropped_origin_m = Vec::new();
    let mut copies = Vec::new();
    for (k, st) in case.stages.iter().enumerate() {
        let keep = |s: Option<&str>| s == Some(st.name.as_str());
        let body = body_case(case, &st.name, keep, &st.motor, &st.motors, st.recovery.clone());
        let (c, origin, placements) = match parallel_stage_pods(case, k)? {
            Some(pods) => one_pod(body, k, pods)?,
            None => {
                let (c, origin) = with_front_face(body)?;
                (c, origin, vec![Placement::ON_AXIS])
            }
        };
        dropped.push(c);
        dropped_origin_m.push(origin);
        copies.push(placements);
    }
    let unlit_motors = (0..=names.len()).map(|j| unlit_motor_case(case, j)).collect();
    Ok(StageCases {
        stack,
        upper,
        dropped,
        dropped_origin_m,
        carried,
        unlit_motors,
        copies,
    })
}

/// The names of the bodies a staged case's separations drop, in order: each
/// stage's name, or `<stage>_1`, `<stage>_2`, ... for the pods of a parallel stage.
pub fn dropped_body_names(case: &Case) -> Vec<String> {
    let names: Vec<String> = case.stages.iter().map(|s| s.name.clone()).collect();
    let copies: Vec<Vec<Placement>> = (0..names.len())
        .map(|k| {
            let n = parallel_stage_pods(case, k)
                .ok()
                .flatten()
                .map_or(1, |p| p.count as usize);
            vec![Placement::ON_AXIS; n]
        })
        .collect();
    crate::flight::staging::body_names(&names, &copies)
}

/// Body j's motors: stage j's (j < the number of stages), else the upper stage's.
fn body_motors(case: &Case, j: usize) -> (&str, &MotorConfig, &[MotorConfig]) {
    match case.stages.get(j) {
        Some(st) => (st.name.as_str(), &st.motor, &st.motors),
        None => (UPPER_BODY, &case.motor, &case.motors),
    }
}

/// The key of body j's motor entry `group` in the case ("motor", "motors[1]", "stages[0].motor", ...).
fn motor_key(case: &Case, j: usize, group: &str) -> String {
    let (_, _, motors) = body_motors(case, j);
    let prefix = if j < case.stages.len() {
        format!("stages[{j}].")
    } else {
        String::new()
    };
    let entry = match motors
        .iter()
        .enumerate()
        .position(|(i, m)| crate::case::motor_group_name(i, m) == group)
    {
        Some(i) => format!("motors[{i}]"),
        None => "motor".to_string(),
    };
    format!("{prefix}{entry}")
}

/// The name of a carried motor's entry in a stack's set: "<body>_<entry>".
fn carried_name(body: &str, group: &str) -> String {
    format!("{body}_{group}")
}

/// Body j's motor entries with whether each lights while the stage below is
/// still attached: lit from the launch, at an altitude, or at the burnout of
/// one that is (not those that wait on a separation).
fn entries_lit_attached(case: &Case, j: usize) -> Vec<(String, &MotorConfig, bool)> {
    let (_, motor, motors) = body_motors(case, j);
    let mut entries: Vec<(String, &MotorConfig, bool)> = Vec::new();
    if motor.kind != MotorKind::None {
        entries.push(("motor".to_string(), motor, false));
    }
    for (i, m) in motors.iter().enumerate() {
        entries.push((crate::case::motor_group_name(i, m), m, false));
    }
    // A burnout chain is carried when its first motor is (chains are checked acyclic).
    for _ in 0..=entries.len() {
        for i in 0..entries.len() {
            let lit = match entries[i].1.ignition_after {
                IgnitionAfter::Launch | IgnitionAfter::Altitude => true,
                IgnitionAfter::Separation => false,
                IgnitionAfter::Burnout => {
                    let of = entries[i].1.ignition_after_motor.as_deref().unwrap_or("motor");
                    entries.iter().any(|(g, _, c)| g == of && *c)
                }
            };
            entries[i].2 = lit;
        }
    }
    entries
}

/// The motors of body j (a stage above the lowest, or the upper stage) that a
/// stack below it carries lit, with their origin.
fn carried_entries(case: &Case, j: usize) -> Vec<(MotorConfig, MotorOrigin)> {
    let (body, _, _) = body_motors(case, j);
    entries_lit_attached(case, j)
        .into_iter()
        .filter(|(_, _, lit)| *lit)
        .map(|(group, m, _)| {
            (
                m.clone(),
                MotorOrigin {
                    body: body.to_string(),
                    group,
                },
            )
        })
        .collect()
}

/// Body j in the stack's stations with only the motors that ride unlit below
/// it (for their loaded mass, [`loaded_motor`]).
fn unlit_motor_case(case: &Case, j: usize) -> Case {
    let names: Vec<&str> = case.stages.iter().map(|s| s.name.as_str()).collect();
    let unlit: Vec<MotorConfig> = entries_lit_attached(case, j)
        .into_iter()
        .filter(|(_, _, lit)| !*lit)
        .map(|(_, m, _)| m.clone())
        .collect();
    let (motor, motors) = match unlit.split_first() {
        Some((first, rest)) => (first.clone(), rest.to_vec()),
        None => (MotorConfig::default(), Vec::new()),
    };
    let keep = |s: Option<&str>| match names.get(j) {
        Some(name) => s == Some(*name),
        None => s.is_none(),
    };
    body_case(case, "unlit motors", keep, &motor, &motors, RecoveryConfig::default())
}

/// The pod set of a parallel stage: stage k's components all in one pod set.
fn parallel_stage_pods(case: &Case, k: usize) -> SdpsResult<Option<&crate::case::vehicle::PodSetConfig>> {
    let name = case.stages[k].name.as_str();
    let own: Vec<_> = case
        .vehicle
        .components
        .iter()
        .filter(|c| c.stage.as_deref() == Some(name))
        .collect();
    let Some(pod) = own.first().and_then(|c| c.pod.as_deref()) else {
        return Ok(None);
    };
    if let Some(c) = own.iter().find(|c| c.pod.as_deref() != Some(pod)) {
        return Err(SdpsError::invalid(
            format!("vehicle.components.{}.pod", c.name),
            format!("{:?}", c.pod.as_deref().unwrap_or("")),
            format!(
                "pod = {pod:?} as the rest of stage {name:?}: a parallel stage's components are all in one pod set"
            ),
        ));
    }
    Ok(case.vehicle.pods.iter().find(|p| p.name == pod))
}

/// A parallel stage as one of its pods flying alone (pod components on its
/// own axis, its motors one per pod on the pod's axis), and where each pod sits
/// in the stack.
fn one_pod(
    mut c: Case,
    k: usize,
    pods: &crate::case::vehicle::PodSetConfig,
) -> SdpsResult<(Case, f64, Vec<Placement>)> {
    let angles = super::parts::pods::pod_angles_rad(pods);
    for (key, m) in std::iter::once(("motor".to_string(), &mut c.motor)).chain(
        c.motors
            .iter_mut()
            .enumerate()
            .map(|(i, m)| (format!("motors[{i}]"), m)),
    ) {
        if m.kind == MotorKind::None {
            continue;
        }
        let ring = (m.copies(), m.radial_offset_m.unwrap_or(0.0), m.angle_deg.unwrap_or(0.0));
        let same_angle = ((ring.2 - pods.angle_deg) / (360.0 / pods.count as f64)).fract().abs() < 1e-9;
        if ring.0 != pods.count || (ring.1 - pods.radial_offset_m).abs() > 1e-9 || !same_angle {
            return Err(SdpsError::invalid(
                format!("stages[{k}].{key}.count"),
                ring.0,
                format!(
                    "one motor on each pod's axis of the parallel stage (count = {}, radial_offset_m = {}, \
                     angle_deg = {})",
                    pods.count, pods.radial_offset_m, pods.angle_deg
                ),
            ));
        }
        (m.count, m.radial_offset_m, m.angle_deg) = (None, None, None);
    }
    for x in &mut c.vehicle.components {
        x.pod = None;
    }
    // The pod's own diameter is its reference (its static margin in its own calibres).
    let diameter = c
        .vehicle
        .components
        .iter()
        .filter(|x| !x.shape.is_nose() || x.outer_diameter_m.is_some())
        .filter_map(|x| x.outer_diameter_m.or(x.aft_diameter_m))
        .fold(0.0, f64::max);
    if diameter > 0.0 {
        c.vehicle.reference_diameter_m = Some(diameter);
        c.vehicle.reference_area_m2 = None;
    }
    let front = c
        .vehicle
        .components
        .iter()
        .min_by(|a, b| a.position_m.total_cmp(&b.position_m))
        .map(|x| (x.shape.is_nose(), x.position_m));
    let (c, origin) = match front {
        Some((true, origin)) => {
            for x in &mut c.vehicle.components {
                x.position_m -= origin;
            }
            for m in std::iter::once(&mut c.motor).chain(c.motors.iter_mut()) {
                for key in [&mut m.propellant_cg_station_m, &mut m.nozzle_exit_station_m] {
                    if let Some(v) = key.as_mut() {
                        *v -= origin;
                    }
                }
            }
            (c, origin)
        }
        _ => with_front_face(c)?,
    };
    let placements = angles
        .into_iter()
        .map(|phi| Placement {
            roll_rad: phi,
            offset_y_m: pods.radial_offset_m * phi.cos(),
            offset_z_m: pods.radial_offset_m * phi.sin(),
        })
        .collect();
    Ok((c, origin, placements))
}

/// Length of the blunt front face given to a dropped stage, in its diameters.
const FRONT_FACE_CALIBRES: f64 = 0.01;

/// A dropped stage begins with a body tube (or a transition), not a nose: the
/// estimator is given its blunt front as a conical nose 1 % of a diameter long
/// (a cone of 89.4 deg half-angle: pressure drag ~0.8 on the frontal area, as
/// the stagnation drag of a blunt face, Hoerner 1965 ch. 3) and without mass.
/// Stations are moved so that the face is at 0; returns the case and where its
/// origin lies in the stack's stations, m.
fn with_front_face(mut c: Case) -> SdpsResult<(Case, f64)> {
    use crate::case::vehicle::{ComponentConfig, ComponentShape};
    // A pod's tube is beside the body, never its front.
    let outer =
        |x: &&ComponentConfig| x.pod.is_none() && matches!(x.shape, ComponentShape::Tube | ComponentShape::Transition);
    let front = c
        .vehicle
        .components
        .iter()
        .filter(outer)
        .min_by(|a, b| a.position_m.total_cmp(&b.position_m))
        .ok_or_else(|| SdpsError::Config(format!("stages: {}: the stage has no body tube or transition", c.name)))?;
    let diameter = front
        .fore_diameter_m
        .or(front.outer_diameter_m)
        .ok_or_else(|| SdpsError::Config(format!("stages: {}: its front piece has no diameter", front.name)))?;
    let length = FRONT_FACE_CALIBRES * diameter;
    let origin = front.position_m - length;
    let front_m = front.position_m;
    use ComponentShape as S;
    let outside = |x: &&ComponentConfig| {
        matches!(
            x.shape,
            S::TrapezoidalFins | S::EllipticalFins | S::FreeformFins | S::TubeFins | S::LaunchLug
        ) && x.position_m < front_m - 1e-9
    };
    if let Some(x) = c.vehicle.components.iter().find(outside) {
        return Err(SdpsError::invalid(
            format!("vehicle.components.{}.position_m", x.name),
            x.position_m,
            format!(
                "a station at or aft of the front of stage {:?} ({front_m} m): a dropped stage starts at its \
                 foremost body tube",
                c.name
            ),
        ));
    }
    for x in &mut c.vehicle.components {
        x.position_m -= origin;
    }
    for m in std::iter::once(&mut c.motor).chain(c.motors.iter_mut()) {
        for key in [&mut m.propellant_cg_station_m, &mut m.nozzle_exit_station_m] {
            if let Some(v) = key.as_mut() {
                *v -= origin;
            }
        }
    }
    let mut face = c.vehicle.components[0].clone();
    face.name = format!("{}_front_face", c.name);
    face.shape = ComponentShape::Conical;
    face.position_m = 0.0;
    face.length_m = Some(length);
    face.outer_diameter_m = Some(diameter);
    face.mass_kg = Some(0.0);
    (
        face.wall_m,
        face.inner_diameter_m,
        face.fore_diameter_m,
        face.aft_diameter_m,
        face.material,
    ) = (None, None, None, None, None);
    (face.finish, face.roughness_m, face.cd_override, face.density_kg_m3) = (None, None, None, None);
    c.vehicle.components.insert(0, face);
    Ok((c, origin))
}

fn is_propellant(c: &crate::case::vehicle::ComponentConfig) -> bool {
    use crate::case::vehicle::ComponentShape;
    matches!(c.shape, ComponentShape::FuelGrain | ComponentShape::OxidizerTank)
}

/// A body's loaded motor: its mass model at ignition less the same body
/// without a motor (mass, CG and inertia about that CG; propellant held by
/// components counts as the motor's).
fn loaded_motor(body: &Case) -> SdpsResult<MassProperties> {
    if body.motor.kind == MotorKind::None {
        return Ok(MassProperties::default());
    }
    let with = super::mass(body)?;
    let sample = match super::motor(body)? {
        Some(m) => m.ignition_sample(),
        None => PropulsionSample::default(),
    };
    let loaded = with.mass_at(0.0, &[], &sample);
    let mut empty_case = body.clone();
    empty_case.motor = MotorConfig::default();
    empty_case.motors.clear();
    empty_case.vehicle.components.retain(|c| !is_propellant(c));
    let empty = super::mass(&empty_case)?.mass_at(0.0, &[], &PropulsionSample::default());
    let m = loaded.mass_kg - empty.mass_kg;
    if m <= 0.0 {
        return Ok(MassProperties::default());
    }
    let cg = (loaded.mass_kg * loaded.cg_body_m - empty.mass_kg * empty.cg_body_m) / m;
    // Inertias about the common origin, differenced, then moved to the motor's CG.
    let about_origin =
        |mass: f64, c: Vector3<f64>, i: nalgebra::Matrix3<f64>| i + crate::vehicle::mass::parallel_axis_kg_m2(mass, &c);
    let i0 = about_origin(loaded.mass_kg, loaded.cg_body_m, loaded.inertia_kg_m2)
        - about_origin(empty.mass_kg, empty.cg_body_m, empty.inertia_kg_m2);
    let inertia = i0 - crate::vehicle::mass::parallel_axis_kg_m2(m, &cg);
    Ok(MassProperties::new(m, cg, inertia))
}

/// Each body's loaded motors that ride unlit, in the stack's stations: `[stage
/// 0, stage 1, .., upper]`; stack k carries those after k (the motors lit
/// while attached fly in the stacks' own sets instead).
pub fn loaded_motors_in_stack(cases: &StageCases) -> SdpsResult<Vec<MassProperties>> {
    cases.unlit_motors.iter().map(loaded_motor).collect()
}

/// The flight setups of a staged case.
pub fn staged_setup(case: &Case) -> SdpsResult<StagedSetup> {
    let cases = stage_cases(case)?;
    let n = case.stages.len();
    // The unlit motors each stack carries: those of the stages above and the upper stage's.
    let unlit = loaded_motors_in_stack(&cases)?;
    let mut phases = Vec::with_capacity(n + 1);
    for (k, stack) in cases.stack.iter().enumerate() {
        let mut mass = super::mass(stack)?;
        for motor in &unlit[k + 1..] {
            mass.dry = mass.dry + *motor;
        }
        let mut setup = FlightSetup::from_case(stack)?;
        setup.mass = Box::new(mass);
        // A stack flying only a carried motor flies it as a set, to keep its origin.
        if let (Some(Motor::Curve(c)), false) = (&setup.motor, cases.carried[k].is_empty()) {
            setup.motor = Some(Motor::Set(MotorSet::new(vec![SetMotor {
                label: "motor".into(),
                group: "motor".into(),
                motor: c.clone(),
                rule: IgnitionRule::AtTime,
                ignition_known: true,
                never_lit: false,
                origin: None,
            }])));
        }
        if let Some(Motor::Set(set)) = setup.motor.as_mut() {
            for m in &mut set.motors {
                m.origin = cases.carried[k]
                    .iter()
                    .find(|(entry, _)| *entry == m.group)
                    .map(|(_, origin)| origin.clone());
            }
        }
        phases.push(setup);
    }
    phases.push(FlightSetup::from_case(&cases.upper)?);
    let mut dropped = Vec::with_capacity(n);
    for c in &cases.dropped {
        dropped.push(FlightSetup::from_case(c)?);
    }
    let separations = case
        .stages
        .iter()
        .map(|st| Separation {
            stage: st.name.clone(),
            rule: match st.separation.trigger {
                SeparationTrigger::Burnout => SeparationRule::AfterBurnout,
                SeparationTrigger::Time => SeparationRule::AtTime(st.separation.time_s.unwrap_or(0.0)),
                SeparationTrigger::Altitude => SeparationRule::AtAltitude(st.separation.altitude_m.unwrap_or(0.0)),
            },
            delay_s: st.separation.delay_s,
            impulse_n_s: st.separation.impulse_n_s,
        })
        .collect();
    // The motor of each phase after a separation: lit relative to it or to the launch.
    let motors_after: Vec<&MotorConfig> = case
        .stages
        .iter()
        .skip(1)
        .map(|s| &s.motor)
        .chain([&case.motor])
        .collect();
    let ignite_after_separation = motors_after
        .iter()
        .map(|m| (m.ignition_after == IgnitionAfter::Separation).then_some(m.ignition_time_s))
        .collect();
    Ok(StagedSetup {
        phases,
        dropped,
        dropped_origin_m: cases.dropped_origin_m,
        copies: cases.copies,
        bodies: (0..n).map(|j| body_motors(case, j).0.to_string()).collect(),
        separations,
        ignite_after_separation,
    })
}
