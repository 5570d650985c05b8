//! The hybrid motor of a case: the checks of its sections, which name the key
//! path (`motor.tank.n2o_mass_kg`, ...), and their conversion to the propulsion
//! model's configuration ([`HybridMotorConfig`]) and to the model itself.
//!
//! Stations (`position_m`) are the fore ends of the tank's inside and of the
//! grain, in m aft of the nose tip, as for vehicle components.

use crate::case::motor::{FuelName, InjectorModelName, TankSection, DEFAULT_C_STAR_EFFICIENCY};
use crate::case::{Case, MotorConfig};
use crate::error::{SdpsError, SdpsResult};
use crate::propulsion::grain::{self, GrainConfig, RegressionLaw};
use crate::propulsion::n2o;
use crate::propulsion::{
    HybridMotor, HybridMotorConfig, InjectorConfig, InjectorModel, NozzleConfig, TankConfig, TankFill,
};
use std::f64::consts::PI;

/// The tank's inside as a cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TankGeometry {
    pub volume_m3: f64,
    pub inner_radius_m: f64,
    pub length_m: f64,
}

fn positive(key: &str, v: f64) -> SdpsResult<f64> {
    crate::error::require_positive(key, v)
}

fn missing(key: &str, why: &str) -> SdpsError {
    SdpsError::Config(format!("{key}: missing: {why}"))
}

/// The tank geometry of a checked section; `fallback_diameter_m` is the
/// diameter of a tank given by its volume alone.
pub fn tank_geometry(t: &TankSection, fallback_diameter_m: f64) -> SdpsResult<TankGeometry> {
    let area = |d: f64| PI * d * d / 4.0;
    let (v, d, l) = match (t.volume_m3, t.inner_diameter_m, t.length_m) {
        (Some(v), None, None) => {
            let v = positive("motor.tank.volume_m3", v)?;
            (v, fallback_diameter_m, v / area(fallback_diameter_m))
        }
        (Some(v), Some(d), None) => {
            let (v, d) = (
                positive("motor.tank.volume_m3", v)?,
                positive("motor.tank.inner_diameter_m", d)?,
            );
            (v, d, v / area(d))
        }
        (Some(v), None, Some(l)) => {
            let (v, l) = (
                positive("motor.tank.volume_m3", v)?,
                positive("motor.tank.length_m", l)?,
            );
            (v, (4.0 * v / (PI * l)).sqrt(), l)
        }
        (None, Some(d), Some(l)) => {
            let (d, l) = (
                positive("motor.tank.inner_diameter_m", d)?,
                positive("motor.tank.length_m", l)?,
            );
            (area(d) * l, d, l)
        }
        (Some(_), Some(_), Some(_)) => {
            return Err(SdpsError::Config(
                "motor.tank: give two of volume_m3, inner_diameter_m, length_m, not all three".into(),
            ))
        }
        _ => {
            return Err(missing(
                "motor.tank.volume_m3",
                "give volume_m3, or inner_diameter_m and length_m",
            ))
        }
    };
    Ok(TankGeometry {
        volume_m3: v,
        inner_radius_m: d / 2.0,
        length_m: l,
    })
}

/// Renames a propulsion-model field ("tank.n2o_mass_kg") to its case key.
pub(crate) fn in_case(e: SdpsError) -> SdpsError {
    match e {
        SdpsError::InvalidValue { field, value, expected } if !field.starts_with("motor.") => SdpsError::InvalidValue {
            field: format!("motor.{field}"),
            value,
            expected,
        },
        other => other,
    }
}

/// The model configuration of a hybrid motor section (checked by [`validate_hybrid`]).
pub fn hybrid_config(m: &MotorConfig, fallback_diameter_m: f64) -> SdpsResult<HybridMotorConfig> {
    let need = |what: &str| {
        missing(
            &format!("motor.{what}"),
            &format!("kind = \"hybrid\" needs [motor.{what}]"),
        )
    };
    let tank = m.tank.as_ref().ok_or_else(|| need("tank"))?;
    let inj = m.injector.as_ref().ok_or_else(|| need("injector"))?;
    let gr = m.grain.as_ref().ok_or_else(|| need("grain"))?;
    let noz = m.nozzle.as_ref().ok_or_else(|| need("nozzle"))?;
    let geometry = tank_geometry(tank, fallback_diameter_m)?;
    let preset = match gr.propellant {
        FuelName::Paraffin => grain::paraffin_n2o(),
        FuelName::Htpb => grain::htpb_n2o(),
    };
    let law = RegressionLaw {
        a_si: gr.regression_a_si.unwrap_or(preset.law.a_si),
        n: gr.regression_n.unwrap_or(preset.law.n),
    };
    let throat = PI * noz.throat_diameter_m.powi(2) / 4.0;
    Ok(HybridMotorConfig {
        tank: TankConfig {
            volume_m3: geometry.volume_m3,
            vapour_gamma: tank.vapour_gamma,
        },
        fill: TankFill::MassAtTemperature {
            n2o_mass_kg: tank.n2o_mass_kg,
            temperature_k: tank.temperature_k,
        },
        injector: InjectorConfig {
            model: match inj.model {
                InjectorModelName::Spi => InjectorModel::Spi,
                InjectorModelName::Hem => InjectorModel::Hem,
                InjectorModelName::Dyer => InjectorModel::Dyer,
            },
            discharge_coefficient: inj.cd,
            area_m2: inj.holes as f64 * PI * inj.hole_diameter_m.powi(2) / 4.0,
        },
        grain: GrainConfig {
            port_count: gr.ports,
            initial_port_radius_m: gr.port_diameter_m / 2.0,
            outer_radius_m: gr.outer_diameter_m / 2.0,
            length_m: gr.length_m,
            fuel_density_kg_m3: gr.density_kg_m3.unwrap_or(preset.density_kg_m3),
            law,
        },
        propellant: preset.combustion_table.to_string(),
        c_star_efficiency: m.c_star_efficiency.unwrap_or(DEFAULT_C_STAR_EFFICIENCY),
        nozzle: NozzleConfig {
            throat_area_m2: throat,
            exit_area_m2: PI * noz.exit_diameter_m.powi(2) / 4.0,
            divergence_half_angle_rad: noz.divergence_half_angle_deg.to_radians(),
        },
    })
}

/// The last hybrid motor built, kept as built (never flown: its chamber-pressure
/// warm start is still unset). Filling the tank and finding its runout is about a
/// fifth of a hybrid Monte Carlo sample's cost, and the samples that vary no motor
/// key build the same motor: an equal configuration gets a copy of this one.
static LAST_BUILT: std::sync::Mutex<Option<HybridMotor>> = std::sync::Mutex::new(None);

/// Forgets the last motor built ([`super::clear_caches`]).
pub(super) fn forget_last_built() {
    if let Ok(mut last) = LAST_BUILT.lock() {
        *last = None;
    }
}

/// Builds the motor model of a checked case (fills the tank, finds its runout).
/// The model is a function of its configuration alone, so a configuration equal
/// to the last one built gets a copy of that motor, bit for bit the same.
pub fn hybrid_motor(case: &Case) -> SdpsResult<HybridMotor> {
    let config = hybrid_config(&case.motor, crate::case::derived::reference_diameter_m(case))?;
    if let Ok(last) = LAST_BUILT.lock() {
        if let Some(motor) = last.as_ref().filter(|m| m.config == config) {
            return Ok(motor.clone());
        }
    }
    let motor = HybridMotor::new(config).map_err(in_case)?;
    if let Ok(mut last) = LAST_BUILT.lock() {
        *last = Some(motor.clone());
    }
    Ok(motor)
}

/// Checks the hybrid sections of `[motor]`; every error names the key path.
pub fn validate_hybrid(m: &MotorConfig) -> SdpsResult<()> {
    for (key, given) in m.given_curve_keys() {
        if given {
            return Err(SdpsError::Config(format!(
                "motor.{key}: not used by kind = \"hybrid\" (the tank and the grain define the propellant, \
                 the model the thrust)"
            )));
        }
    }
    // Geometry checks first (the conversion below assumes them).
    let config = hybrid_config(m, 1.0)?;
    let t = m.tank.as_ref().expect("checked by hybrid_config");
    if !(t.n2o_mass_kg.is_finite() && t.n2o_mass_kg > 0.0) {
        return Err(SdpsError::invalid(
            "motor.tank.n2o_mass_kg",
            t.n2o_mass_kg,
            "a finite mass > 0 kg (an empty tank cannot burn)",
        ));
    }
    n2o::check_temperature("motor.tank.temperature_k", t.temperature_k)?;
    if !(t.vapour_gamma > 1.0 && t.vapour_gamma < 2.0) {
        return Err(SdpsError::invalid(
            "motor.tank.vapour_gamma",
            t.vapour_gamma,
            "a ratio of specific heats between 1 and 2",
        ));
    }
    crate::error::require_finite("motor.tank.position_m", t.position_m)?;
    // Overfilled (no ullage) or too little to hold liquid: the fill state says so.
    config.tank.state_from_fill(config.fill).map_err(in_case)?;

    let inj = m.injector.as_ref().expect("checked");
    if inj.holes == 0 {
        return Err(SdpsError::invalid("motor.injector.holes", 0, "at least 1 hole"));
    }
    positive("motor.injector.hole_diameter_m", inj.hole_diameter_m)?;
    if !(inj.cd.is_finite() && inj.cd > 0.0 && inj.cd <= 1.0) {
        return Err(SdpsError::invalid(
            "motor.injector.cd",
            inj.cd,
            "a discharge coefficient in (0, 1]",
        ));
    }

    let g = m.grain.as_ref().expect("checked");
    positive("motor.grain.length_m", g.length_m)?;
    positive("motor.grain.outer_diameter_m", g.outer_diameter_m)?;
    positive("motor.grain.port_diameter_m", g.port_diameter_m)?;
    if g.ports == 0 {
        return Err(SdpsError::invalid("motor.grain.ports", 0, "at least 1 port"));
    }
    if g.port_diameter_m >= g.outer_diameter_m {
        return Err(SdpsError::invalid(
            "motor.grain.port_diameter_m",
            g.port_diameter_m,
            format!(
                "a port smaller than motor.grain.outer_diameter_m = {} m",
                g.outer_diameter_m
            ),
        ));
    }
    crate::error::require_finite("motor.grain.position_m", g.position_m)?;
    if let Some(a) = g.regression_a_si {
        positive("motor.grain.regression_a_si", a)?;
    }
    if let Some(n) = g.regression_n {
        if !(n.is_finite() && n > 0.0 && n < 1.5) {
            return Err(SdpsError::invalid(
                "motor.grain.regression_n",
                n,
                "an exponent between 0 and 1.5",
            ));
        }
    }
    if let Some(rho) = g.density_kg_m3 {
        positive("motor.grain.density_kg_m3", rho)?;
    }

    let n = m.nozzle.as_ref().expect("checked");
    positive("motor.nozzle.throat_diameter_m", n.throat_diameter_m)?;
    positive("motor.nozzle.exit_diameter_m", n.exit_diameter_m)?;
    if n.exit_diameter_m < n.throat_diameter_m {
        return Err(SdpsError::invalid(
            "motor.nozzle.exit_diameter_m",
            n.exit_diameter_m,
            format!(
                "an exit at least as wide as motor.nozzle.throat_diameter_m = {} m",
                n.throat_diameter_m
            ),
        ));
    }
    let a = n.divergence_half_angle_deg;
    if !(a.is_finite() && (0.0..45.0).contains(&a)) {
        return Err(SdpsError::invalid(
            "motor.nozzle.divergence_half_angle_deg",
            a,
            "a half-angle from 0 to 45 deg",
        ));
    }
    // The throat must be the narrowest section: smaller than the ports' total area.
    let port_equivalent_d = g.port_diameter_m * (g.ports as f64).sqrt();
    if n.throat_diameter_m >= port_equivalent_d {
        return Err(SdpsError::invalid(
            "motor.nozzle.throat_diameter_m",
            n.throat_diameter_m,
            format!(
                "a throat smaller than the grain's port ({} port(s) of motor.grain.port_diameter_m = {} m, \
                 the area of one {port_equivalent_d:.4} m circle): otherwise the port chokes the flow",
                g.ports, g.port_diameter_m
            ),
        ));
    }
    if let Some(eta) = m.c_star_efficiency {
        if !(eta.is_finite() && eta > 0.0 && eta <= 1.0) {
            return Err(SdpsError::invalid("motor.c_star_efficiency", eta, "a number in (0, 1]"));
        }
    }
    Ok(())
}
