//! The aerodynamic model of a case, and where each of its coefficients comes from:
//!
//! | the case gives                              | drag       | normal force, CP, damping |
//! |---------------------------------------------|------------|---------------------------|
//! | `[[vehicle.components]]` only               | estimated from the components | the same |
//! | `[aerodynamics.geometry]` (no components)   | estimated from the geometry   | the same |
//! | a table with a normal force                 | the table  | the table (missing columns: the constants, else none) |
//! | a drag-only table and components            | the table  | estimated from the components |
//! | a drag-only table and `cn_alpha_per_rad`    | the table  | the constants             |
//! | a drag-only table and nothing else          | an error: the vehicle would fly without a normal force |
//! | `cd` (constants)                            | constant   | the constants, else none  |
//!
//! The table is an explicit override of the components' estimate. The choice is
//! reported in the flight's summary ([`AeroSources`]), with the defaults it assumed.

use super::parts::vehicle_parts;
use crate::aero::{
    estimate_table, AeroTable, CoefficientScale, ComponentSurface, DragOverride, Estimate, EstimateGrid, Reference,
    TableAero,
};
use crate::case::derived::{reference_area_m2, reference_lengths_m};
use crate::case::{AeroConfig, Case};
use crate::dynamics::models::{AeroModel, ConstantAero};
use crate::error::{SdpsError, SdpsResult};
use crate::flight::summary::{
    AeroSources, SOURCE_COMPONENTS, SOURCE_CONSTANT, SOURCE_GEOMETRY, SOURCE_NONE, SOURCE_TABLE,
};
use nalgebra::Vector3;

/// The aerodynamics a flight flies, where its coefficients come from, and the
/// defaults that were assumed for it.
pub struct FlownAero {
    pub model: Box<dyn AeroModel>,
    pub sources: AeroSources,
    pub assumptions: Vec<String>,
}

/// Aerodynamics model.
pub fn aerodynamics(case: &Case) -> SdpsResult<Box<dyn AeroModel>> {
    Ok(flown_aerodynamics(case)?.model)
}

/// The damping derivatives' sources: from the model's table when it has the
/// column, else the case's constant, else none (undamped about that axis).
fn damping_source(case: &Case, table: Option<(&AeroTable, &'static str)>, assumptions: &mut Vec<String>) -> String {
    let a = &case.aerodynamics;
    let mut per = Vec::new();
    for (name, coef, constant, axis) in [
        ("clp", crate::aero::Coef::Clp, a.clp, "roll"),
        ("cmq", crate::aero::Coef::Cmq, a.cmq, "pitch"),
        ("cnr", crate::aero::Coef::Cnr, a.cnr, "yaw"),
    ] {
        let source = match table {
            Some((t, word)) if t.has(coef) => word,
            _ if constant.is_some() => SOURCE_CONSTANT,
            _ => {
                assumptions.push(format!(
                    "aerodynamics.{name}: none (no {name} column and no constant): undamped in {axis}"
                ));
                SOURCE_NONE
            }
        };
        per.push((name, source));
    }
    if per.iter().all(|p| p.1 == per[0].1) {
        per[0].1.to_string()
    } else {
        per.iter()
            .map(|(n, s)| format!("{n}: {s}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn scale(a: &AeroConfig) -> CoefficientScale {
    CoefficientScale {
        cd: a.scale.cd,
        cn: a.scale.cn,
        cm: a.scale.cm,
        damping: a.scale.damping,
    }
}

/// The aerodynamics of a checked case (see the module docs for the choice).
pub fn flown_aerodynamics(case: &Case) -> SdpsResult<FlownAero> {
    let a = &case.aerodynamics;
    let area = reference_area_m2(case);
    let lengths = reference_lengths_m(case);
    let s = scale(a);
    let damping = Vector3::new(a.clp.unwrap_or(0.0), a.cmq.unwrap_or(0.0), a.cnr.unwrap_or(0.0));
    let has_components = !case.vehicle.components.is_empty();
    let estimate_word = if a.geometry.is_some() {
        SOURCE_GEOMETRY
    } else {
        SOURCE_COMPONENTS
    };
    let table_aero = |table: AeroTable| TableAero {
        table,
        reference_area_m2: area,
        reference_length_m: lengths,
        cn_alpha_default_per_rad: a.cn_alpha_per_rad.unwrap_or(0.0),
        cp_station_default_m: a.cp_station_m,
        damping_default_per_rad: damping,
        scale: s,
    };
    let mut assumptions = Vec::new();
    if let Some(file) = &a.table {
        let path = case.resolve(file);
        let mut table = AeroTable::from_path(&path)?;
        let mut name = file.clone();
        if let Some(on) = &a.power_on_table {
            let on_path = case.resolve(on);
            let on_table = AeroTable::from_path(&on_path)?;
            table = crate::aero::import::merge_power(&table, &on_table, &on_path)?;
            name = format!("{file} (power off), {on} (power on)");
        }
        if let Some(length) = case.vehicle.length_m {
            table.check_cp_within(&path, length)?;
        }
        let drag = table_aero(table);
        if !drag.table_has_normal_force() && a.cn_alpha_per_rad.is_none() {
            if !has_components {
                return Err(SdpsError::Config(format!(
                    "aerodynamics.table: {file} gives the drag only (no cn, cn_alpha_per_rad or cl column):                      describe the vehicle as [[vehicle.components]] to estimate its normal force and CP,                      or give aerodynamics.cn_alpha_per_rad and aerodynamics.cp_station_m"
                )));
            }
            // The drag from the table, the rest from the components.
            let estimate = estimated_aerodynamics(case)?;
            assumptions.extend(estimate_assumptions(case));
            let rest = table_aero(estimate.table);
            let damping = damping_source(case, Some((&rest.table, SOURCE_COMPONENTS)), &mut assumptions);
            return Ok(FlownAero {
                model: Box::new(DragOverride { drag, rest }),
                sources: AeroSources {
                    kind: "mixed".into(),
                    table: Some(name),
                    drag: SOURCE_TABLE.into(),
                    normal_force: SOURCE_COMPONENTS.into(),
                    centre_of_pressure: SOURCE_COMPONENTS.into(),
                    damping,
                },
                assumptions,
            });
        }
        let t = &drag.table;
        let normal = if drag.table_has_normal_force() {
            SOURCE_TABLE
        } else {
            SOURCE_CONSTANT
        };
        let cp = if t.has_cp() {
            SOURCE_TABLE
        } else if a.cp_station_m.is_some() {
            SOURCE_CONSTANT
        } else {
            SOURCE_NONE
        };
        let damping = damping_source(case, Some((t, SOURCE_TABLE)), &mut assumptions);
        return Ok(FlownAero {
            model: Box::new(drag),
            sources: AeroSources {
                kind: if normal == SOURCE_TABLE { "table" } else { "mixed" }.into(),
                table: Some(name),
                drag: SOURCE_TABLE.into(),
                normal_force: normal.into(),
                centre_of_pressure: cp.into(),
                damping,
            },
            assumptions,
        });
    }
    if a.geometry.is_some() || (a.cd.is_none() && has_components) {
        let estimate = estimated_aerodynamics(case)?;
        assumptions.extend(estimate_assumptions(case));
        let model = table_aero(estimate.table);
        let damping = damping_source(case, Some((&model.table, estimate_word)), &mut assumptions);
        return Ok(FlownAero {
            model: Box::new(model),
            sources: AeroSources {
                kind: "estimated".into(),
                table: None,
                drag: estimate_word.into(),
                normal_force: estimate_word.into(),
                centre_of_pressure: estimate_word.into(),
                damping,
            },
            assumptions,
        });
    }
    // Constant coefficients: the normal-force slope acts as lift and side-force slope.
    let cn_alpha = s.cn * a.cn_alpha_per_rad.unwrap_or(0.0);
    let constant_or_none = |given: bool| if given { SOURCE_CONSTANT } else { SOURCE_NONE };
    let damping_word = damping_source(case, None, &mut assumptions);
    Ok(FlownAero {
        model: Box::new(ConstantAero {
            reference_area_m2: area,
            reference_length_m: lengths,
            cd: s.cd * a.cd.unwrap_or(0.0),
            cl_alpha_per_rad: cn_alpha,
            cy_beta_per_rad: cn_alpha,
            cp_station_m: a.cp_station_m,
            clp: s.damping * damping.x,
            cmq: s.damping * damping.y,
            cnr: s.damping * damping.z,
        }),
        sources: AeroSources {
            kind: "constant".into(),
            table: None,
            drag: constant_or_none(a.cd.is_some()).into(),
            normal_force: constant_or_none(a.cn_alpha_per_rad.is_some()).into(),
            centre_of_pressure: constant_or_none(a.cp_station_m.is_some()).into(),
            damping: damping_word,
        },
        assumptions,
    })
}

/// The defaults an estimate from the components assumes: the roughness of
/// the outer components that give no finish.
fn estimate_assumptions(case: &Case) -> Vec<String> {
    if case.aerodynamics.geometry.is_some() {
        return Vec::new();
    }
    // Rail buttons take no finish (no skin friction, as in OpenRocket).
    let outer = |c: &&crate::case::vehicle::ComponentConfig| {
        c.shape.is_outer() && c.shape != crate::case::vehicle::ComponentShape::RailButton
    };
    let unfinished: Vec<&str> = case
        .vehicle
        .components
        .iter()
        .filter(outer)
        .filter(|c| c.surface_roughness_m().is_none())
        .map(|c| c.name.as_str())
        .collect();
    if unfinished.is_empty() {
        return Vec::new();
    }
    vec![format!(
        "vehicle.components ({}): finish regular paint, {:.0} um roughness",
        unfinished.join(", "),
        DEFAULT_ROUGHNESS_M * 1e6
    )]
}

/// Roughness of a painted surface, m (OpenRocket's "regular paint").
pub const DEFAULT_ROUGHNESS_M: f64 = 60e-6;

/// The table estimated from `aerodynamics.geometry`, on the default grid, with
/// the damping about the dry vehicle's CG.
pub fn estimated_aerodynamics(case: &Case) -> SdpsResult<Estimate> {
    let from_components;
    let geometry = match (&case.aerodynamics.geometry, vehicle_parts(case)?) {
        (Some(g), _) => g,
        (None, Some(parts)) => {
            // The outer shape of the components (nose, tubes, transitions, fins),
            // each with its own finish (default: regular paint) and the fins with
            // their cross-section, and the nozzle exit diameter when given.
            let surface = |name: &str| {
                let c = case.vehicle.components.iter().find(|c| c.name == name);
                ComponentSurface {
                    roughness_m: c.and_then(|c| c.surface_roughness_m()),
                    fin_profile: c.and_then(|c| c.cross_section),
                    cant_deg: c.and_then(|c| c.cant_deg),
                    cd_override: c.and_then(|c| c.cd_override),
                }
            };
            from_components = crate::aero::AeroGeometry::from_vehicle(
                &parts.fixed_vehicle(),
                DEFAULT_ROUGHNESS_M,
                case.motor.nozzle.as_ref().map_or(0.0, |n| n.exit_diameter_m),
                &surface,
            )?;
            &from_components
        }
        (None, None) => {
            return Err(SdpsError::Config(
                "aerodynamics.geometry: missing: the outer geometry to estimate the aerodynamics from".into(),
            ))
        }
    };
    let reference = Reference {
        area_m2: reference_area_m2(case),
        diameter_m: reference_lengths_m(case).y,
        cg_station_m: dry_cg_station_m(case)?,
    };
    let grid = EstimateGrid {
        altitude_m: case.aerodynamics.estimate_altitude_m,
        ..EstimateGrid::default()
    };
    estimate_table(geometry, &reference, &grid)
}

/// Centre of mass of the empty vehicle, m aft of the nose tip.
pub fn dry_cg_station_m(case: &Case) -> SdpsResult<f64> {
    match (&case.vehicle.mass, vehicle_parts(case)?) {
        (Some(m), _) => Ok(m.cg_station_m),
        (None, Some(parts)) => Ok(parts.fixed_mass_properties()?.cg_station_m()),
        (None, None) => Err(SdpsError::Config("vehicle.mass: missing".into())),
    }
}
