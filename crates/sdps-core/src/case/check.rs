//! Checks of a parsed case's values, section by section: every impossible
//! value is reported with its key path, the value and what was expected,
//! before any flight runs. [`Case::validate`] (in [`crate::build`]) calls them
//! in the case file's order, with the checks that need the components or the
//! hybrid motor converted in between.

use super::*;
use crate::error::{require_finite, require_in_range, require_non_negative, require_positive, SdpsError, SdpsResult};

fn required<T: Copy>(field: &str, value: Option<T>, why: &str) -> SdpsResult<T> {
    value.ok_or_else(|| SdpsError::Config(format!("{field}: missing: {why}")))
}

impl Case {
    pub(crate) fn validate_launch(&self) -> SdpsResult<()> {
        let l = &self.launch;
        require_in_range("launch.latitude_deg", l.latitude_deg, -90.0, 90.0, "deg")?;
        require_in_range("launch.longitude_deg", l.longitude_deg, -180.0, 360.0, "deg")?;
        require_in_range("launch.elevation_m", l.elevation_m, -500.0, 9000.0, "m")?;
        if let Some(rail) = &l.rail {
            bounds::positive_at_most("launch.rail.length_m", rail.length_m, bounds::MAX_RAIL_LENGTH_M, "m")?;
            if !(rail.elevation_deg.is_finite() && rail.elevation_deg > 0.0 && rail.elevation_deg <= 90.0) {
                return Err(SdpsError::invalid(
                    "launch.rail.elevation_deg",
                    rail.elevation_deg,
                    "an elevation above the horizontal from more than 0 to 90 deg (90 = vertical)",
                ));
            }
            require_finite("launch.rail.azimuth_deg", rail.azimuth_deg)?;
        }
        match (&l.rail, &self.initial) {
            (None, None) => Err(SdpsError::Config(
                "launch.rail: missing: give a [launch.rail] (length_m, elevation_deg, azimuth_deg) \
                 or a free-flight [initial] state"
                    .into(),
            )),
            (Some(_), Some(_)) => Err(SdpsError::Config(
                "initial: give either [launch.rail] or [initial], not both".into(),
            )),
            (_, Some(init)) => {
                if let Some(alt) = init.altitude_m {
                    require_in_range("initial.altitude_m", alt, -5000.0, 1.0e6, "m")?;
                }
                for (name, v) in [
                    ("velocity_ned_m_s", &init.velocity_ned_m_s),
                    ("euler_deg", &init.euler_deg),
                    ("body_rates_deg_s", &init.body_rates_deg_s),
                ] {
                    for (i, x) in v.iter().enumerate() {
                        require_finite(&format!("initial.{name}[{i}]"), *x)?;
                    }
                }
                for (i, v) in init.velocity_ned_m_s.iter().enumerate() {
                    bounds::within(
                        &format!("initial.velocity_ned_m_s[{i}]"),
                        *v,
                        bounds::MAX_INITIAL_SPEED_M_S,
                        "m/s",
                    )?;
                }
                for (i, v) in init.body_rates_deg_s.iter().enumerate() {
                    bounds::within(
                        &format!("initial.body_rates_deg_s[{i}]"),
                        *v,
                        bounds::MAX_INITIAL_RATE_DEG_S,
                        "deg/s",
                    )?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    pub(crate) fn validate_environment(&self) -> SdpsResult<()> {
        let e = &self.environment;
        require_in_range(
            "environment.atmosphere.temperature_offset_k",
            e.atmosphere.temperature_offset_k,
            -100.0,
            100.0,
            "K",
        )?;
        if let Some(p) = e.atmosphere.sea_level_pressure_pa {
            require_in_range(
                "environment.atmosphere.sea_level_pressure_pa",
                p,
                50_000.0,
                150_000.0,
                "Pa",
            )?;
        }
        if let Some(r) = e.sphere_radius_m {
            require_in_range("environment.sphere_radius_m", r, 6.0e6, 6.5e6, "m")?;
        }
        let w = &e.wind;
        if let Some(weather) = &e.weather {
            if *w != WindConfig::default() {
                return Err(SdpsError::Config(
                    "environment.weather gives the wind: remove the environment.wind keys".into(),
                ));
            }
            if let Some(m) = weather.member {
                require_in_range("environment.weather.member", m, 0.0, 1e6, "")?;
            }
            require_in_range("environment.weather.wind_scale", weather.wind_scale, 0.0, 10.0, "")?;
            require_finite("environment.weather.wind_rotation_deg", weather.wind_rotation_deg)?;
        }
        let models = [w.profile.is_some(), w.sounding.is_some(), w.exponent.is_some()];
        if models.iter().filter(|&&m| m).count() > 1 {
            return Err(SdpsError::Config(
                "environment.wind: give one wind model: speed_m_s/from_deg (constant), profile, sounding, \
                 or speed_m_s/reference_height_m/exponent (power law)"
                    .into(),
            ));
        }
        if let Some(s) = w.speed_m_s {
            require_in_range("environment.wind.speed_m_s", s, 0.0, 200.0, "m/s")?;
        }
        if let Some(d) = w.from_deg {
            require_finite("environment.wind.from_deg", d)?;
        }
        if (w.profile.is_some() || w.sounding.is_some()) && (w.speed_m_s.is_some() || w.from_deg.is_some()) {
            return Err(SdpsError::Config(
                "environment.wind: speed_m_s/from_deg cannot be combined with a profile or sounding".into(),
            ));
        }
        if w.exponent.is_some() || w.reference_height_m.is_some() {
            required("environment.wind.exponent", w.exponent, "the power law needs exponent")?;
            required(
                "environment.wind.reference_height_m",
                w.reference_height_m,
                "the power law needs reference_height_m",
            )?;
            required(
                "environment.wind.speed_m_s",
                w.speed_m_s,
                "the power law needs speed_m_s",
            )?;
        } else if w.speed_m_s.is_some() != w.from_deg.is_some() {
            return Err(SdpsError::Config(
                "environment.wind: a constant wind needs both speed_m_s and from_deg".into(),
            ));
        }
        Ok(())
    }

    pub(crate) fn validate_vehicle(&self) -> SdpsResult<()> {
        let v = &self.vehicle;
        match (v.reference_diameter_m, v.reference_area_m2) {
            (Some(d), None) => {
                bounds::positive_at_most("vehicle.reference_diameter_m", d, bounds::MAX_DIMENSION_M, "m")?;
            }
            (None, Some(a)) => {
                require_positive("vehicle.reference_area_m2", a)?;
            }
            (None, None) => {
                return Err(SdpsError::Config(
                    "vehicle.reference_diameter_m: missing: give reference_diameter_m or reference_area_m2".into(),
                ))
            }
            (Some(_), Some(_)) => {
                return Err(SdpsError::Config(
                    "vehicle: give reference_diameter_m or reference_area_m2, not both".into(),
                ))
            }
        }
        if let Some(l) = v.length_m {
            require_positive("vehicle.length_m", l)?;
        }
        let m = match (&v.mass, v.components.is_empty()) {
            (Some(m), true) => m,
            (None, false) => return Ok(()),
            (None, true) => {
                return Err(SdpsError::Config(
                    "vehicle.components: missing: give the vehicle as [[vehicle.components]] \
                     or its mass properties as [vehicle.mass]"
                        .into(),
                ))
            }
            (Some(_), false) => {
                return Err(SdpsError::Config(
                    "vehicle: give [[vehicle.components]] or [vehicle.mass], not both".into(),
                ))
            }
        };
        if !v.materials.is_empty() {
            return Err(SdpsError::Config(
                "vehicle.materials: not used without [[vehicle.components]]".into(),
            ));
        }
        bounds::positive_at_most("vehicle.mass.mass_kg", m.mass_kg, bounds::MAX_MASS_KG, "kg")?;
        bounds::within(
            "vehicle.mass.cg_station_m",
            m.cg_station_m,
            bounds::MAX_DIMENSION_M,
            "m",
        )?;
        require_finite("vehicle.mass.cg_station_m", m.cg_station_m)?;
        for (i, name) in ["Ixx", "Iyy", "Izz"].iter().enumerate() {
            let value = m.inertia_kg_m2[i];
            if !(value.is_finite() && value > 0.0) {
                return Err(SdpsError::invalid(
                    format!("vehicle.mass.inertia_kg_m2[{i}]"),
                    value,
                    format!("{name} > 0 kg m^2"),
                ));
            }
        }
        for (i, p) in m.products_of_inertia_kg_m2.iter().enumerate() {
            require_finite(&format!("vehicle.mass.products_of_inertia_kg_m2[{i}]"), *p)?;
        }
        // A real body has a positive-definite tensor whose principal moments obey
        // the triangle inequality (each at most the sum of the other two).
        let t = super::derived::inertia_tensor(m);
        let eig = t.symmetric_eigenvalues();
        let (a, b, c) = (eig[0], eig[1], eig[2]);
        let tol = 1e-9 * (a.abs() + b.abs() + c.abs());
        if a <= 0.0 || b <= 0.0 || c <= 0.0 || a > b + c + tol || b > a + c + tol || c > a + b + tol {
            return Err(SdpsError::invalid(
                "vehicle.mass",
                format!(
                    "inertia {:?}, products {:?}",
                    m.inertia_kg_m2, m.products_of_inertia_kg_m2
                ),
                "a physically possible inertia tensor (positive definite, each principal moment \
                 no larger than the sum of the other two)",
            ));
        }
        Ok(())
    }

    pub(crate) fn validate_aerodynamics(&self) -> SdpsResult<()> {
        let a = &self.aerodynamics;
        let sources = [a.table.is_some(), a.cd.is_some(), a.geometry.is_some()];
        match sources.iter().filter(|b| **b).count() {
            // With components and nothing else, the flight estimates the
            // aerodynamics from the components' outer geometry.
            0 if !self.vehicle.components.is_empty() => {}
            0 => {
                return Err(SdpsError::Config(
                    "aerodynamics.table: missing: give a coefficient table file, an [aerodynamics.geometry] to \
                     estimate one from, or a constant aerodynamics.cd"
                        .into(),
                ))
            }
            1 => {}
            _ => {
                return Err(SdpsError::Config(
                    "aerodynamics: give one of a table, a geometry or a constant cd, not several".into(),
                ))
            }
        }
        if a.geometry.is_some() && !self.vehicle.components.is_empty() {
            return Err(SdpsError::Config(
                "aerodynamics.geometry: not used with [[vehicle.components]]: the components already describe \
                 the outer shape the estimate flies; remove [aerodynamics.geometry] (or give the vehicle as \
                 [vehicle.mass])"
                    .into(),
            ));
        }
        if a.power_on_table.is_some() && a.table.is_none() {
            return Err(SdpsError::Config(
                "aerodynamics.power_on_table: goes with aerodynamics.table (the power-off set)".into(),
            ));
        }
        if let Some(g) = &a.geometry {
            g.validate("aerodynamics.geometry")?;
        }
        // The Reynolds number of the estimate comes from the air at this altitude.
        require_in_range(
            "aerodynamics.estimate_altitude_m",
            a.estimate_altitude_m,
            -5000.0,
            100_000.0,
            "m",
        )?;
        if let Some(cd) = a.cd {
            require_in_range("aerodynamics.cd", cd, 0.0, 100.0, "")?;
        }
        for (name, v) in [
            ("cn_alpha_per_rad", a.cn_alpha_per_rad),
            ("cp_station_m", a.cp_station_m),
            ("clp", a.clp),
            ("cmq", a.cmq),
            ("cnr", a.cnr),
        ] {
            if let Some(v) = v {
                require_finite(&format!("aerodynamics.{name}"), v)?;
            }
        }
        if let Some(station) = a.damping_reference_m {
            const KEY: &str = "aerodynamics.damping_reference_m";
            if a.table.is_none() {
                return Err(SdpsError::invalid(
                    KEY,
                    station,
                    "only with aerodynamics.table (it is the reference point of a table's rate derivatives)",
                ));
            }
            match self.vehicle.length_m {
                Some(length) => require_in_range(KEY, station, 0.0, length, "m (a station on the body)")?,
                None => require_non_negative(KEY, station)?,
            };
        }
        if let Some(l) = a.reference_lengths_m {
            for (i, v) in l.iter().enumerate() {
                require_positive(&format!("aerodynamics.reference_lengths_m[{i}]"), *v)?;
            }
        }
        for (name, v) in [
            ("cd", a.scale.cd),
            ("cn", a.scale.cn),
            ("cm", a.scale.cm),
            ("damping", a.scale.damping),
        ] {
            require_in_range(&format!("aerodynamics.scale.{name}"), v, 0.0, 100.0, "")?;
        }
        Ok(())
    }

    /// The motor section; `check_hybrid` checks the sections of a hybrid
    /// (it converts them to the motor model's configuration).
    pub(crate) fn validate_motor(&self, check_hybrid: impl Fn(&MotorConfig) -> SdpsResult<()>) -> SdpsResult<()> {
        let m = &self.motor;
        reject_hybrid_sections(m)?;
        match m.kind {
            MotorKind::None => return Ok(()),
            MotorKind::Hybrid => check_hybrid(m)?,
            MotorKind::ConstantThrust => {
                bounds::positive_at_most(
                    "motor.thrust_n",
                    required(
                        "motor.thrust_n",
                        m.thrust_n,
                        "kind = \"constant_thrust\" needs thrust_n",
                    )?,
                    bounds::MAX_THRUST_N,
                    "N",
                )?;
                bounds::positive_at_most(
                    "motor.burn_time_s",
                    required(
                        "motor.burn_time_s",
                        m.burn_time_s,
                        "kind = \"constant_thrust\" needs burn_time_s",
                    )?,
                    bounds::MAX_BURN_TIME_S,
                    "s",
                )?;
                let in_components = self
                    .vehicle
                    .components
                    .iter()
                    .any(|c| c.shape == super::vehicle::ComponentShape::FuelGrain);
                if m.propellant_mass_kg.is_none()
                    && m.oxidizer_mass_kg.is_none()
                    && m.fuel_mass_kg.is_none()
                    && !in_components
                {
                    return Err(SdpsError::Config(
                        "motor.propellant_mass_kg: missing: give propellant_mass_kg, or oxidizer_mass_kg and fuel_mass_kg"
                            .into(),
                    ));
                }
            }
            MotorKind::Curve => {
                if m.file.is_none() && m.designation.is_none() {
                    return Err(SdpsError::Config(
                        "motor.file: missing: kind = \"curve\" needs a thrust-curve file, or a motor.designation \
                         from the motor database"
                            .into(),
                    ));
                }
            }
        }
        if m.kind != MotorKind::Curve {
            for (key, given) in [
                ("hardware_mass_kg", m.hardware_mass_kg.is_some()),
                ("length_m", m.length_m.is_some()),
            ] {
                if given {
                    return Err(SdpsError::Config(format!(
                        "motor.{key}: only used by kind = \"curve\" (a thrust-curve motor)"
                    )));
                }
            }
        }
        if let Some(v) = m.hardware_mass_kg {
            require_non_negative("motor.hardware_mass_kg", v)?;
        }
        if let Some(v) = m.length_m {
            require_positive("motor.length_m", v)?;
        }
        if m.propellant_mass_kg.is_some() && (m.oxidizer_mass_kg.is_some() || m.fuel_mass_kg.is_some()) {
            return Err(SdpsError::Config(
                "motor: give propellant_mass_kg or oxidizer_mass_kg/fuel_mass_kg, not both".into(),
            ));
        }
        for (name, v) in [
            ("propellant_mass_kg", m.propellant_mass_kg),
            ("oxidizer_mass_kg", m.oxidizer_mass_kg),
            ("fuel_mass_kg", m.fuel_mass_kg),
        ] {
            if let Some(v) = v {
                require_non_negative(&format!("motor.{name}"), v)?;
            }
        }
        for (name, v) in [
            ("propellant_cg_station_m", m.propellant_cg_station_m),
            ("nozzle_exit_station_m", m.nozzle_exit_station_m),
        ] {
            if let Some(v) = v {
                require_finite(&format!("motor.{name}"), v)?;
            }
        }
        require_non_negative("motor.ignition_time_s", m.ignition_time_s)?;
        for (i, v) in m.misalignment_deg.iter().enumerate() {
            require_in_range(&format!("motor.misalignment_deg[{i}]"), *v, -10.0, 10.0, "deg")?;
        }
        Ok(())
    }

    pub(crate) fn validate_recovery(&self) -> SdpsResult<()> {
        let mut names = std::collections::HashSet::new();
        for (i, p) in self.recovery.parachutes.iter().enumerate() {
            let key = format!("recovery.parachutes[{i}]");
            if p.name.trim().is_empty() {
                return Err(SdpsError::Config(format!("{key}.name: expected a non-empty name")));
            }
            if !names.insert(p.name.as_str()) {
                return Err(SdpsError::invalid(
                    format!("{key}.name"),
                    &p.name,
                    "a name not used by another parachute",
                ));
            }
            match (p.cds_m2, p.cd, p.diameter_m) {
                (Some(cds), None, None) => {
                    require_positive(&format!("{key}.cds_m2"), cds)?;
                }
                (None, Some(cd), Some(d)) => {
                    require_positive(&format!("{key}.cd"), cd)?;
                    require_positive(&format!("{key}.diameter_m"), d)?;
                }
                _ => {
                    return Err(SdpsError::Config(format!(
                        "{key} ({}): give cds_m2, or cd and diameter_m",
                        p.name
                    )))
                }
            }
            bounds::within(&format!("{key}.cy"), p.cy, bounds::MAX_CANOPY_CY, "")?;
            require_non_negative(&format!("{key}.delay_s"), p.delay_s)?;
            match p.trigger {
                Trigger::Apogee => {}
                Trigger::Altitude => {
                    let alt = required(
                        &format!("{key}.altitude_m"),
                        p.altitude_m,
                        "trigger = \"altitude\" needs altitude_m above the ground",
                    )?;
                    require_positive(&format!("{key}.altitude_m"), alt)?;
                }
                Trigger::Time => {
                    let t = required(&format!("{key}.time_s"), p.time_s, "trigger = \"time\" needs time_s")?;
                    require_non_negative(&format!("{key}.time_s"), t)?;
                }
            }
        }
        Ok(())
    }

    pub(crate) fn validate_simulation(&self) -> SdpsResult<()> {
        let s = &self.simulation;
        require_in_range("simulation.step_s", s.step_s, 1e-6, 10.0, "s")?;
        require_in_range("simulation.rtol", s.rtol, 1e-14, 1e-2, "")?;
        require_in_range("simulation.atol", s.atol, 1e-14, 1.0, "")?;
        require_positive("simulation.max_step_s", s.max_step_s)?;
        require_in_range("simulation.max_time_s", s.max_time_s, 1e-3, 1.0e6, "s")?;
        require_non_negative("simulation.output_step_s", s.output_step_s)?;
        if s.output_step_s > 0.0 && s.max_time_s / s.output_step_s > bounds::MAX_HISTORY_ROWS {
            return Err(SdpsError::invalid(
                "simulation.output_step_s",
                crate::error::compact_number(s.output_step_s),
                format!(
                    "at least {:e} s: max_time_s / output_step_s is at most {:e} recorded rows",
                    s.max_time_s / bounds::MAX_HISTORY_ROWS,
                    bounds::MAX_HISTORY_ROWS
                ),
            ));
        }
        require_non_negative("simulation.suppress_aero_angles_s", s.suppress_aero_angles_s)?;
        require_non_negative("simulation.suppress_wind_s", s.suppress_wind_s)?;
        Ok(())
    }
}

/// Rejects hybrid sections in a motor of another kind.
pub fn reject_hybrid_sections(m: &MotorConfig) -> SdpsResult<()> {
    if m.kind == MotorKind::Hybrid {
        return Ok(());
    }
    for (key, given) in [
        ("tank", m.tank.is_some()),
        ("injector", m.injector.is_some()),
        ("grain", m.grain.is_some()),
        ("nozzle", m.nozzle.is_some()),
        ("c_star_efficiency", m.c_star_efficiency.is_some()),
    ] {
        if given {
            return Err(SdpsError::Config(format!(
                "motor.{key}: only used by kind = \"hybrid\""
            )));
        }
    }
    Ok(())
}
