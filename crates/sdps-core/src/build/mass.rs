//! The mass model of a case: one [`VehicleMass`] over the empty vehicle and
//! the propellant parts, whichever the case gives. The whole decision is here:
//!
//! | empty vehicle from        | motor                        | propellant parts                                  |
//! |---------------------------|------------------------------|---------------------------------------------------|
//! | components with a grain/tank | constant thrust or curve  | `[Grain, Tank]` from the components                |
//! | components or `vehicle.mass` | hybrid                    | `[Tank, Grain]` from `[motor.tank]`/`[motor.grain]` at their stations |
//! | components or `vehicle.mass` | constant thrust or curve  | `[Point]` at `motor.propellant_cg_station_m` (a curve motor: default its middle) |
//! | either                    | none                         | none                                              |
//!
//! A curve motor's hardware joins the empty vehicle ([`super::curve_motor`]).

use super::motor::{hybrid_config, tank_geometry};
use super::on_axis;
use super::parts::vehicle_parts;
use crate::case::derived::{inertia_tensor, propellant_mass_kg, reference_diameter_m};
use crate::case::{Case, MotorKind};
use crate::error::{SdpsError, SdpsResult};
use crate::propulsion::n2o;
use crate::vehicle::{FuelGrain, MassProperties, OxidizerTank, PropellantPart, VehicleMass};

/// The empty vehicle: the rigid components composed, or `vehicle.mass`.
fn dry_vehicle(case: &Case) -> SdpsResult<MassProperties> {
    match (vehicle_parts(case)?, &case.vehicle.mass) {
        (Some(parts), _) => {
            let dry = parts.fixed_mass_properties()?;
            if parts.holds_propellant() && !(dry.mass_kg > 0.0 && dry.mass_kg.is_finite()) {
                return Err(SdpsError::Config(
                    "vehicle.components: the vehicle needs at least one rigid component with mass".into(),
                ));
            }
            Ok(dry)
        }
        (None, Some(m)) => Ok(MassProperties::new(
            m.mass_kg,
            on_axis(m.cg_station_m),
            inertia_tensor(m),
        )),
        (None, None) => Err(SdpsError::Config("vehicle.mass: missing".into())),
    }
}

/// The hybrid motor's tank and grain, placed where `[motor.tank]` and
/// `[motor.grain]` put them, with the tank densities of the filled motor.
fn hybrid_parts(case: &Case) -> SdpsResult<(Vec<PropellantPart>, f64, f64)> {
    let (Some(t), Some(g)) = (&case.motor.tank, &case.motor.grain) else {
        return Err(SdpsError::Config(
            "motor.tank: missing: kind = \"hybrid\" needs [motor.tank] and [motor.grain]".into(),
        ));
    };
    let d_ref = reference_diameter_m(case);
    let geometry = tank_geometry(t, d_ref)?;
    let config = hybrid_config(&case.motor, d_ref)?;
    let tank = OxidizerTank::new(t.position_m, geometry.length_m, geometry.inner_radius_m);
    let grain = FuelGrain::new(
        g.position_m,
        g.length_m,
        g.outer_diameter_m / 2.0,
        config.grain.fuel_density_kg_m3 * g.ports as f64,
    );
    // The tank's saturated liquid and vapour densities at the fill temperature
    // (ESDU 91022), for the proportional drain of a query that brings no motor
    // state; a flight always has the motor's own state. Building the motor here
    // would cost a tank fill and blowdown path per setup (2.5 ms).
    let saturated = n2o::saturation(n2o::check_temperature("motor.tank.temperature_k", t.temperature_k)?)?;
    let fuel = config.grain.fuel_mass_kg(config.grain.initial_port_radius_m);
    Ok((
        vec![
            PropellantPart::Tank {
                tank,
                liquid_density_kg_m3: saturated.liquid_density_kg_m3,
                vapour_density_kg_m3: saturated.vapour_density_kg_m3,
            },
            PropellantPart::Grain {
                grain,
                initial_port_radius_m: g.port_diameter_m / 2.0,
            },
        ],
        t.n2o_mass_kg,
        fuel,
    ))
}

/// The mass model of a checked case (see the module docs for the decision).
pub fn mass(case: &Case) -> SdpsResult<VehicleMass> {
    let mut dry = dry_vehicle(case)?;
    // A curve motor's hardware stays with the vehicle through the flight (a
    // set's is placed motor by motor below).
    if let Some(hardware) = super::curve_motor::hardware(case)?.filter(|_| !super::motor_set::is_motor_set(case)) {
        dry = dry + hardware.body;
    }
    if case.motor.kind == MotorKind::None {
        return Ok(VehicleMass::dry_only(dry));
    }
    if super::motor_set::is_motor_set(case) {
        if vehicle_parts(case)?.is_some_and(|p| p.holds_propellant()) {
            return Err(SdpsError::Config(
                "vehicle.components: a fuel grain or oxidizer tank component with a set of motors \
                 (motors, motor.count or an air start): give each motor its propellant instead"
                    .into(),
            ));
        }
        let (hardware, parts) = super::motor_set::motor_set_mass(case)?;
        return Ok(VehicleMass {
            dry: dry + hardware,
            parts,
            oxidizer_mass_kg: 0.0,
            fuel_mass_kg: 0.0,
        });
    }
    if case.motor.kind == MotorKind::Hybrid {
        let (parts, oxidizer, fuel) = hybrid_parts(case)?;
        return Ok(VehicleMass {
            dry,
            parts,
            oxidizer_mass_kg: oxidizer,
            fuel_mass_kg: fuel,
        });
    }
    if let Some(parts) = vehicle_parts(case)?.filter(|p| p.holds_propellant()) {
        // Grain before tank, whatever the components' order.
        let mut list = Vec::new();
        if let Some((_, grain, port_radius_m)) = parts.grain() {
            list.push(PropellantPart::Grain {
                grain,
                initial_port_radius_m: port_radius_m,
            });
        }
        if let Some((_, tank, liquid, vapour)) = parts.tank() {
            list.push(PropellantPart::Tank {
                tank,
                liquid_density_kg_m3: liquid,
                vapour_density_kg_m3: vapour,
            });
        }
        return Ok(VehicleMass {
            dry,
            parts: list,
            oxidizer_mass_kg: parts.oxidizer_mass_kg,
            fuel_mass_kg: parts.fuel_mass_kg,
        });
    }
    let station = if case.motor.kind == MotorKind::Curve {
        super::curve_motor::propellant_station_m(case)?
    } else {
        if propellant_mass_kg(case) > 0.0 && case.motor.propellant_cg_station_m.is_none() {
            return Err(SdpsError::Config(
                "motor.propellant_cg_station_m: missing: where the propellant sits (m aft of the nose tip)".into(),
            ));
        }
        case.motor.propellant_cg_station_m.unwrap_or(dry.cg_station_m())
    };
    Ok(VehicleMass {
        dry,
        parts: vec![PropellantPart::Point { station_m: station }],
        oxidizer_mass_kg: 0.0,
        fuel_mass_kg: 0.0,
    })
}

/// The mass model of a hybrid case (the same as [`mass`]).
#[deprecated(note = "use build::mass, which handles every motor kind")]
pub fn hybrid_mass(case: &Case) -> SdpsResult<VehicleMass> {
    mass(case)
}
