//! A case's thrust-curve motor as a body in the vehicle: its curve (from a file
//! or the motor database), where it sits, its hardware and its propellant.
//!
//! The vehicle (`[[vehicle.components]]` or `vehicle.mass`) is the vehicle
//! without its motor, as in OpenRocket and RocketPy. A curve motor adds:
//! - **its hardware** (case, closures, nozzle: what stays after the burn):
//!   `motor.hardware_mass_kg`, else the curve file's loaded mass less its
//!   propellant. A thin-walled cylinder of the motor's length and diameter
//!   (I_xx = m r², I_yy = m (r²/2 + L²/12)); a file without a diameter gives a
//!   line mass on the axis.
//! - **its propellant**: the vehicle's grain/tank components, else
//!   `motor.propellant_mass_kg` (or oxidizer + fuel), else the curve file's,
//!   at `motor.propellant_cg_station_m`, else at the motor's middle.
//!
//! The motor sits with its aft end at `motor.nozzle_exit_station_m` (default:
//! the vehicle's aft end, OpenRocket's zero overhang) and is `motor.length_m`
//! long (default: the curve file's length).
//!
//! Missing data is an error, never a silent zero: a curve that states no
//! propellant with none in the case would fly a motor that never gets lighter
//! (an apogee far too high), and a curve that
//! states no loaded mass above its propellant with no `hardware_mass_kg` would
//! leave the case out of the vehicle.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

use nalgebra::{Matrix3, Vector3};

use super::parts::vehicle_parts;
use super::{on_axis, vehicle_length_m};
use crate::case::{Case, MotorKind};
use crate::error::{SdpsError, SdpsResult};
use crate::propulsion::curve::{self, ThrustCurve};
use crate::vehicle::MassProperties;

type CurveKey = (Option<PathBuf>, Option<String>, Vec<PathBuf>);
type KeptCurve = (ThrustCurve, PathBuf, Option<(u64, std::time::SystemTime)>);
/// The curves read, by file (or designation and database folders), with the
/// size and modification time of the file each came from.
static KEPT: OnceLock<Mutex<HashMap<CurveKey, KeptCurve>>> = OnceLock::new();

/// Forgets the curves read ([`super::clear_caches`]).
pub(super) fn forget_curves() {
    if let Some(Ok(mut kept)) = KEPT.get().map(|k| k.lock()) {
        kept.clear();
    }
}

/// The curve of a `kind = "curve"` motor and the file it came from. A setup
/// asks for it several times (thrust, hardware, propellant station) and a
/// Monte Carlo builds a setup per sample, so curves are kept by what selects
/// them (file or designation, and the database folders then searched) while
/// the file's size and modification time are unchanged.
pub fn thrust_curve(case: &Case) -> SdpsResult<(ThrustCurve, PathBuf)> {
    let m = &case.motor;
    let file = m.file.as_ref().map(|f| case.resolve(f));
    let folders = if file.is_none() {
        crate::propulsion::database::folders()
    } else {
        Vec::new()
    };
    let key: CurveKey = (file, m.designation.clone(), folders);
    let stamp = |p: &std::path::Path| {
        std::fs::metadata(p)
            .ok()
            .and_then(|md| Some((md.len(), md.modified().ok()?)))
    };
    let kept = KEPT.get_or_init(Default::default);
    if let Some((curve, path, when)) = kept.lock().ok().and_then(|k| k.get(&key).cloned()) {
        if when.is_some() && when == stamp(&path) {
            return Ok((curve, path));
        }
    }
    let (curve, path) = load_thrust_curve(case)?;
    if let Ok(mut k) = kept.lock() {
        k.insert(key, (curve.clone(), path.clone(), stamp(&path)));
    }
    Ok((curve, path))
}

fn load_thrust_curve(case: &Case) -> SdpsResult<(ThrustCurve, PathBuf)> {
    let m = &case.motor;
    // No file: the designation names a motor of the database (its file holds only it).
    let (path, from_database) = match (&m.file, &m.designation) {
        (Some(file), _) => (case.resolve(file), false),
        (None, Some(name)) => (crate::propulsion::database::find(name)?, true),
        (None, None) => (case.resolve(""), false),
    };
    let curves = curve::load_file(&path)?;
    let chosen = match m.designation.as_ref().filter(|_| !from_database) {
        Some(name) => curve::select(&curves, name)
            .map_err(|e| match e {
                // The curve module names its own argument; the case's key is this one.
                SdpsError::InvalidValue { value, expected, .. } => SdpsError::InvalidValue {
                    field: "motor.designation".into(),
                    value,
                    expected,
                },
                other => SdpsError::Config(format!("motor.designation: {other}")),
            })?
            .clone(),
        None => curves
            .into_iter()
            .next()
            .ok_or_else(|| SdpsError::file(&path, None, "no motor in the file"))?,
    };
    Ok((chosen, path))
}

/// Where a curve motor sits: stations in m aft of the nose tip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorPlacement {
    pub fore_station_m: f64,
    pub nozzle_exit_station_m: f64,
    pub length_m: f64,
    /// 0 when neither the file nor the case gives a diameter.
    pub radius_m: f64,
}

impl MotorPlacement {
    pub fn middle_station_m(&self) -> f64 {
        self.fore_station_m + 0.5 * self.length_m
    }
}

/// The placement of a curve motor; an error naming `motor.length_m` when
/// neither the case nor the file gives the motor's length and a station needs it.
pub fn placement(case: &Case, curve: &ThrustCurve) -> SdpsResult<MotorPlacement> {
    let m = &case.motor;
    let length = m.length_m.unwrap_or(curve.length_m);
    let exit = m.nozzle_exit_station_m.unwrap_or_else(|| vehicle_length_m(case));
    if length <= 0.0 {
        return Err(SdpsError::Config(format!(
            "motor.length_m: missing: the curve file of {} gives no motor length; give motor.length_m (m)",
            curve.name
        )));
    }
    Ok(MotorPlacement {
        fore_station_m: exit - length,
        nozzle_exit_station_m: exit,
        length_m: length,
        radius_m: 0.5 * curve.diameter_m.max(0.0),
    })
}

/// Whether the case gives the propellant itself (motor keys or components).
fn case_gives_propellant(case: &Case) -> SdpsResult<bool> {
    let m = &case.motor;
    let keys = m.propellant_mass_kg.is_some() || m.oxidizer_mass_kg.is_some() || m.fuel_mass_kg.is_some();
    Ok(keys || vehicle_parts(case)?.is_some_and(|p| p.holds_propellant()))
}

/// The curve file's propellant, or an error when it states none and the case
/// gives none.
pub fn file_propellant_kg(case: &Case, curve: &ThrustCurve, path: &std::path::Path) -> SdpsResult<f64> {
    if curve.propellant_mass_kg > 0.0 || case_gives_propellant(case)? {
        return Ok(curve.propellant_mass_kg);
    }
    Err(SdpsError::Config(format!(
        "motor.propellant_mass_kg: missing: {} states no propellant mass for {}; give motor.propellant_mass_kg (kg), \
         or 0 for a motor whose mass does not change",
        path.display(),
        curve.name
    )))
}

/// The hardware mass and where it comes from ("the case", "the curve file").
pub fn hardware_mass_kg(case: &Case, curve: &ThrustCurve, path: &std::path::Path) -> SdpsResult<(f64, &'static str)> {
    if let Some(kg) = case.motor.hardware_mass_kg {
        return Ok((kg, "motor.hardware_mass_kg"));
    }
    let hardware = curve.total_mass_kg - curve.propellant_mass_kg;
    if curve.total_mass_kg > 0.0 && hardware >= 0.0 {
        return Ok((hardware, "the curve file's loaded mass less its propellant"));
    }
    Err(SdpsError::Config(format!(
        "motor.hardware_mass_kg: missing: {} states no loaded mass above its propellant for {} \
         (loaded {} kg, propellant {} kg); give motor.hardware_mass_kg (kg), 0 when the vehicle's mass \
         already includes the motor case",
        path.display(),
        curve.name,
        curve.total_mass_kg,
        curve.propellant_mass_kg
    )))
}

/// A thin-walled cylinder of mass `mass_kg` centred at `station_m`.
fn thin_cylinder(mass_kg: f64, station_m: f64, radius_m: f64, length_m: f64) -> MassProperties {
    let (r2, l2) = (radius_m * radius_m, length_m * length_m);
    let transverse = mass_kg * (0.5 * r2 + l2 / 12.0);
    MassProperties::new(
        mass_kg,
        on_axis(station_m),
        Matrix3::from_diagonal(&Vector3::new(mass_kg * r2, transverse, transverse)),
    )
}

/// A curve motor's hardware in the vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorHardware {
    pub body: MassProperties,
    pub placement: MotorPlacement,
    /// For the assumptions: the mass, where it comes from, where it sits.
    pub line: String,
}

/// The hardware of a curve motor as a rigid body; None for other kinds of
/// motor and for zero hardware.
pub fn hardware(case: &Case) -> SdpsResult<Option<MotorHardware>> {
    if case.motor.kind != MotorKind::Curve {
        return Ok(None);
    }
    let (curve, path) = thrust_curve(case)?;
    // The propellant first: the more consequential of the two missing masses.
    file_propellant_kg(case, &curve, &path)?;
    let (kg, source) = hardware_mass_kg(case, &curve, &path)?;
    if kg == 0.0 {
        return Ok(None);
    }
    let at = placement(case, &curve)?;
    Ok(Some(MotorHardware {
        body: thin_cylinder(kg, at.middle_station_m(), at.radius_m, at.length_m),
        placement: at,
        line: format!(
            "motor hardware: {kg:.4} kg ({source}) from {:.3} to {:.3} m",
            at.fore_station_m, at.nozzle_exit_station_m
        ),
    }))
}

/// The propellant station of a curve motor whose propellant no component
/// holds: `motor.propellant_cg_station_m`, else the motor's middle.
pub fn propellant_station_m(case: &Case) -> SdpsResult<f64> {
    if let Some(station) = case.motor.propellant_cg_station_m {
        return Ok(station);
    }
    let (curve, _) = thrust_curve(case)?;
    placement(case, &curve).map(|p| p.middle_station_m()).map_err(|_| {
        SdpsError::Config(format!(
            "motor.propellant_cg_station_m: missing: the curve file of {} gives no motor length to place \
                 its propellant; give motor.propellant_cg_station_m or motor.length_m (m)",
            curve.name
        ))
    })
}
