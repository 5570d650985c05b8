//! The aerodynamic model of a case: a coefficient table, the estimate from the
//! vehicle's components or from `[aerodynamics.geometry]`, or constant coefficients.

use super::parts::vehicle_parts;
use crate::aero::{estimate_table, AeroTable, CoefficientScale, Estimate, EstimateGrid, Reference, TableAero};
use crate::case::derived::{reference_area_m2, reference_lengths_m};
use crate::case::Case;
use crate::dynamics::models::{AeroModel, ConstantAero};
use crate::error::{SdpsError, SdpsResult};
use nalgebra::Vector3;

/// Aerodynamics model.
pub fn aerodynamics(case: &Case) -> SdpsResult<Box<dyn AeroModel>> {
    let a = &case.aerodynamics;
    let area = reference_area_m2(case);
    let lengths = reference_lengths_m(case);
    let s = CoefficientScale {
        cd: a.scale.cd,
        cn: a.scale.cn,
        cm: a.scale.cm,
        damping: a.scale.damping,
    };
    let damping = Vector3::new(a.clp.unwrap_or(0.0), a.cmq.unwrap_or(0.0), a.cnr.unwrap_or(0.0));
    let table = if let Some(file) = &a.table {
        let path = case.resolve(file);
        let mut table = AeroTable::from_path(&path)?;
        if let Some(on) = &a.power_on_table {
            let on_path = case.resolve(on);
            let on_table = AeroTable::from_path(&on_path)?;
            table = crate::aero::import::merge_power(&table, &on_table, &on_path)?;
        }
        if let Some(length) = case.vehicle.length_m {
            table.check_cp_within(&path, length)?;
        }
        Some(table)
    } else if a.geometry.is_some() || (a.cd.is_none() && !case.vehicle.components.is_empty()) {
        Some(estimated_aerodynamics(case)?.table)
    } else {
        None
    };
    if let Some(table) = table {
        return Ok(Box::new(TableAero {
            table,
            reference_area_m2: area,
            reference_length_m: lengths,
            cn_alpha_default_per_rad: a.cn_alpha_per_rad.unwrap_or(0.0),
            cp_station_default_m: a.cp_station_m,
            damping_default_per_rad: damping,
            scale: s,
        }));
    }
    // Constant coefficients: the normal-force slope acts as lift and side-force slope.
    let cn_alpha = s.cn * a.cn_alpha_per_rad.unwrap_or(0.0);
    Ok(Box::new(ConstantAero {
        reference_area_m2: area,
        reference_length_m: lengths,
        cd: s.cd * a.cd.unwrap_or(0.0),
        cl_alpha_per_rad: cn_alpha,
        cy_beta_per_rad: cn_alpha,
        cp_station_m: a.cp_station_m,
        clp: s.damping * damping.x,
        cmq: s.damping * damping.y,
        cnr: s.damping * damping.z,
    }))
}

/// The table estimated from `aerodynamics.geometry`, on the default grid, with
/// the damping about the dry vehicle's CG.
pub fn estimated_aerodynamics(case: &Case) -> SdpsResult<Estimate> {
    let from_components;
    let geometry = match (&case.aerodynamics.geometry, vehicle_parts(case)?) {
        (Some(g), _) => g,
        (None, Some(parts)) => {
            // The outer shape of the components (nose, tubes, transitions, fins),
            // with the default paint roughness and the nozzle exit diameter when given.
            from_components = crate::aero::AeroGeometry::from_vehicle(
                &parts.fixed_vehicle(),
                60e-6,
                case.motor.nozzle.as_ref().map_or(0.0, |n| n.exit_diameter_m),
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
