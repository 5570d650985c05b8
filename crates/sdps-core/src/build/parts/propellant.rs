//! The propellant a vehicle's components hold (a `fuel_grain`, an
//! `oxidizer_tank`), filled in and checked against the `[motor]` section.

use super::VehicleParts;
use crate::case::{Case, MotorKind};
use crate::error::{SdpsError, SdpsResult};
use crate::vehicle::COMPONENTS_KEY;

/// Fills in the propellant masses and checks them against the motor section.
pub(super) fn propellant(case: &Case, parts: &mut VehicleParts) -> SdpsResult<()> {
    let m = &case.motor;
    let grain = parts.grain().map(|(p, g, r)| (p.name.clone(), g.mass_kg(r)));
    let tank = parts.tank().map(|(p, t, l, v)| (p.name.clone(), t, l, v));
    if grain.is_none() && tank.is_none() {
        return Ok(());
    }
    let first = grain
        .as_ref()
        .map(|g| &g.0)
        .or(tank.as_ref().map(|t| &t.0))
        .cloned()
        .unwrap_or_default();
    if m.kind == MotorKind::None {
        return Err(SdpsError::Config(format!(
            "{COMPONENTS_KEY}.{first}: a propellant part needs a [motor] (kind = \"constant_thrust\" or \"curve\")"
        )));
    }
    if m.propellant_mass_kg.is_some() {
        return Err(SdpsError::Config(
            "motor.propellant_mass_kg: not used when the vehicle's components hold the propellant: \
             give oxidizer_mass_kg (the fuel is the fuel_grain's mass)"
                .into(),
        ));
    }
    if m.propellant_cg_station_m.is_some() {
        return Err(SdpsError::Config(
            "motor.propellant_cg_station_m: not used when the vehicle's components hold the propellant".into(),
        ));
    }
    match (&grain, m.fuel_mass_kg) {
        (Some((name, mass)), Some(given)) if (given - mass).abs() > 1e-6 * mass.max(1e-3) => {
            return Err(SdpsError::invalid(
                "motor.fuel_mass_kg",
                given,
                format!("the mass of the fuel_grain {COMPONENTS_KEY}.{name} ({mass} kg), or leave it out"),
            ))
        }
        (None, Some(given)) if given > 0.0 => {
            return Err(SdpsError::Config(format!(
                "motor.fuel_mass_kg: the vehicle has an oxidizer_tank but no fuel_grain component to hold {given} kg of fuel"
            )))
        }
        _ => {}
    }
    parts.fuel_mass_kg = grain.as_ref().map_or(0.0, |g| g.1);
    match (&tank, m.oxidizer_mass_kg) {
        (Some((name, t, rho_l, _)), Some(ox)) => {
            let full = rho_l * t.volume_m3();
            if ox > full {
                return Err(SdpsError::invalid(
                    "motor.oxidizer_mass_kg",
                    ox,
                    format!(
                        "at most {full:.3} kg: the oxidizer_tank {COMPONENTS_KEY}.{name} holds {:.5} m3, \
                         {full:.3} kg of liquid at {rho_l:.1} kg/m3",
                        t.volume_m3()
                    ),
                ));
            }
            parts.oxidizer_mass_kg = ox;
        }
        (Some((name, ..)), None) => {
            return Err(SdpsError::Config(format!(
                "motor.oxidizer_mass_kg: missing: the oxidizer_tank {COMPONENTS_KEY}.{name} needs the oxidizer mass"
            )))
        }
        (None, Some(ox)) if ox > 0.0 => {
            return Err(SdpsError::Config(format!(
                "motor.oxidizer_mass_kg: the vehicle has a fuel_grain but no oxidizer_tank component to hold {ox} kg of oxidizer"
            )))
        }
        _ => {}
    }
    Ok(())
}
