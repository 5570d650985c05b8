//! The mass model of a case.

use super::component_mass::{sample, ComponentMass};
use super::parts::vehicle_parts;
use super::on_axis;
use crate::case::derived::{inertia_tensor, propellant_mass_kg, reference_diameter_m};
use crate::case::{Case, MotorKind};
use crate::dynamics::models::{MassModel, MassSample};
use crate::error::{SdpsError, SdpsResult};
use crate::flight::hybrid::HybridMass;
use crate::flight::motor::DryPlusPropellant;
use nalgebra::Matrix3;

/// The dry vehicle plus the hybrid motor's tank contents and grain, placed
/// where the motor section puts them (for cases with `vehicle.mass`).
pub fn hybrid_mass(case: &Case) -> SdpsResult<HybridMass> {
    let m = case
        .vehicle
        .mass
        .as_ref()
        .ok_or_else(|| SdpsError::Config("vehicle.mass: missing".into()))?;
    let dry = crate::vehicle::MassProperties::new(m.mass_kg, on_axis(m.cg_station_m), inertia_tensor(m));
    let (Some(t), Some(g)) = (&case.motor.tank, &case.motor.grain) else {
        return Err(SdpsError::Config(
            "motor.tank: missing: kind = \"hybrid\" needs [motor.tank] and [motor.grain]".into(),
        ));
    };
    let geometry = super::motor::tank_geometry(t, reference_diameter_m(case))?;
    let config = super::motor::hybrid_config(&case.motor, reference_diameter_m(case))?;
    Ok(HybridMass {
        dry,
        tank: crate::vehicle::OxidizerTank::new(t.position_m, geometry.length_m, geometry.inner_radius_m),
        grain: crate::vehicle::FuelGrain::new(
            g.position_m,
            g.length_m,
            g.outer_diameter_m / 2.0,
            config.grain.fuel_density_kg_m3 * g.ports as f64,
        ),
    })
}

/// Mass model: the components with their propellant parts
/// ([`ComponentMass`]); a hybrid motor's own tank and grain on `vehicle.mass`
/// ([`HybridMass`]); or the dry vehicle (given or composed from components)
/// plus the propellant as a draining point mass.
pub fn mass(case: &Case) -> SdpsResult<Box<dyn MassModel>> {
    let parts = vehicle_parts(case)?;
    if case.motor.kind == MotorKind::Hybrid && parts.is_none() {
        return Ok(Box::new(hybrid_mass(case)?));
    }
    let (dry, dry_station) = match (parts, &case.vehicle.mass) {
        (Some(parts), _) if parts.holds_propellant() => return Ok(Box::new(ComponentMass::from_parts(&parts)?)),
        (Some(parts), _) => {
            let props = parts.fixed_mass_properties()?;
            (sample(&props, Matrix3::zeros()), props.cg_station_m())
        }
        (None, Some(m)) => (
            MassSample {
                mass_kg: m.mass_kg,
                cg_body_m: on_axis(m.cg_station_m),
                inertia_kg_m2: inertia_tensor(m),
                inertia_rate_kg_m2_s: Matrix3::zeros(),
            },
            m.cg_station_m,
        ),
        (None, None) => return Err(SdpsError::Config("vehicle.mass: missing".into())),
    };
    let station = case.motor.propellant_cg_station_m.unwrap_or(dry_station);
    if propellant_mass_kg(case) > 0.0
        && case.motor.propellant_cg_station_m.is_none()
        && case.motor.kind != MotorKind::None
    {
        return Err(SdpsError::Config(
            "motor.propellant_cg_station_m: missing: where the propellant sits (m aft of the nose tip)".into(),
        ));
    }
    Ok(Box::new(DryPlusPropellant {
        dry,
        propellant_cg_body_m: on_axis(station),
    }))
}
