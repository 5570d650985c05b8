//! The vehicle's mass budget and side-view outline, for `sdps vehicle`: each
//! component's mass and CG, the totals at ignition and at burnout (mass, CG,
//! inertia tensor about the CG, static margin), and polygons of every
//! component in the x–y plane (station aft of the nose tip, y starboard) to
//! draw.

use std::f64::consts::PI;

use nalgebra::Vector3;
use serde::Serialize;

use crate::aero::MachTable;
use crate::build;
use crate::build::parts::{vehicle_parts, PartKind, VehicleParts};
use crate::case::vehicle::ComponentShape;
use crate::case::Case;
use crate::dynamics::models::{AeroInput, MassModel, MassSample, PropulsionSample};
use crate::error::SdpsResult;
use crate::vehicle::{Component, InertiaComponents, MassProperties, Shape, VehicleMass};

/// One line of the budget.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BudgetItem {
    pub name: String,
    pub shape: String,
    /// At ignition, kg.
    pub mass_kg: f64,
    /// At ignition, m aft of the nose tip.
    pub cg_station_m: f64,
    /// CG in body axes from the nose tip at ignition (x forward, y starboard, z down), m.
    pub cg_m: [f64; 3],
    /// At burnout (the propellant parts empty), kg.
    pub burnout_mass_kg: f64,
}

/// The whole vehicle at one instant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Totals {
    pub mass_kg: f64,
    pub cg_station_m: f64,
    pub cg_m: [f64; 3],
    /// Moments about the CG [Ixx, Iyy, Izz], kg m^2.
    pub inertia_kg_m2: [f64; 3],
    /// Products about the CG [Ixy, Ixz, Iyz] (Ixy = integral of x y dm), kg m^2.
    pub products_of_inertia_kg_m2: [f64; 3],
    /// (CP − CG) / reference diameter, calibers, when the CP is known.
    pub static_margin_cal: Option<f64>,
}

/// A component's outline in the side view: closed polygons of [station_m, y_m].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outline {
    pub name: String,
    /// "body", "fins", "tank", "liquid", "grain", "port", "parachute" or "point".
    pub role: &'static str,
    pub polygons: Vec<Vec<[f64; 2]>>,
}

/// The budget and outline of a case's vehicle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleReport {
    pub name: String,
    /// "components" or "mass" (given directly).
    pub source: &'static str,
    pub reference_diameter_m: f64,
    pub length_m: f64,
    pub components: Vec<BudgetItem>,
    pub ignition: Totals,
    pub burnout: Totals,
    /// Propellant at ignition, kg.
    pub oxidizer_mass_kg: f64,
    pub fuel_mass_kg: f64,
    pub propellant_mass_kg: f64,
    /// Centre of pressure at the table's lowest Mach number (or the constant one), m.
    pub cp_station_m: Option<f64>,
    pub cp_mach: Option<f64>,
    pub outlines: Vec<Outline>,
    /// Facts worth printing (tank fill, oxidizer temperature ...).
    pub notes: Vec<String>,
}

fn totals(s: &MassSample, cp: Option<f64>, d_ref: f64) -> Totals {
    let i = InertiaComponents::from_tensor(&s.inertia_kg_m2);
    let cg = s.cg_station_m();
    Totals {
        mass_kg: s.mass_kg,
        cg_station_m: cg,
        cg_m: [s.cg_body_m.x, s.cg_body_m.y, s.cg_body_m.z],
        inertia_kg_m2: [i.ixx_kg_m2, i.iyy_kg_m2, i.izz_kg_m2],
        products_of_inertia_kg_m2: [i.ixy_kg_m2, i.ixz_kg_m2, i.iyz_kg_m2],
        static_margin_cal: cp.map(|cp| (cp - cg) / d_ref),
    }
}

fn item(name: &str, shape: &str, at_ignition: &MassProperties, burnout_mass_kg: f64) -> BudgetItem {
    BudgetItem {
        name: name.to_string(),
        shape: shape.to_string(),
        mass_kg: at_ignition.mass_kg,
        cg_station_m: at_ignition.cg_station_m(),
        cg_m: [at_ignition.cg_m.x, at_ignition.cg_m.y, at_ignition.cg_m.z],
        burnout_mass_kg,
    }
}

/// Mach number of the stability figures when the aerodynamics has no table of its own.
const REPORT_MACH: f64 = 0.3;

/// The CP at the lowest Mach number of a table that tabulates it, or the
/// constant one; otherwise that of the aerodynamics the flight flies (the
/// components' estimate, a six-component table ...), from its normal force and
/// pitching moment about the nose tip at 2 deg and Mach 0.3 at sea level
/// (x_cp = M_y / F_z: the moment of F_z acting at station x_cp).
fn centre_of_pressure(case: &Case) -> SdpsResult<(Option<f64>, Option<f64>)> {
    let a = &case.aerodynamics;
    if let Some(file) = &a.table {
        let table = MachTable::from_csv_path(&case.resolve(file))?;
        if table.has_cp() {
            let mach = table.mach_range().0;
            return Ok((table.value(crate::aero::Coef::Cp, mach, 0.0, 0.0, 0.0), Some(mach)));
        }
    }
    if let Some(cp) = a.cp_station_m {
        return Ok((Some(cp), None));
    }
    // The budget does not depend on the aerodynamics: a case whose
    // aerodynamics cannot be built (a drag-only table with nothing to give the
    // normal force) still gets its mass report, without a CP.
    let Ok(model) = build::aerodynamics(case) else {
        return Ok((None, None));
    };
    let air = crate::env::StandardAtmosphere::standard().at_unchecked(0.0);
    let alpha = 2f64.to_radians();
    let speed = REPORT_MACH * air.speed_of_sound_m_s;
    let sample = model.evaluate(&AeroInput {
        mach: REPORT_MACH,
        airflow_body: Vector3::new(alpha.cos(), 0.0, alpha.sin()),
        airspeed_m_s: speed,
        dynamic_pressure_pa: 0.5 * air.density_kg_m3 * speed * speed,
        density_kg_m3: air.density_kg_m3,
        viscosity_pa_s: air.viscosity_pa_s,
        altitude_m: 0.0,
        omega_body_rad_s: Vector3::zeros(),
        cg_body_m: Vector3::zeros(),
        thrust_fraction: 0.0,
    });
    // A model without a pitching moment (a sphere's drag alone) has no CP.
    let (fz, my) = (sample.force_body_n.z, sample.moment_body_n_m.y);
    let cp = sample
        .cp_station_m
        .or_else(|| (my != 0.0 && fz != 0.0).then(|| my / fz));
    Ok((cp.filter(|c| c.is_finite()), cp.map(|_| REPORT_MACH)))
}

fn rectangle(x0: f64, x1: f64, y0: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

/// A body of revolution from its radius at distance x aft of its fore end.
fn revolved(x0: f64, length: f64, dy: f64, radius: impl Fn(f64) -> f64) -> Vec<[f64; 2]> {
    const N: usize = 64;
    let xs: Vec<f64> = (0..=N)
        .map(|i| 0.5 * length * (1.0 - (PI * i as f64 / N as f64).cos()))
        .collect();
    let mut pts: Vec<[f64; 2]> = xs.iter().map(|&x| [x0 + x, dy + radius(x)]).collect();
    pts.extend(xs.iter().rev().map(|&x| [x0 + x, dy - radius(x)]));
    pts
}

/// The outline of a rigid component.
fn fixed_outline(c: &Component) -> Outline {
    let (x0, dy) = (c.position_m, c.offset_y_m);
    let (role, polygons) = match &c.shape {
        Shape::NoseCone(n) => ("body", vec![revolved(x0, n.length_m, dy, |x| n.radius_m(x))]),
        Shape::Cylinder(s) => (
            "body",
            vec![rectangle(
                x0,
                x0 + s.length_m,
                dy - s.outer_radius_m,
                dy + s.outer_radius_m,
            )],
        ),
        Shape::Frustum(f) => (
            "body",
            vec![revolved(x0, f.length_m, dy, |x| {
                f.fore_radius_m + (f.aft_radius_m - f.fore_radius_m) * x / f.length_m
            })],
        ),
        Shape::FlatPlate(p) => {
            let s = p.sides_m();
            ("body", vec![rectangle(x0, x0 + s.x, dy - 0.5 * s.y, dy + 0.5 * s.y)])
        }
        Shape::Fin(f) => ("fins", fin_polygons(f, 1, c.roll_rad, x0, dy)),
        Shape::FinSet(s) => (
            "fins",
            fin_polygons(&s.fin, s.count, c.roll_rad + s.roll_offset_rad, x0, dy),
        ),
        Shape::PlanarFins(s) => (
            "fins",
            outline_polygons(
                &s.planform.outline_m(),
                s.body_radius_m,
                s.count,
                c.roll_rad + s.roll_offset_rad,
                x0,
                dy,
            ),
        ),
        Shape::TubeFins(t) => (
            "fins",
            (0..t.count)
                .map(|k| {
                    let c = (c.roll_rad + t.roll_offset_rad + 2.0 * PI * k as f64 / t.count as f64).cos();
                    let y = dy + t.axis_radius_m() * c;
                    rectangle(x0, x0 + t.length_m, y - t.outer_radius_m, y + t.outer_radius_m)
                })
                .collect(),
        ),
        Shape::LaunchLug(l) => {
            let y = dy + l.axis_radius_m() * (c.roll_rad + l.direction_rad).cos();
            (
                "body",
                vec![rectangle(
                    x0,
                    x0 + l.length_m,
                    y - l.outer_radius_m,
                    y + l.outer_radius_m,
                )],
            )
        }
        Shape::RailButton(b) => {
            let c = (c.roll_rad + b.direction_rad).cos();
            let (y0, y1) = (dy + b.body_radius_m * c, dy + (b.body_radius_m + b.height_m) * c);
            let r = b.outer_diameter_m / 2.0;
            ("body", vec![rectangle(x0 - r, x0 + r, y0.min(y1), y0.max(y1))])
        }
        Shape::PointMass(_) => ("point", vec![vec![[x0, dy]]]),
        Shape::Canopy(h) => (
            "parachute",
            vec![rectangle(
                x0,
                x0 + 0.5 * h.diameter_m,
                dy - 0.5 * h.diameter_m,
                dy + 0.5 * h.diameter_m,
            )],
        ),
    };
    Outline {
        name: c.name.clone(),
        role,
        polygons,
    }
}

/// Each fin's planform projected on the x–y plane: y = (r_b + h) cos φ.
fn fin_polygons(f: &crate::vehicle::TrapezoidalFin, count: u32, roll: f64, x0: f64, dy: f64) -> Vec<Vec<[f64; 2]>> {
    (0..count)
        .filter_map(|k| {
            let c = (roll + 2.0 * PI * k as f64 / count as f64).cos();
            if c.abs() < 1e-6 {
                return None; // edge-on
            }
            let rb = f.body_radius_m;
            let tip = rb + f.span_m;
            Some(vec![
                [x0, dy + rb * c],
                [x0 + f.sweep_m, dy + tip * c],
                [x0 + f.sweep_m + f.tip_chord_m, dy + tip * c],
                [x0 + f.root_chord_m, dy + rb * c],
            ])
        })
        .collect()
}

/// Each fin's outline (x aft of the root leading edge, h from the root)
/// projected on the x–y plane: y = (r_b + h) cos φ.
fn outline_polygons(points: &[[f64; 2]], rb: f64, count: u32, roll: f64, x0: f64, dy: f64) -> Vec<Vec<[f64; 2]>> {
    (0..count)
        .filter_map(|k| {
            let c = (roll + 2.0 * PI * k as f64 / count as f64).cos();
            (c.abs() >= 1e-6).then(|| points.iter().map(|p| [x0 + p[0], dy + (rb + p[1]) * c]).collect())
        })
        .collect()
}

/// The budget of a component-built vehicle.
fn from_components(
    case: &Case,
    parts: &VehicleParts,
    model: &VehicleMass,
    report: &mut VehicleReport,
) -> SdpsResult<()> {
    let (ign, out) = (model.ignition_state(), model.burnout_state());
    for p in &parts.parts {
        let shape = p.shape.name();
        match &p.kind {
            PartKind::Fixed(c) => {
                let props = c.mass_properties(&format!("{}.{}", crate::vehicle::COMPONENTS_KEY, p.name))?;
                report.components.push(item(&p.name, shape, &props, props.mass_kg));
                let mut outline = fixed_outline(c);
                if p.shape == ComponentShape::Parachute {
                    outline.role = "parachute";
                }
                report.outlines.push(outline);
            }
            PartKind::Grain { grain, port_radius_m } => {
                let (a, b) = (model.grain_state(&ign), model.grain_state(&out));
                let (a, b) = (a.unwrap_or_default().props, b.unwrap_or_default().props);
                report.components.push(item(&p.name, shape, &a, b.mass_kg));
                let (x0, x1) = (grain.position_m, grain.position_m + grain.length_m);
                let (big_r, r) = (grain.outer_radius_m, *port_radius_m);
                report.outlines.push(Outline {
                    name: p.name.clone(),
                    role: "grain",
                    polygons: vec![rectangle(x0, x1, r, big_r), rectangle(x0, x1, -big_r, -r)],
                });
                report.outlines.push(Outline {
                    name: format!("{} port", p.name),
                    role: "port",
                    polygons: vec![rectangle(x0, x1, -r, r)],
                });
            }
            PartKind::Tank {
                tank,
                liquid_density_kg_m3,
                vapour_density_kg_m3,
                temperature_k,
            } => {
                let (a, b) = (model.tank_state(&ign), model.tank_state(&out));
                let (a, b) = (a.unwrap_or_default().props, b.unwrap_or_default().props);
                report.components.push(item(&p.name, shape, &a, b.mass_kg));
                let (x0, x1, r) = (tank.position_m, tank.position_m + tank.length_m, tank.inner_radius_m);
                let h = tank.liquid_length_m(ign.oxidizer_liquid_kg, *liquid_density_kg_m3);
                report.outlines.push(Outline {
                    name: p.name.clone(),
                    role: "tank",
                    polygons: vec![rectangle(x0, x1, -r, r)],
                });
                report.outlines.push(Outline {
                    name: format!("{} liquid", p.name),
                    role: "liquid",
                    polygons: vec![rectangle(x1 - h, x1, -r, r)],
                });
                let source = match temperature_k {
                    Some(t) => format!("saturated N2O at {t:.2} K"),
                    None => "densities as given".to_string(),
                };
                report.notes.push(format!(
                    "{}: {:.3} kg liquid ({:.1} kg/m3) + {:.3} kg vapour ({:.1} kg/m3), {source}; \
                     liquid fills {:.1} % of {:.5} m3 at ignition",
                    p.name,
                    ign.oxidizer_liquid_kg,
                    liquid_density_kg_m3,
                    ign.oxidizer_vapour_kg,
                    vapour_density_kg_m3,
                    100.0 * h / tank.length_m,
                    tank.volume_m3()
                ));
            }
        }
    }
    if let Some(c) = case.vehicle.components.iter().find(|c| c.canopy_diameter_m.is_some()) {
        report.notes.push(format!(
            "{}: packed cylinder in the budget; deployed it is a hemispherical shell of {} m, \
             which matters only to 6-DOF phases (the descent under canopy is a point mass)",
            c.name,
            c.canopy_diameter_m.unwrap_or_default()
        ));
    }
    report.oxidizer_mass_kg = parts.oxidizer_mass_kg;
    report.fuel_mass_kg = parts.fuel_mass_kg;
    Ok(())
}

/// Budget lines of the propellant the components do not hold: a point mass
/// at its station, or the hybrid motor's tank contents and grain where
/// `[motor.tank]` and `[motor.grain]` put them.
fn propellant_items(mass: &VehicleMass, ignition: &PropulsionSample, propellant_kg: f64, report: &mut VehicleReport) {
    use crate::vehicle::PropellantPart;
    let at_ignition = ignition.propellant.unwrap_or_else(|| mass.ignition_state());
    let empty = mass.burnout_state();
    for part in &mass.parts {
        match part {
            PropellantPart::Point { station_m } if propellant_kg > 0.0 => {
                let p = MassProperties::point(propellant_kg, Vector3::new(-station_m, 0.0, 0.0));
                report.components.push(item("propellant", "point_mass", &p, 0.0));
            }
            PropellantPart::Point { .. } => {}
            PropellantPart::MotorPoint {
                motor_index,
                position_body_m,
            } => {
                let kg = ignition.cluster.map_or(0.0, |c| c.propellant_kg[*motor_index]);
                if kg > 0.0 {
                    let p = MassProperties::point(kg, *position_body_m);
                    let name = format!("propellant of motor {}", motor_index + 1);
                    report.components.push(item(&name, "point_mass", &p, 0.0));
                }
            }
            PropellantPart::Tank { .. } => {
                let (a, b) = (mass.tank_state(&at_ignition), mass.tank_state(&empty));
                let (a, b) = (a.unwrap_or_default().props, b.unwrap_or_default().props);
                report
                    .components
                    .push(item("motor.tank", "oxidizer_tank", &a, b.mass_kg));
            }
            PropellantPart::Grain { .. } => {
                let (a, b) = (mass.grain_state(&at_ignition), mass.grain_state(&empty));
                let (a, b) = (a.unwrap_or_default().props, b.unwrap_or_default().props);
                report.components.push(item("motor.grain", "fuel_grain", &a, b.mass_kg));
            }
        }
    }
}

/// A staged vehicle's budget: the stack at the launch, every stage's
/// components with the first stage's motor, and the motors of the stages above
/// riding loaded and unlit (as the staged flight carries them,
/// [`build::stages::loaded_motors_in_stack`]).
fn staged_vehicle_report(case: &Case) -> SdpsResult<VehicleReport> {
    let cases = build::stages::stage_cases(case)?;
    let stack = &cases.stack[0];
    let mut report = vehicle_report(stack)?;
    let unlit = build::stages::loaded_motors_in_stack(&cases)?;
    let names = case
        .stages
        .iter()
        .skip(1)
        .map(|s| s.name.clone())
        .chain([case.name.clone()]);
    let mut carried = MassProperties::ZERO;
    for (name, m) in names.zip(&unlit[1..]) {
        if m.mass_kg > 0.0 {
            let line = format!("motor of {name} (loaded, unlit)");
            report.components.push(item(&line, "motor", m, m.mass_kg));
            carried = carried + *m;
        }
    }
    let mut mass = build::mass(stack)?;
    mass.dry = mass.dry + carried;
    let motor = build::motor(stack)?;
    let sample = motor.as_ref().map(|m| m.ignition_sample()).unwrap_or_default();
    let (cp, d_ref) = (report.cp_station_m, report.reference_diameter_m);
    report.ignition = totals(&mass.mass_at(0.0, &[], &sample), cp, d_ref);
    report.burnout = totals(&mass.mass_at(0.0, &[], &PropulsionSample::default()), cp, d_ref);
    report.name = case.name.clone();
    let stages: Vec<&str> = case.stages.iter().map(|s| s.name.as_str()).collect();
    report.notes.push(format!(
        "a staged vehicle: the stack at the launch ({} below the upper stage); \"burnout\" is the first \
         stage's, the motors above that light after a separation still loaded",
        stages.join(", ")
    ));
    Ok(report)
}

/// The budget, totals and outline of a case's vehicle.
pub fn vehicle_report(case: &Case) -> SdpsResult<VehicleReport> {
    if !case.stages.is_empty() {
        return staged_vehicle_report(case);
    }
    let d_ref = case
        .vehicle
        .reference_diameter_m
        .unwrap_or_else(|| (4.0 * build::reference_area_m2(case) / PI).sqrt());
    let (cp, cp_mach) = centre_of_pressure(case)?;
    let mass = build::mass(case)?;
    let motor = build::motor(case)?;
    let propellant = motor.as_ref().map_or(0.0, |m| m.initial_propellant_mass_kg());
    // At ignition the motor's own propellant state (a hybrid's tank and grain as
    // it fills them); at burnout nothing is left, every part drains empty.
    let ignition_sample = match &motor {
        Some(m) => m.ignition_sample(),
        None => PropulsionSample::default(),
    };
    let ignition = mass.mass_at(0.0, &[], &ignition_sample);
    let burnout = mass.mass_at(0.0, &[], &PropulsionSample::default());
    let length = build::vehicle_length_m(case);
    let mut report = VehicleReport {
        name: case.name.clone(),
        source: "components",
        reference_diameter_m: d_ref,
        length_m: length,
        components: Vec::new(),
        ignition: totals(&ignition, cp, d_ref),
        burnout: totals(&burnout, cp, d_ref),
        oxidizer_mass_kg: 0.0,
        fuel_mass_kg: 0.0,
        propellant_mass_kg: propellant,
        cp_station_m: cp,
        cp_mach,
        outlines: Vec::new(),
        notes: Vec::new(),
    };
    match vehicle_parts(case)? {
        Some(parts) => {
            from_components(case, &parts, &mass, &mut report)?;
            if !parts.holds_propellant() {
                propellant_items(&mass, &ignition_sample, propellant, &mut report);
            }
        }
        None => {
            report.source = "mass";
            let given = case.vehicle.mass.as_ref().map_or(0.0, |m| m.mass_kg);
            let station = case.vehicle.mass.as_ref().map_or(0.0, |m| m.cg_station_m);
            let dry = MassProperties::point(given, Vector3::new(-station, 0.0, 0.0));
            report.components.push(item("vehicle.mass", "given", &dry, dry.mass_kg));
            propellant_items(&mass, &ignition_sample, propellant, &mut report);
            let r = 0.5 * d_ref;
            report.outlines.push(Outline {
                name: "vehicle (mass properties given)".into(),
                role: "body",
                polygons: vec![rectangle(0.0, length, -r, r)],
            });
        }
    }
    if build::motor_set::is_motor_set(case) {
        // A set of motors: each copy's hardware at its place (the mass model's parts).
        let mut lines = Vec::new();
        for (label, props, line) in build::motor_set::motor_set_hardware(case)? {
            report.components.push(item(
                &format!("motor hardware ({label})"),
                "tube",
                &props,
                props.mass_kg,
            ));
            if !lines.contains(&line) {
                lines.push(line);
            }
        }
        report.notes.extend(lines);
    } else if let Some(h) = build::curve_motor::hardware(case)? {
        report
            .components
            .push(item("motor hardware", "tube", &h.body, h.body.mass_kg));
        let r = h.placement.radius_m.max(0.25 * d_ref);
        let (x0, x1) = (h.placement.fore_station_m, h.placement.nozzle_exit_station_m);
        report.outlines.push(Outline {
            name: "motor hardware".into(),
            role: "motor",
            polygons: vec![rectangle(x0, x1, r - 0.1 * r, r), rectangle(x0, x1, -r, -r + 0.1 * r)],
        });
        report.notes.push(h.line);
    }
    if cp.is_none() {
        if let Err(e) = build::aerodynamics(case) {
            report.notes.push(format!("no centre of pressure: {e}"));
        }
    }
    if report.oxidizer_mass_kg + report.fuel_mass_kg == 0.0 {
        // A hybrid's tank and grain as the motor fills them, else the motor section's split.
        let m = &case.motor;
        report.oxidizer_mass_kg = m.oxidizer_mass_kg.unwrap_or(mass.oxidizer_mass_kg);
        report.fuel_mass_kg = m.fuel_mass_kg.unwrap_or(mass.fuel_mass_kg);
    }
    Ok(report)
}
