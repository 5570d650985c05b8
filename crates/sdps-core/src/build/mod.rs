//! From a case to models: the only room that reads both the case ([`crate::case`])
//! and the physics modules, and the only one that reads data files (tables,
//! curves, soundings). It checks a case ([`Case::validate`]), converts its
//! components ([`parts`]) and motor sections ([`motor`]) and builds the
//! environment, mass, aerodynamics, propulsion and recovery of a
//! [`FlightSetup`]. File errors surface here, before the flight starts.

mod aero;
pub mod curve_motor;
mod file_cache;
mod mass;
pub mod motor;
pub mod motor_set;
pub mod parts;
pub mod stages;

pub use aero::{aerodynamics, dry_cg_station_m, estimated_aerodynamics, flown_aerodynamics, FlownAero};
#[allow(deprecated)]
pub use mass::{hybrid_mass, mass};
// Derived quantities, re-exported where the builders used to define them.
pub use crate::case::derived::{inertia_tensor, pad, propellant_mass_kg, reference_area_m2, reference_diameter_m};

use crate::case::*;
use crate::dynamics::earth_frame::EarthFrame;
use crate::dynamics::eom::{DynamicsOptions, Environment};
use crate::env::earth::{EarthShape, WGS84_OMEGA_RAD_S};
use crate::env::{
    Atmosphere, Disturbances, Gravity, LaunchDayOffsets, Sounding, StandardAtmosphere, TurbulenceField, TurbulenceSpec,
    Wind, WindProfile,
};
use crate::error::{SdpsError, SdpsResult};
use crate::flight::history::PadFrame;
use crate::flight::hybrid::HybridPropulsion;
use crate::flight::motor::{BurnPhase, CurveMotor, Motor};
use crate::flight::{DeployTrigger, Flight, FlightSetup, FlightWarning, FreeStart, Parachute, Rail, RailGuides, Start};
use crate::integrate::IntegratorSettings;
use crate::propulsion::curve::ThrustCurve;
use nalgebra::Vector3;
use parts::vehicle_parts;
use std::path::Path;

/// Default radius of the spherical Earth: the IUGG mean radius R1, m.
pub const DEFAULT_SPHERE_RADIUS_M: f64 = 6_371_008.8;

impl Case {
    /// Reads and checks a case file (TOML, or JSON by its extension).
    pub fn from_path(path: &Path) -> SdpsResult<Case> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SdpsError::file(path, None, format!("cannot read the case file: {e}")))?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let case = if is_json {
            Self::from_json_str(&text, &base)
        } else {
            Self::from_toml_str(&text, &base)
        }
        .map_err(|e| match e {
            SdpsError::Config(msg) => SdpsError::Config(format!("{}: {msg}", path.display())),
            other => other,
        })?;
        Ok(case)
    }

    /// Parses and checks TOML text; `base_dir` resolves relative file paths.
    pub fn from_toml_str(text: &str, base_dir: &Path) -> SdpsResult<Case> {
        let case = Case::parse_toml_str(text, base_dir)?;
        case.validate()?;
        Ok(case)
    }

    /// Parses and checks JSON text (how the Python API passes a dict).
    pub fn from_json_str(text: &str, base_dir: &Path) -> SdpsResult<Case> {
        let case = Case::parse_json_str(text, base_dir)?;
        case.validate()?;
        Ok(case)
    }

    /// Checks every value of the case against its valid range, section by
    /// section in the case file's order (the first mistake is reported).
    pub fn validate(&self) -> SdpsResult<()> {
        self.validate_launch()?;
        self.validate_environment()?;
        self.validate_vehicle()?;
        self.validate_aerodynamics()?;
        self.validate_motor(motor::validate_hybrid)?;
        motor_set::check_motor_set(self)?;
        self.validate_recovery()?;
        // Components last: their propellant is checked against the motor section.
        vehicle_parts(self)?;
        // The rail guides after them: the vehicle's aft end may come from the components.
        rail_guides(self)?;
        stages::validate_stages(self)?;
        self.validate_simulation()
    }
}

/// Warnings about the case itself: no propellant, a curve file whose
/// propellant the case replaces, an undamped axis of a table, keys the motor
/// kind does not use (see [`crate::flight::warnings`]).
fn case_warnings(case: &Case, motor: Option<&Motor>, flown: &FlownAero) -> Vec<FlightWarning> {
    let aero = &flown.sources;
    let mut out = Vec::new();
    let mut warn = |code: &str, message: String| {
        out.push(FlightWarning {
            code: code.to_string(),
            message,
            time_s: None,
        })
    };
    let m = &case.motor;
    if let Some(motor) = motor {
        if motor.initial_propellant_mass_kg() <= 0.0 {
            warn(
                "no_propellant",
                "the motor carries no propellant: the vehicle's mass does not change during the burn".into(),
            );
        }
        if let Motor::Curve(c) = motor {
            let in_file = c.curve.propellant_mass_kg;
            if m.kind == MotorKind::Curve && in_file > 0.0 && (c.propellant_mass_kg - in_file).abs() > 1e-9 * in_file {
                warn(
                    "curve_propellant_replaced",
                    format!(
                        "the motor's propellant is {:.4} kg from the case, not the curve file's {in_file:.4} kg",
                        c.propellant_mass_kg
                    ),
                );
            }
        }
    }
    if aero.kind != "constant" && aero.damping.contains(crate::flight::summary::SOURCE_NONE) {
        warn(
            "undamped",
            format!(
                "the aerodynamics has no damping for some axes ({}): the vehicle is undamped there",
                aero.damping
            ),
        );
    } else if !flown.undamped_axes.is_empty() {
        // Also constant coefficients, damping columns that are zero, a zero damping scale.
        warn(
            "undamped",
            format!(
                "the aerodynamics has a static moment but no damping in {}: the vehicle is undamped there",
                flown.undamped_axes.join(", ")
            ),
        );
    }
    // The keys each kind ignores (a hybrid refuses them in its checks).
    let unused: &[&str] = match m.kind {
        MotorKind::ConstantThrust => &["file", "designation"],
        MotorKind::Curve => &["thrust_n", "burn_time_s"],
        MotorKind::None => &[
            "thrust_n",
            "burn_time_s",
            "file",
            "designation",
            "propellant_mass_kg",
            "oxidizer_mass_kg",
            "fuel_mass_kg",
        ],
        MotorKind::Hybrid => &[],
    };
    let kind = m.kind.name();
    let given = m.given_curve_keys();
    let unused = given.iter().filter(|(key, set)| *set && unused.contains(key));
    for (key, _) in unused {
        warn(
            "unused_key",
            format!("motor.{key}: not used by kind = \"{kind}\" (ignored)"),
        );
    }
    out
}

/// The defaults a case's motor assumes, one line each, for the summary.
fn motor_assumptions(case: &Case, motor: Option<&Motor>) -> SdpsResult<Vec<String>> {
    let m = &case.motor;
    let mut out = Vec::new();
    if m.kind == MotorKind::None {
        return Ok(out);
    }
    if m.nozzle_exit_station_m.is_none() {
        out.push(format!(
            "motor.nozzle_exit_station_m: the vehicle's aft end, {:.3} m",
            vehicle_length_m(case)
        ));
    }
    if m.kind == MotorKind::Hybrid && m.c_star_efficiency.is_none() {
        out.push(format!(
            "motor.c_star_efficiency: {}",
            crate::case::motor::DEFAULT_C_STAR_EFFICIENCY
        ));
    }
    if let Some(Motor::Curve(curve_motor)) = motor.filter(|_| m.kind == MotorKind::Curve) {
        let in_file = curve_motor.curve.propellant_mass_kg;
        let given = m.propellant_mass_kg.is_some() || m.oxidizer_mass_kg.is_some() || m.fuel_mass_kg.is_some();
        let in_components = vehicle_parts(case)?.is_some_and(|p| p.holds_propellant());
        if !given && !in_components {
            out.push(format!("motor propellant: {in_file:.4} kg, the curve file's"));
        } else if in_file > 0.0 && in_file != curve_motor.propellant_mass_kg {
            out.push(format!(
                "motor propellant: {:.4} kg from the case, not the curve file's {in_file:.4} kg",
                curve_motor.propellant_mass_kg
            ));
        }
    }
    if let Some(hardware) = curve_motor::hardware(case)? {
        out.push(hardware.line);
    }
    if m.kind == MotorKind::Curve
        && m.propellant_cg_station_m.is_none()
        && !vehicle_parts(case)?.is_some_and(|p| p.holds_propellant())
    {
        out.push(format!(
            "motor.propellant_cg_station_m: the motor's middle, {:.3} m",
            curve_motor::propellant_station_m(case)?
        ));
    }
    for c in &case.vehicle.components {
        let tank = c.shape == crate::case::vehicle::ComponentShape::OxidizerTank;
        if tank && c.temperature_k.is_none() && c.liquid_density_kg_m3.is_none() {
            out.push(format!(
                "vehicle.components.{}.temperature_k: the air at the pad ({:.2} K), saturated N2O",
                c.name,
                parts::pad_temperature_k(case)?
            ));
        }
    }
    Ok(out)
}

/// Environment of the flight.
pub fn environment(case: &Case) -> SdpsResult<Environment> {
    let e = &case.environment;
    let standard = StandardAtmosphere::with_offsets(&LaunchDayOffsets {
        temperature_offset_k: e.atmosphere.temperature_offset_k,
        sea_level_pressure_pa: e.atmosphere.sea_level_pressure_pa,
    })?;
    let mut atmosphere = Atmosphere::Standard(standard);
    let w = &e.wind;
    let wind = if let Some(weather) = &e.weather {
        let sounding = weather_sounding(case, weather)?;
        if let Some(tab) = sounding.atmosphere {
            atmosphere = Atmosphere::Tabulated(tab);
        }
        Wind::Profile(
            sounding
                .wind
                .scaled_and_turned(weather.wind_scale, weather.wind_rotation_deg),
        )
    } else if let Some(file) = &w.sounding {
        let sounding = sounding_file(&case.resolve(file))?;
        if let Some(tab) = sounding.atmosphere {
            atmosphere = Atmosphere::Tabulated(tab);
        }
        Wind::Profile(sounding.wind)
    } else if let Some(rows) = &w.profile {
        let rows: Vec<(f64, f64, f64)> = rows.iter().map(|r| (r[0], r[1], r[2])).collect();
        Wind::Profile(WindProfile::from_speed_direction("environment.wind.profile", &rows)?)
    } else if let (Some(exponent), Some(h_ref)) = (w.exponent, w.reference_height_m) {
        Wind::power_law(
            w.speed_m_s.unwrap_or(0.0),
            h_ref,
            exponent,
            w.from_deg.unwrap_or(0.0),
            case.launch.elevation_m,
        )?
    } else if let (Some(speed), Some(from)) = (w.speed_m_s, w.from_deg) {
        Wind::constant(speed, from)?
    } else {
        Wind::Calm
    };
    let wind = match &e.turbulence {
        None => wind,
        Some(t) => disturbed_wind(wind, t, case.launch.elevation_m)?,
    };
    let omega = if e.earth_rotation { WGS84_OMEGA_RAD_S } else { 0.0 };
    let (earth, shape) = match e.earth {
        EarthKind::Wgs84 => (
            EarthFrame::Round {
                shape: EarthShape::Wgs84,
                omega_rad_s: omega,
            },
            EarthShape::Wgs84,
        ),
        EarthKind::Sphere => {
            let shape = EarthShape::Sphere {
                radius_m: e.sphere_radius_m.unwrap_or(DEFAULT_SPHERE_RADIUS_M),
            };
            (
                EarthFrame::Round {
                    shape,
                    omega_rad_s: omega,
                },
                shape,
            )
        }
        EarthKind::Flat => (EarthFrame::Flat { origin: pad(case) }, EarthShape::Wgs84),
    };
    Ok(Environment {
        atmosphere,
        wind,
        gravity: Gravity {
            model: e.gravity,
            shape,
            omega_rad_s: earth.omega_rad_s(),
        },
        earth,
    })
}

/// The profile a weather section flies: `profiles[member]`, written by the
/// Python package from the weather file (the core does not read netCDF or GRIB).
fn weather_sounding(case: &Case, weather: &WeatherConfig) -> SdpsResult<Sounding> {
    if weather.profiles.is_empty() {
        return Err(SdpsError::Config(format!(
            "environment.weather.file = \"{}\": a weather file is read by the Python package \
             (`sdps run`, `sdps.load_case`), which lists its profiles in environment.weather.profiles; \
             without them fly a profile from `sdps weather FILE -o profile.csv` as environment.wind.sounding",
            weather.file
        )));
    }
    let n = weather.profiles.len();
    let member = weather.member.unwrap_or(0.0);
    let index = member.floor();
    if !(index >= 0.0 && (index as usize) < n) {
        return Err(SdpsError::invalid(
            "environment.weather.member",
            member,
            format!("an index from 0 to below {n} (the number of profiles)"),
        ));
    }
    sounding_file(&case.resolve(&weather.profiles[index as usize]))
}

static SOUNDING_FILES: file_cache::FileCache<Sounding> = file_cache::FileCache::new();

/// Forgets what the builds keep between cases (the parsed tables and
/// soundings, this thread's last converted components, the last hybrid motor
/// built): the next build starts from the files and the case alone. A build
/// gives the same models with or without them; this is how a test shows it.
pub fn clear_caches() {
    aero::TABLE_FILES.clear();
    SOUNDING_FILES.clear();
    parts::forget_last_converted();
    motor::forget_last_built();
    curve_motor::forget_curves();
}

/// A sounding file, parsed once while it is unchanged on disk ([`file_cache`]).
fn sounding_file(path: &Path) -> SdpsResult<Sounding> {
    SOUNDING_FILES.get(
        path,
        |p| file_cache::read_text(p, "the sounding file"),
        Sounding::from_csv_str,
    )
}

/// The mean wind with the case's turbulence and gust added. The field is drawn
/// from `environment.turbulence.seed`; a Monte Carlo sample draws it again from
/// its own stream ([`crate::montecarlo::Plan`]).
fn disturbed_wind(mean: Wind, t: &crate::env::TurbulenceConfig, ground_m: f64) -> SdpsResult<Wind> {
    use crate::env::turbulence::{Gust, W20_HEIGHT_M};
    let w20 = {
        let v = mean.velocity_ned(ground_m + W20_HEIGHT_M);
        (v.x * v.x + v.y * v.y).sqrt()
    };
    let spec = TurbulenceSpec::from_config(t, ground_m, w20)?;
    let gust = t.gust.as_ref().map(|g| Gust::from_config(g, ground_m)).transpose()?;
    let turbulence = spec
        .random
        .then(|| TurbulenceField::generate(spec, &mut TurbulenceField::rng_for_seed(t.seed)));
    Ok(Wind::Disturbed {
        mean: Box::new(mean),
        disturbances: Box::new(Disturbances { turbulence, gust }),
    })
}

/// Overall length of the vehicle, m (given, or the furthest station the case mentions).
pub fn vehicle_length_m(case: &Case) -> f64 {
    case.vehicle.length_m.unwrap_or_else(|| {
        let components = vehicle_parts(case).ok().flatten().map(|p| p.aft_station_m());
        [
            case.vehicle.mass.as_ref().map(|m| m.cg_station_m * 2.0),
            components,
            case.motor.nozzle_exit_station_m,
            case.motor.propellant_cg_station_m,
        ]
        .into_iter()
        .flatten()
        .fold(0.0, f64::max)
    })
}

/// The rail guides of `[launch.rail]` (else of the components' launch lugs and
/// rail buttons), checked: both stations or neither, the
/// forward guide ahead of the aft one, the aft one at most at the vehicle's
/// aft end ([`vehicle_length_m`]), and the forward one on the rail at the start.
pub fn rail_guides(case: &Case) -> SdpsResult<Option<RailGuides>> {
    let Some(rail) = &case.launch.rail else {
        return Ok(None);
    };
    let (fore, aft) = match (rail.fore_guide_station_m, rail.aft_guide_station_m) {
        (None, None) => {
            // The launch lugs and rail buttons among the components: the forward
            // guide is the fore end of the first, the aft guide the aft end of the last.
            let guides = parts::vehicle_parts(case)?.map(|p| p.rail_guides()).unwrap_or_default();
            let (Some(first), Some(last_aft)) =
                (guides.first(), guides.iter().map(|g| g.aft_station_m).reduce(f64::max))
            else {
                return Ok(None);
            };
            (first.fore_station_m, last_aft)
        }
        (Some(f), Some(a)) => (f, a),
        (Some(f), None) => {
            return Err(SdpsError::invalid(
                "launch.rail.fore_guide_station_m",
                f,
                "given together with launch.rail.aft_guide_station_m",
            ))
        }
        (None, Some(a)) => {
            return Err(SdpsError::invalid(
                "launch.rail.aft_guide_station_m",
                a,
                "given together with launch.rail.fore_guide_station_m",
            ))
        }
    };
    let aft_end = vehicle_length_m(case);
    if !(fore.is_finite() && fore >= 0.0) {
        return Err(SdpsError::invalid(
            "launch.rail.fore_guide_station_m",
            fore,
            "a station of 0 m (the nose tip) or more",
        ));
    }
    if !(aft.is_finite() && aft > fore && aft <= aft_end) {
        return Err(SdpsError::invalid(
            "launch.rail.aft_guide_station_m",
            aft,
            format!("a station aft of the forward guide ({fore} m) and at most the vehicle's aft end ({aft_end} m)"),
        ));
    }
    if rail.length_m <= aft_end - fore {
        return Err(SdpsError::invalid(
            "launch.rail.length_m",
            rail.length_m,
            format!(
                "more than the {:.6} m from the vehicle's aft end to its forward guide (the rail's length from its foot)",
                aft_end - fore
            ),
        ));
    }
    Ok(Some(RailGuides {
        fore_station_m: fore,
        aft_station_m: aft,
        aft_end_station_m: aft_end,
    }))
}

/// Station → body-axis position on the axis.
pub(crate) fn on_axis(station_m: f64) -> Vector3<f64> {
    Vector3::new(-station_m, 0.0, 0.0)
}

/// Thrust along +x tilted by the misalignment: pitch toward -z (nose up), yaw toward +y.
fn thrust_direction(m: &MotorConfig) -> Vector3<f64> {
    let (pitch, yaw) = (m.misalignment_deg[0].to_radians(), m.misalignment_deg[1].to_radians());
    Vector3::new(pitch.cos() * yaw.cos(), yaw.sin(), -pitch.sin() * yaw.cos()).normalize()
}

/// The motor, or None for a case without one: the single motor, or the set
/// of motors of a case with several, a cluster or an air start ([`motor_set`]).
pub fn motor(case: &Case) -> SdpsResult<Option<Motor>> {
    if motor_set::is_motor_set(case) {
        return Ok(Some(Motor::Set(motor_set::motor_set(case)?)));
    }
    single_motor(case)
}

/// The case's `[motor]` as the one motor of the flight.
pub(crate) fn single_motor(case: &Case) -> SdpsResult<Option<Motor>> {
    let m = &case.motor;
    let curve = match m.kind {
        MotorKind::None => return Ok(None),
        MotorKind::Hybrid => {
            let model = motor::hybrid_motor(case)?;
            let exit = on_axis(m.nozzle_exit_station_m.unwrap_or_else(|| vehicle_length_m(case)));
            return Ok(Some(Motor::Hybrid(Box::new(HybridPropulsion::new(
                model,
                m.ignition_time_s,
                exit,
                thrust_direction(m),
            )?))));
        }
        MotorKind::ConstantThrust => ThrustCurve::constant(
            m.thrust_n.unwrap_or(0.0),
            m.burn_time_s.unwrap_or(0.0),
            propellant_mass_kg(case),
        )?,
        MotorKind::Curve => {
            let (curve, path) = curve_motor::thrust_curve(case)?;
            curve_motor::file_propellant_kg(case, &curve, &path)?;
            curve_motor::hardware_mass_kg(case, &curve, &path)?;
            curve
        }
    };
    // Propellant in the vehicle's components, else the case's propellant mass,
    // win over the one the curve file states.
    let in_components = vehicle_parts(case)?
        .filter(|p| p.holds_propellant())
        .map(|p| p.oxidizer_mass_kg + p.fuel_mass_kg);
    let propellant = if let Some(mp) = in_components {
        mp
    } else if m.propellant_mass_kg.is_some() || m.oxidizer_mass_kg.is_some() || m.fuel_mass_kg.is_some() {
        propellant_mass_kg(case)
    } else {
        curve.propellant_mass_kg
    };
    let direction = thrust_direction(m);
    let length = vehicle_length_m(case);
    let nominal = curve.average_thrust_n();
    Ok(Some(Motor::Curve(
        CurveMotor {
            curve,
            ignition_time_s: m.ignition_time_s,
            propellant_mass_kg: propellant,
            nozzle_exit_body_m: on_axis(m.nozzle_exit_station_m.unwrap_or(length)),
            thrust_direction_body: direction,
            thrust_scale: 1.0,
            cutoff_s: f64::INFINITY,
            nominal_thrust_n: nominal,
            phase: BurnPhase::Burning,
        }
        .with_initial_phase(),
    )))
}

impl FlightSetup {
    /// Builds the models of a checked case.
    pub fn from_case(case: &Case) -> SdpsResult<Self> {
        if !case.stages.is_empty() {
            return Err(SdpsError::Config(format!(
                "stages: {} stages: this command flies one body (sdps run and sdps.simulate fly staged cases)",
                case.stages.len() + 1
            )));
        }
        let env = environment(case)?;
        let shape = match env.earth {
            EarthFrame::Round { shape, .. } => shape,
            EarthFrame::Flat { .. } => EarthShape::Wgs84,
        };
        let diameter = case
            .vehicle
            .reference_diameter_m
            .unwrap_or_else(|| (4.0 * reference_area_m2(case) / std::f64::consts::PI).sqrt());
        let pad = PadFrame::new(pad(case), shape, matches!(env.earth, EarthFrame::Flat { .. }), diameter);
        let parachutes = case
            .recovery
            .parachutes
            .iter()
            .map(|p| {
                let cds = p.cds_m2.unwrap_or_else(|| {
                    let d = p.diameter_m.unwrap_or(0.0);
                    p.cd.unwrap_or(0.0) * std::f64::consts::PI * d * d / 4.0
                });
                let area_per_cd = if let Some(cd) = p.cd { cds / cd } else { cds };
                Parachute {
                    name: p.name.clone(),
                    cds_m2: cds,
                    cys_m2: p.cy * area_per_cd,
                    trigger: match p.trigger {
                        Trigger::Apogee => DeployTrigger::Apogee,
                        Trigger::Altitude => DeployTrigger::Altitude,
                        Trigger::Time => DeployTrigger::Time,
                    },
                    delay_s: p.delay_s,
                    altitude_agl_m: p.altitude_m.unwrap_or(0.0),
                    time_s: p.time_s.unwrap_or(0.0),
                    works: true,
                }
            })
            .collect();
        let s = &case.simulation;
        let aero = flown_aerodynamics(case)?;
        let motor = motor(case)?;
        let warnings = case_warnings(case, motor.as_ref(), &aero);
        let mut assumptions = aero.assumptions;
        assumptions.extend(motor_assumptions(case, motor.as_ref())?);
        Ok(FlightSetup {
            name: case.name.clone(),
            mass: Box::new(mass(case)?),
            aero: aero.model,
            aero_sources: aero.sources,
            assumptions,
            warnings,
            motor,
            env,
            parachutes,
            pad,
            start: match (&case.launch.rail, &case.initial) {
                (_, Some(init)) => Start::Free(FreeStart {
                    altitude_m: init.altitude_m,
                    velocity_ned_m_s: init.velocity_ned_m_s,
                    euler_deg: init.euler_deg,
                    body_rates_deg_s: init.body_rates_deg_s,
                }),
                (Some(r), None) => Start::Rail(Rail {
                    length_m: r.length_m,
                    elevation_deg: r.elevation_deg,
                    azimuth_deg: r.azimuth_deg,
                    guides: rail_guides(case)?,
                }),
                (None, None) => {
                    return Err(SdpsError::Config(
                        "launch.rail: missing: give a [launch.rail] or a free-flight [initial] state".into(),
                    ))
                }
            },
            options: DynamicsOptions {
                suppress_aero_angles_until_s: s.suppress_aero_angles_s,
                suppress_wind_until_s: s.suppress_wind_s,
            },
            integrator: s.integrator,
            settings: IntegratorSettings {
                step_s: s.step_s,
                rtol: s.rtol,
                atol: s.atol,
                min_step_s: 1e-10,
                max_step_s: s.max_step_s,
            },
            max_time_s: s.max_time_s,
            output_step_s: s.output_step_s,
            stop_at_ground: s.stop == StopCondition::Ground,
        })
    }
}

/// Builds and flies a case, recording the history.
pub fn simulate(case: &Case) -> SdpsResult<Flight> {
    if !case.stages.is_empty() {
        return Ok(stages::staged_setup(case)?.run(true));
    }
    Ok(FlightSetup::from_case(case)?.run(true))
}
