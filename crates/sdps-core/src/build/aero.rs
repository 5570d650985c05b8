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
//!
//! Rate derivatives (docs/models/aero-rates.md): a table's cmq, cnr, cn_q, cy_r
//! are about `aerodynamics.damping_reference_m` when the case gives it (moved to
//! the current CG in flight), else about the current CG as they are (the summary
//! says so). An estimate's are about the dry CG ([`Reference::cg_station_m`]):
//! once the estimate gives `cn_q` they are moved from there
//! ([`estimate_damping_reference_m`]).

use super::parts::vehicle_parts;
use crate::aero::{
    estimate_table_with_pods, AeroTable, Coef, CoefficientScale, ComponentSurface, DragOverride, Estimate,
    EstimateGrid, PodGeometry, Reference, TableAero,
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
    /// The pitch and yaw axes that have no aerodynamic damping although the
    /// aerodynamics has a static moment to damp, each with why (no derivative,
    /// zero at every node, a zero damping scale): for the "undamped" warning.
    pub undamped_axes: Vec<String>,
}

const DAMPING_REFERENCE_KEY: &str = "aerodynamics.damping_reference_m";

/// Aerodynamics model.
pub fn aerodynamics(case: &Case) -> SdpsResult<Box<dyn AeroModel>> {
    Ok(flown_aerodynamics(case)?.model)
}

/// The damping derivatives' sources: from the model's table when it has the
/// column, else the case's constant, else none (undamped about that axis);
/// the yaw damping of a model that flies the pitch pair in yaw is the pitch
/// damping's source.
fn damping_source(case: &Case, table: Option<(&TableAero, &'static str)>, assumptions: &mut Vec<String>) -> String {
    let a = &case.aerodynamics;
    let yaw_from_pitch = table.is_some_and(|(m, _)| m.damping_reference.as_ref().is_some_and(|r| r.yaw_from_pitch));
    let mut per: Vec<(&str, &str)> = Vec::new();
    for (name, coef, constant, axis) in [
        ("clp", Coef::Clp, a.clp, "roll"),
        ("cmq", Coef::Cmq, a.cmq, "pitch"),
        ("cnr", Coef::Cnr, a.cnr, "yaw"),
    ] {
        let source = match table {
            _ if name == "cnr" && yaw_from_pitch => per[1].1,
            Some((m, word)) if m.table.has(coef) => word,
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

pub(super) static TABLE_FILES: super::file_cache::FileCache<AeroTable> = super::file_cache::FileCache::new();

/// An aerodynamic table file, parsed once while it is unchanged on disk
/// ([`super::file_cache`]).
fn table_file(path: &std::path::Path) -> SdpsResult<AeroTable> {
    TABLE_FILES.get(
        path,
        |p| super::file_cache::read_text(p, "the aerodynamics table"),
        AeroTable::from_str_any,
    )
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
        damping_reference: None,
    };
    let mut assumptions = Vec::new();
    if let Some(file) = &a.table {
        let path = case.resolve(file);
        let mut table = table_file(&path)?;
        let mut name = file.clone();
        if let Some(on) = &a.power_on_table {
            let on_path = case.resolve(on);
            let on_table = table_file(&on_path)?;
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
            if let Some(station) = a.damping_reference_m {
                return Err(SdpsError::invalid(
                    DAMPING_REFERENCE_KEY,
                    station,
                    format!(
                        "no value with the drag-only table {file}: the damping is estimated from the components, \
                         about their own reference"
                    ),
                ));
            }
            // The drag from the table, the rest from the components.
            let estimate = estimated_aerodynamics(case)?;
            assumptions.extend(estimate_assumptions(case));
            let rest = estimate_rates(case, table_aero(estimate.table), &mut assumptions)?;
            let damping = damping_source(case, Some((&rest, SOURCE_COMPONENTS)), &mut assumptions);
            let undamped_axes = undamped_axes(case, Some(&rest));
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
                undamped_axes,
            });
        }
        let drag = table_rates(case, drag, &mut assumptions)?;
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
        let damping = damping_source(case, Some((&drag, SOURCE_TABLE)), &mut assumptions);
        let undamped_axes = undamped_axes(case, Some(&drag));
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
            undamped_axes,
        });
    }
    if a.geometry.is_some() || (a.cd.is_none() && has_components) {
        let estimate = estimated_aerodynamics(case)?;
        assumptions.extend(estimate_assumptions(case));
        let model = estimate_rates(case, table_aero(estimate.table), &mut assumptions)?;
        let damping = damping_source(case, Some((&model, estimate_word)), &mut assumptions);
        let undamped_axes = undamped_axes(case, Some(&model));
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
            undamped_axes,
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
        undamped_axes: undamped_axes(case, None),
    })
}

/// A case's table with its rate derivatives about `aerodynamics.damping_reference_m`
/// when the case gives it; otherwise the summary says they are taken about the
/// current CG.
fn table_rates(case: &Case, model: TableAero, assumptions: &mut Vec<String>) -> SdpsResult<TableAero> {
    let a = &case.aerodynamics;
    if let Some(station) = a.damping_reference_m {
        if !model.table.has(Coef::Cmq) && a.cmq.is_none() {
            return Err(SdpsError::invalid(
                DAMPING_REFERENCE_KEY,
                station,
                "a table with a 'cmq' column, or aerodynamics.cmq: there is no pitch damping to move to the CG",
            ));
        }
        return model.with_damping_reference(station, a.cnr.is_some());
    }
    if model.table_has_rate_derivatives_about_a_point() {
        let columns: Vec<&str> = [Coef::Cmq, Coef::Cnr, Coef::CnQ, Coef::CyR]
            .into_iter()
            .filter(|c| model.table.has(*c))
            .map(Coef::name)
            .collect();
        assumptions.push(format!(
            "{DAMPING_REFERENCE_KEY}: not given: the table's {} taken about the current CG, wherever it moves",
            match columns.len() {
                1 => format!("{} is", columns[0]),
                _ => format!("{} are", columns.join(", ")),
            }
        ));
    }
    Ok(model)
}

/// The station an estimate's rate derivatives are about: the dry CG the
/// estimator takes them about ([`Reference::cg_station_m`]), once the estimate
/// gives `cn_q` (without it the transfer of Cm_q is not defined); `None`
/// before that. This is where the estimator's reference CG reaches the flight.
pub fn estimate_damping_reference_m(case: &Case, estimate: &AeroTable) -> SdpsResult<Option<f64>> {
    if estimate.has(Coef::CnQ) {
        Ok(Some(dry_cg_station_m(case)?))
    } else {
        Ok(None)
    }
}

/// An estimate with its rate derivatives moved from the dry CG, or, while it
/// gives no `cn_q`, taken about the current CG (and the summary says so).
fn estimate_rates(case: &Case, model: TableAero, assumptions: &mut Vec<String>) -> SdpsResult<TableAero> {
    if let Some(station) = estimate_damping_reference_m(case, &model.table)? {
        return model.with_damping_reference(station, case.aerodynamics.cnr.is_some());
    }
    if model.table_has_rate_derivatives_about_a_point() {
        let key = if case.aerodynamics.geometry.is_some() {
            "aerodynamics.geometry"
        } else {
            "vehicle.components"
        };
        assumptions.push(format!(
            "{key}: the estimated damping is about the dry CG ({:.3} m aft of the tip) and taken about the current \
             CG, wherever it moves",
            dry_cg_station_m(case)?
        ));
    }
    Ok(model)
}

/// The pitch and yaw axes without aerodynamic damping although the
/// aerodynamics has a static moment for it to damp (a normal force away from
/// the CG), each with why. `model`: the table whose damping flies (`None`:
/// constant coefficients). A derivative moved from a reference point damps
/// wherever its moment or its rate force is nonzero.
fn undamped_axes(case: &Case, model: Option<&TableAero>) -> Vec<String> {
    let a = &case.aerodynamics;
    let constant_slope = a.cn_alpha_per_rad.unwrap_or(0.0) != 0.0;
    let static_moment = match model {
        Some(m) => m.table_has_normal_force() || constant_slope,
        None => constant_slope && a.cp_station_m.is_some(),
    };
    if !static_moment {
        return Vec::new();
    }
    if a.scale.damping == 0.0 {
        return vec![
            "pitch (aerodynamics.scale.damping = 0)".into(),
            "yaw (aerodynamics.scale.damping = 0)".into(),
        ];
    }
    let reference = model.and_then(|m| m.damping_reference.as_ref());
    // Largest magnitude of an axis's derivative: the table's column, else the constant.
    let largest = |coef: Coef, constant: Option<f64>| -> Option<f64> {
        model.and_then(|m| m.table.max_abs(coef)).or(constant.map(f64::abs))
    };
    let mut out = Vec::new();
    for (axis, moment, force, constant) in [
        ("pitch", Coef::Cmq, Coef::CnQ, a.cmq),
        ("yaw", Coef::Cnr, Coef::CyR, a.cnr),
    ] {
        let (moment, force) = match reference {
            Some(r) if r.yaw_from_pitch && axis == "yaw" => (Coef::Cmq, Coef::CnQ),
            _ => (moment, force),
        };
        let constant = if moment == Coef::Cmq { a.cmq } else { constant };
        let name = moment.name();
        match largest(moment, constant) {
            None => out.push(format!("{axis} (no {name})")),
            Some(0.0) => {
                let moved = reference.is_some() && model.and_then(|t| t.table.max_abs(force)).unwrap_or(0.0) > 0.0;
                if !moved {
                    out.push(format!("{axis} ({name} is zero everywhere)"));
                }
            }
            Some(_) => {}
        }
    }
    out
}

/// The defaults an estimate from the components assumes: the roughness of
/// the outer components that give no finish, and a single off-axis pod's
/// forces taken on the axis.
fn estimate_assumptions(case: &Case) -> Vec<String> {
    if case.aerodynamics.geometry.is_some() {
        return Vec::new();
    }
    // A single pod off the axis: its normal force acts at its station on the axis (as
    // OpenRocket moves every instance's CP onto the axis); the moment of its offset is left out.
    let mut out: Vec<String> = case
        .vehicle
        .pods
        .iter()
        .filter(|p| p.count == 1 && p.radial_offset_m > 0.0)
        .filter(|p| {
            case.vehicle
                .components
                .iter()
                .any(|c| c.pod.as_deref() == Some(p.name.as_str()))
        })
        .map(|p| {
            format!(
                "vehicle.pods.{}: one pod {} m off the axis: its normal and drag forces are taken on the axis \
                 (no roll or yaw moment from its offset, as in OpenRocket)",
                p.name, p.radial_offset_m
            )
        })
        .collect();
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
    if !unfinished.is_empty() {
        out.push(format!(
            "vehicle.components ({}): finish regular paint, {:.0} um roughness",
            unfinished.join(", "),
            DEFAULT_ROUGHNESS_M * 1e6
        ));
    }
    out
}

/// Roughness of a painted surface, m (OpenRocket's "regular paint").
pub const DEFAULT_ROUGHNESS_M: f64 = 60e-6;

/// The table estimated from `aerodynamics.geometry`, on the default grid, with
/// the damping about the dry vehicle's CG.
pub fn estimated_aerodynamics(case: &Case) -> SdpsResult<Estimate> {
    let from_components;
    let mut pods = Vec::new();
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
                &parts.main_body_vehicle(),
                DEFAULT_ROUGHNESS_M,
                case.motor.nozzle.as_ref().map_or(0.0, |n| n.exit_diameter_m),
                &surface,
            )?;
            // Each pod set's pod, the same surfaces by component name.
            for set in &case.vehicle.pods {
                let pod = parts.pod_vehicle(&set.name);
                if pod.components.is_empty() {
                    continue; // a set of another stage's body
                }
                pods.push(PodGeometry::from_vehicle(
                    &set.name,
                    set.count,
                    set.radial_offset_m,
                    &pod,
                    DEFAULT_ROUGHNESS_M,
                    &surface,
                )?);
            }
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
    estimate_table_with_pods(geometry, &pods, &reference, &grid)
}

/// Centre of mass of the empty vehicle, m aft of the nose tip.
pub fn dry_cg_station_m(case: &Case) -> SdpsResult<f64> {
    match (&case.vehicle.mass, vehicle_parts(case)?) {
        (Some(m), _) => Ok(m.cg_station_m),
        (None, Some(parts)) => Ok(parts.fixed_mass_properties()?.cg_station_m()),
        (None, None) => Err(SdpsError::Config("vehicle.mass: missing".into())),
    }
}
