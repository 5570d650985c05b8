//! Conversion of `[[vehicle.components]]` into the placed primitives of
//! [`crate::vehicle`], with every value checked under the key the user wrote
//! (`vehicle.components.<name>.<field>`), and the propellant they hold checked
//! against the motor section.

use std::collections::{BTreeMap, HashSet};
use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::aero::FinProfile;
use crate::case::vehicle::{ComponentConfig, ComponentShape, PlateNormal};
use crate::case::{bounds, Case};
use crate::env::{LaunchDayOffsets, StandardAtmosphere};
use crate::error::{SdpsError, SdpsResult};
use crate::propulsion::n2o;
pub(crate) mod pods;
mod propellant;
use pods::{check_pod_sets, pod_copies, pod_set};
pub use pods::{pod_angles_rad, pod_key, PodCopy};
use propellant::propellant;

use crate::vehicle::{
    Axis, Component, Cylinder, Fill, FinPlanform, FlatPlate, Frustum, FuelGrain, HemisphericalShell, InertiaComponents,
    LaunchLug, MassModel, MassProperties, Materials, NoseCone, NoseProfile, OxidizerTank, PlanarFinSet, PointMass,
    RailButton, RailGuide, Shape, TubeFinSet, Vehicle, COMPONENTS_KEY,
};

/// A component converted for the mass model.
#[derive(Debug, Clone, PartialEq)]
pub enum PartKind {
    /// A rigid part placed in the vehicle.
    Fixed(Component),
    /// The fuel grain (density = its mass over its volume) and its port radius at ignition.
    Grain { grain: FuelGrain, port_radius_m: f64 },
    /// The oxidizer tank and the liquid and vapour densities its contents have at ignition.
    Tank {
        tank: OxidizerTank,
        liquid_density_kg_m3: f64,
        vapour_density_kg_m3: f64,
        /// The N2O temperature the densities come from (None when given directly).
        temperature_k: Option<f64>,
    },
}

/// One component, converted.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The component's name; a pod's copy is "<name> (pod <i>)", i from 1.
    pub name: String,
    pub shape: ComponentShape,
    pub kind: PartKind,
    /// The pod a copy belongs to; None on the main body.
    pub pod: Option<PodCopy>,
}

/// The vehicle's components in case order, converted and checked, and the
/// propellant they hold.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleParts {
    pub parts: Vec<Part>,
    /// The mass properties the conversion computed (to check each rigid
    /// component), with the component each is of, in the order of the rigid
    /// parts (None for a pod's copy): the empty vehicle is their sum.
    checked_mass: Vec<(Component, Option<MassProperties>)>,
    /// Oxidizer in the tank at ignition (`motor.oxidizer_mass_kg`), kg.
    pub oxidizer_mass_kg: f64,
    /// Fuel in the grain at ignition, kg.
    pub fuel_mass_kg: f64,
}

impl VehicleParts {
    /// The rigid parts as a [`Vehicle`].
    pub fn fixed_vehicle(&self) -> Vehicle {
        Vehicle::from_components(
            self.parts
                .iter()
                .filter_map(|p| match &p.kind {
                    PartKind::Fixed(c) => Some(c.clone()),
                    _ => None,
                })
                .collect(),
        )
    }

    /// Composite mass properties of the rigid parts (the empty vehicle): the
    /// sum, in order, of the properties the conversion computed, as
    /// [`Vehicle::mass_properties`] sums them (so bit for bit its result); a
    /// part changed since, a pod's copy, or names a budget would refuse, are
    /// left to [`Vehicle::mass_properties`] itself.
    pub fn fixed_mass_properties(&self) -> SdpsResult<MassProperties> {
        let fixed: Vec<&Component> = self
            .parts
            .iter()
            .filter_map(|p| match &p.kind {
                PartKind::Fixed(c) => Some(c),
                _ => None,
            })
            .collect();
        let mut names = HashSet::new();
        let usable = fixed.len() == self.checked_mass.len()
            && fixed
                .iter()
                .all(|c| !c.name.trim().is_empty() && names.insert(c.name.as_str()));
        if !usable {
            return self.fixed_vehicle().mass_properties();
        }
        let mut props = Vec::with_capacity(fixed.len());
        for (c, (checked, mass)) in fixed.iter().zip(&self.checked_mass) {
            props.push(match mass {
                Some(m) if checked == *c => *m,
                _ => c.mass_properties(&format!("{COMPONENTS_KEY}.{}", c.name))?,
            });
        }
        Ok(props.into_iter().sum())
    }

    pub fn grain(&self) -> Option<(&Part, FuelGrain, f64)> {
        self.parts.iter().find_map(|p| match p.kind {
            PartKind::Grain { grain, port_radius_m } => Some((p, grain, port_radius_m)),
            _ => None,
        })
    }

    pub fn tank(&self) -> Option<(&Part, OxidizerTank, f64, f64)> {
        self.parts.iter().find_map(|p| match p.kind {
            PartKind::Tank {
                tank,
                liquid_density_kg_m3,
                vapour_density_kg_m3,
                ..
            } => Some((p, tank, liquid_density_kg_m3, vapour_density_kg_m3)),
            _ => None,
        })
    }

    /// True when the propellant is in the components (a grain or a tank).
    pub fn holds_propellant(&self) -> bool {
        self.grain().is_some() || self.tank().is_some()
    }

    /// The launch lugs and rail buttons, fore to aft: the stations the rail
    /// phase reads (a lug holds the rod over its length; a button holds the
    /// rail's slot at its waist, `inner_diameter_m` wide about its axis).
    pub fn rail_guides(&self) -> Vec<RailGuide> {
        let mut guides: Vec<RailGuide> = self
            .parts
            .iter()
            .filter(|p| p.pod.is_none()) // a pod's guides do not ride the vehicle's rail
            .filter_map(|p| match &p.kind {
                PartKind::Fixed(c) => match &c.shape {
                    Shape::LaunchLug(l) => Some(RailGuide {
                        name: p.name.clone(),
                        fore_station_m: c.position_m,
                        aft_station_m: c.position_m + l.length_m,
                        direction_rad: c.roll_rad + l.direction_rad,
                        standoff_m: 2.0 * l.outer_radius_m,
                    }),
                    Shape::RailButton(b) => Some(RailGuide {
                        name: p.name.clone(),
                        fore_station_m: c.position_m - 0.5 * b.inner_diameter_m,
                        aft_station_m: c.position_m + 0.5 * b.inner_diameter_m,
                        direction_rad: c.roll_rad + b.direction_rad,
                        standoff_m: b.height_m,
                    }),
                    _ => None,
                },
                _ => None,
            })
            .collect();
        guides.sort_by(|a, b| a.fore_station_m.total_cmp(&b.fore_station_m));
        guides
    }

    /// The rigid parts of the main body (no pod), as a [`Vehicle`]: the outer
    /// shape the aerodynamics estimate takes for the main body.
    pub fn main_body_vehicle(&self) -> Vehicle {
        Vehicle::from_components(
            self.parts
                .iter()
                .filter(|p| p.pod.is_none())
                .filter_map(|p| match &p.kind {
                    PartKind::Fixed(c) => Some(c.clone()),
                    _ => None,
                })
                .collect(),
        )
    }

    /// One pod of the set `set` on the vehicle axis, under its components'
    /// own names: the outer shape of the pod the aerodynamics estimate takes
    /// (every pod of a set is the same body; the estimate sums them).
    pub fn pod_vehicle(&self, set: &str) -> Vehicle {
        Vehicle::from_components(
            self.parts
                .iter()
                .filter_map(|p| match (&p.kind, &p.pod) {
                    (PartKind::Fixed(c), Some(pod)) if pod.set == set && pod.index == 0 => {
                        let mut on_axis = c.clone();
                        on_axis.name = pod.component.clone();
                        (on_axis.offset_y_m, on_axis.offset_z_m, on_axis.roll_rad) = (0.0, 0.0, 0.0);
                        Some(on_axis)
                    }
                    _ => None,
                })
                .collect(),
        )
    }

    /// The furthest aft station any component reaches, m.
    pub fn aft_station_m(&self) -> f64 {
        self.parts.iter().map(part_aft_station_m).fold(0.0, f64::max)
    }
}

fn part_aft_station_m(p: &Part) -> f64 {
    match &p.kind {
        PartKind::Grain { grain, .. } => grain.position_m + grain.length_m,
        PartKind::Tank { tank, .. } => tank.position_m + tank.length_m,
        PartKind::Fixed(c) => {
            let length = match &c.shape {
                Shape::FlatPlate(s) => s.sides_m().x,
                Shape::Cylinder(s) => s.length_m,
                Shape::Frustum(s) => s.length_m,
                Shape::NoseCone(s) => s.length_m,
                Shape::Fin(f) => f.root_chord_m.max(f.sweep_m + f.tip_chord_m),
                Shape::FinSet(s) => s.fin.root_chord_m.max(s.fin.sweep_m + s.fin.tip_chord_m),
                Shape::PlanarFins(s) => s.planform.integrals().x_max_m,
                Shape::TubeFins(s) => s.length_m,
                Shape::LaunchLug(s) => s.length_m,
                Shape::RailButton(s) => 0.5 * s.outer_diameter_m,
                Shape::PointMass(_) => 0.0,
                Shape::Canopy(s) => 0.5 * s.diameter_m,
            };
            c.position_m + length
        }
    }
}

/// `vehicle.components.<name>.<field>`.
pub fn component_key(name: &str, field: &str) -> String {
    format!("{COMPONENTS_KEY}.{name}.{field}")
}

/// Checks and converts one component at a time, naming its keys.
struct Reader<'a> {
    c: &'a ComponentConfig,
    materials: &'a Materials,
}

impl Reader<'_> {
    fn key(&self, field: &str) -> String {
        component_key(&self.c.name, field)
    }

    fn missing(&self, field: &str) -> SdpsError {
        SdpsError::Config(format!(
            "{}: missing: shape = \"{}\" needs {field}",
            self.key(field),
            self.c.shape.name()
        ))
    }

    fn need(&self, field: &str, v: Option<f64>) -> SdpsResult<f64> {
        v.ok_or_else(|| self.missing(field))
    }

    fn positive(&self, field: &str, v: Option<f64>) -> SdpsResult<f64> {
        let v = self.need(field, v)?;
        if field.ends_with("_m") {
            return bounds::positive_at_most(&self.key(field), v, bounds::MAX_DIMENSION_M, "m");
        }
        if field.ends_with("_kg") {
            return bounds::positive_at_most(&self.key(field), v, bounds::MAX_MASS_KG, "kg");
        }
        crate::error::require_positive(&self.key(field), v)
    }

    fn non_negative(&self, field: &str, v: f64) -> SdpsResult<f64> {
        crate::error::require_non_negative(&self.key(field), v)
    }

    /// A wall thinner than half of `diameter_field`'s value.
    fn wall(&self, wall: f64, diameter: f64, diameter_field: &str) -> SdpsResult<f64> {
        let t = crate::error::require_positive(&self.key("wall_m"), wall)?;
        if t >= 0.5 * diameter {
            return Err(SdpsError::invalid(
                self.key("wall_m"),
                t,
                format!("a wall thinner than half of {diameter_field} ({} m)", 0.5 * diameter),
            ));
        }
        Ok(t)
    }

    /// A diameter from 0 to below `outer` (named by `outer_field`).
    fn inner_diameter(&self, field: &str, d: f64, outer: f64, outer_field: &str, allow_zero: bool) -> SdpsResult<f64> {
        let ok = d.is_finite() && (if allow_zero { d >= 0.0 } else { d > 0.0 }) && d < outer;
        if !ok {
            let lo = if allow_zero { ">= 0" } else { "> 0" };
            return Err(SdpsError::invalid(
                self.key(field),
                d,
                format!("a diameter {lo} and < {outer_field} ({outer} m)"),
            ));
        }
        Ok(d)
    }

    /// A fin count of at least 1.
    fn count(&self) -> SdpsResult<u32> {
        let count = self.c.count.ok_or_else(|| self.missing("count"))?;
        if count == 0 {
            return Err(SdpsError::invalid(self.key("count"), count, "at least 1 fin"));
        }
        Ok(count)
    }

    /// The body diameter under a fin set, lug or button (default: the reference diameter).
    fn body_diameter(&self, case: &Case) -> SdpsResult<f64> {
        self.non_negative(
            "body_diameter_m",
            self.c.body_diameter_m.unwrap_or_else(|| reference_diameter_m(case)),
        )
    }

    /// `radial_direction_deg` plus nothing (roll_deg rolls the placed component), rad.
    fn radial_direction_rad(&self) -> SdpsResult<f64> {
        let d = self.c.radial_direction_deg.unwrap_or(0.0);
        Ok(crate::error::require_finite(&self.key("radial_direction_deg"), d)?.to_radians())
    }

    /// The inner diameter of a tube of outer diameter `d`: from wall_m or
    /// inner_diameter_m (exactly one); `what` and `hint` complete the message.
    fn tube_inner_diameter(&self, d: f64, what: &str, hint: &str) -> SdpsResult<f64> {
        let c = self.c;
        match (c.wall_m, c.inner_diameter_m) {
            (Some(t), None) => Ok(d - 2.0 * self.wall(t, d, "outer_diameter_m")?),
            (None, Some(di)) => self.inner_diameter("inner_diameter_m", di, d, "outer_diameter_m", false),
            (None, None) => Err(SdpsError::Config(
                format!(
                    "{}.{}: missing: {what} needs wall_m or inner_diameter_m {hint}",
                    COMPONENTS_KEY, c.name
                )
                .trim_end()
                .to_string(),
            )),
            (Some(_), Some(_)) => Err(SdpsError::Config(format!(
                "{}.{}: give wall_m or inner_diameter_m, not both",
                COMPONENTS_KEY, c.name
            ))),
        }
    }

    /// The fill of one of `count` identical parts: a given mass is split evenly.
    fn fill_per(&self, count: u32) -> SdpsResult<Fill> {
        Ok(match self.fill()? {
            Fill::Mass { mass_kg } => Fill::mass(mass_kg / count as f64),
            f => f,
        })
    }

    /// Exactly one of material, density_kg_m3, mass_kg.
    fn fill(&self) -> SdpsResult<Fill> {
        let c = self.c;
        let given = [c.material.is_some(), c.density_kg_m3.is_some(), c.mass_kg.is_some()]
            .iter()
            .filter(|&&g| g)
            .count();
        if given != 1 {
            let what = if given == 0 {
                "missing: give"
            } else {
                "give only one of"
            };
            return Err(SdpsError::Config(format!(
                "{}.{}: {what} material, density_kg_m3 or mass_kg",
                COMPONENTS_KEY, c.name
            )));
        }
        if let Some(m) = &c.material {
            return self.materials.fill(&self.key("material"), m);
        }
        if let Some(d) = c.density_kg_m3 {
            return bounds::positive_at_most(&self.key("density_kg_m3"), d, bounds::MAX_DENSITY_KG_M3, "kg/m^3")
                .map(Fill::density);
        }
        // 0 kg: a shape that weighs nothing (its mass counted elsewhere, as OpenRocket's
        // mass and CG overrides put it); it still shapes the aerodynamics.
        if c.mass_kg == Some(0.0) {
            return Ok(Fill::mass(0.0));
        }
        bounds::positive_at_most(
            &self.key("mass_kg"),
            c.mass_kg.unwrap_or(f64::NAN),
            bounds::MAX_MASS_KG,
            "kg",
        )
        .map(Fill::mass)
    }
}

/// The default body diameter at the fin root: the reference diameter.
fn reference_diameter_m(case: &Case) -> f64 {
    match (case.vehicle.reference_diameter_m, case.vehicle.reference_area_m2) {
        (Some(d), _) => d,
        (None, Some(a)) => (4.0 * a / PI).sqrt(),
        _ => 0.0,
    }
}

/// The air temperature at the pad: the standard atmosphere with the case's offsets.
pub(crate) fn pad_temperature_k(case: &Case) -> SdpsResult<f64> {
    let a = &case.environment.atmosphere;
    let atm = StandardAtmosphere::with_offsets(&LaunchDayOffsets {
        temperature_offset_k: a.temperature_offset_k,
        sea_level_pressure_pa: a.sea_level_pressure_pa,
    })?;
    Ok(atm.at(case.launch.elevation_m)?.temperature_k)
}

fn nose_profile(r: &Reader) -> SdpsResult<NoseProfile> {
    let c = r.c;
    Ok(match c.shape {
        ComponentShape::TangentOgive => NoseProfile::TangentOgive,
        ComponentShape::Conical => NoseProfile::Conical,
        ComponentShape::Elliptical => NoseProfile::Elliptical,
        ComponentShape::VonKarman => NoseProfile::VON_KARMAN,
        ComponentShape::LvHaack => NoseProfile::LV_HAACK,
        ComponentShape::Haack => {
            // OpenRocket offers C from 0 to 1/3; beyond it the profile bulges past the base radius.
            let c = c.shape_parameter.unwrap_or(0.0);
            crate::error::require_in_range(&r.key("shape_parameter"), c, 0.0, 1.0 / 3.0, "")?;
            NoseProfile::Haack { c }
        }
        ComponentShape::Parabolic => {
            let k = c.shape_parameter.unwrap_or(1.0);
            crate::error::require_in_range(&r.key("shape_parameter"), k, 0.0, 1.0, "")?;
            NoseProfile::Parabolic { k }
        }
        ComponentShape::PowerSeries => {
            let n = r.need("shape_parameter", c.shape_parameter)?;
            if !(n > 0.0 && n <= 1.0) {
                return Err(SdpsError::invalid(
                    r.key("shape_parameter"),
                    n,
                    "an exponent n > 0 and <= 1",
                ));
            }
            NoseProfile::PowerSeries { n }
        }
        _ => unreachable!("a nose shape"),
    })
}

/// Converts one component; `case` supplies defaults (reference diameter, pad temperature).
/// A rigid component also gives the mass properties its check computed.
fn convert(r: &Reader, case: &Case) -> SdpsResult<(PartKind, Option<MassProperties>)> {
    let checked = std::cell::Cell::new(None);
    let kind = convert_checked(r, case, &checked)?;
    Ok((kind, checked.get()))
}

fn convert_checked(r: &Reader, case: &Case, checked: &std::cell::Cell<Option<MassProperties>>) -> SdpsResult<PartKind> {
    let c = r.c;
    let place = |shape: Shape| -> SdpsResult<PartKind> {
        let comp = Component {
            name: c.name.clone(),
            position_m: crate::error::require_finite(&r.key("position_m"), c.position_m)?,
            offset_y_m: crate::error::require_finite(&r.key("offset_y_m"), c.offset_y_m)?,
            offset_z_m: crate::error::require_finite(&r.key("offset_z_m"), c.offset_z_m)?,
            roll_rad: crate::error::require_finite(&r.key("roll_deg"), c.roll_deg)?.to_radians(),
            shape,
        };
        // Errors the checks above leave to the primitive name its own fields.
        checked.set(Some(comp.mass_properties(&format!("{COMPONENTS_KEY}.{}", c.name))?));
        Ok(PartKind::Fixed(comp))
    };
    match c.shape {
        s if s.is_nose() => {
            let length = r.positive("length_m", c.length_m)?;
            let d = r.positive("outer_diameter_m", c.outer_diameter_m)?;
            let profile = nose_profile(r)?;
            if profile == NoseProfile::TangentOgive && length < 0.5 * d {
                return Err(SdpsError::invalid(
                    r.key("length_m"),
                    length,
                    format!(
                        "a length >= half of outer_diameter_m ({} m) for a tangent ogive",
                        0.5 * d
                    ),
                ));
            }
            let fill = r.fill()?;
            let nose = match c.wall_m {
                Some(t) => NoseCone::shell(profile, length, 0.5 * d, r.wall(t, d, "outer_diameter_m")?, fill),
                None => NoseCone::solid(profile, length, 0.5 * d, fill),
            };
            place(nose.into())
        }
        ComponentShape::Tube => {
            let length = r.positive("length_m", c.length_m)?;
            let d = r.positive("outer_diameter_m", c.outer_diameter_m)?;
            let inner = r.tube_inner_diameter(d, "a tube", "(a solid disc is shape = \"bulkhead\")")?;
            place(Cylinder::tube(length, 0.5 * d, 0.5 * inner, r.fill()?).into())
        }
        ComponentShape::Bulkhead => {
            let length = r.positive("length_m", c.length_m)?;
            let d = r.positive("outer_diameter_m", c.outer_diameter_m)?;
            place(Cylinder::bulkhead(length, 0.5 * d, r.fill()?).into())
        }
        ComponentShape::Transition => {
            let length = r.positive("length_m", c.length_m)?;
            let d0 = r.non_negative("fore_diameter_m", r.need("fore_diameter_m", c.fore_diameter_m)?)?;
            let d1 = r.non_negative("aft_diameter_m", r.need("aft_diameter_m", c.aft_diameter_m)?)?;
            if d0 == 0.0 && d1 == 0.0 {
                return Err(SdpsError::invalid(
                    r.key("aft_diameter_m"),
                    d1,
                    "a diameter > 0 (fore_diameter_m is 0 too)",
                ));
            }
            let fill = r.fill()?;
            let f = match c.wall_m {
                Some(t) => {
                    let field = if d0 >= d1 { "fore_diameter_m" } else { "aft_diameter_m" };
                    let wall = r.wall(t, d0.max(d1), field)?;
                    Frustum::shell(length, 0.5 * d0, 0.5 * d1, wall, fill)
                }
                None => Frustum::solid(length, 0.5 * d0, 0.5 * d1, fill),
            };
            place(f.into())
        }
        s if s.is_planar_fins() => {
            let count = r.count()?;
            let planform = match s {
                ComponentShape::TrapezoidalFins => FinPlanform::Trapezoidal {
                    root_chord_m: r.positive("root_chord_m", c.root_chord_m)?,
                    tip_chord_m: r.non_negative("tip_chord_m", r.need("tip_chord_m", c.tip_chord_m)?)?,
                    span_m: r.positive("span_m", c.span_m)?,
                    sweep_m: crate::error::require_finite(&r.key("sweep_m"), r.need("sweep_m", c.sweep_m)?)?,
                },
                ComponentShape::EllipticalFins => FinPlanform::Elliptical {
                    root_chord_m: r.positive("root_chord_m", c.root_chord_m)?,
                    span_m: r.positive("span_m", c.span_m)?,
                },
                _ => {
                    let points = c.points_m.clone().ok_or_else(|| r.missing("points_m"))?;
                    for (i, p) in points.iter().enumerate() {
                        for v in p {
                            bounds::within(&r.key(&format!("points_m[{i}]")), *v, bounds::MAX_DIMENSION_M, "m")?;
                        }
                    }
                    FinPlanform::FreeForm { points_m: points }
                }
            };
            planform.validate(&format!("{COMPONENTS_KEY}.{}", c.name))?;
            let thickness = r.positive("thickness_m", c.thickness_m)?;
            let body = r.body_diameter(case)?;
            let fillet = bounds::within(
                &r.key("fillet_radius_m"),
                r.non_negative("fillet_radius_m", c.fillet_radius_m.unwrap_or(0.0))?,
                bounds::MAX_DIMENSION_M,
                "m",
            )?;
            let relative_volume = match c.cross_section.unwrap_or_default() {
                FinProfile::Square => 1.0,
                FinProfile::Rounded => 0.99,
                FinProfile::Airfoil => 0.85,
            };
            place(
                PlanarFinSet {
                    planform,
                    count,
                    thickness_m: thickness,
                    body_radius_m: 0.5 * body,
                    roll_offset_rad: 0.0,
                    fillet_radius_m: fillet,
                    relative_volume,
                    fill: r.fill_per(count)?,
                }
                .into(),
            )
        }
        ComponentShape::TubeFins => {
            let count = r.count()?;
            let length = r.positive("length_m", c.length_m)?;
            let d = r.positive("outer_diameter_m", c.outer_diameter_m)?;
            let inner = r.tube_inner_diameter(d, "a tube fin", "")?;
            let body = r.body_diameter(case)?;
            place(
                TubeFinSet {
                    length_m: length,
                    outer_radius_m: 0.5 * d,
                    inner_radius_m: 0.5 * inner,
                    body_radius_m: 0.5 * body,
                    count,
                    roll_offset_rad: 0.0,
                    fill: r.fill_per(count)?,
                }
                .into(),
            )
        }
        ComponentShape::LaunchLug => {
            let length = r.positive("length_m", c.length_m)?;
            let d = r.positive("outer_diameter_m", c.outer_diameter_m)?;
            let inner = r.tube_inner_diameter(d, "a launch lug", "")?;
            place(
                LaunchLug {
                    length_m: length,
                    outer_radius_m: 0.5 * d,
                    inner_radius_m: 0.5 * inner,
                    body_radius_m: 0.5 * r.body_diameter(case)?,
                    direction_rad: r.radial_direction_rad()?,
                    fill: r.fill()?,
                }
                .into(),
            )
        }
        ComponentShape::RailButton => {
            let button = RailButton {
                outer_diameter_m: r.positive("outer_diameter_m", c.outer_diameter_m)?,
                inner_diameter_m: r.positive("inner_diameter_m", c.inner_diameter_m)?,
                height_m: r.positive("height_m", c.height_m)?,
                base_height_m: r.non_negative("base_height_m", c.base_height_m.unwrap_or(0.0))?,
                flange_height_m: r.non_negative("flange_height_m", r.need("flange_height_m", c.flange_height_m)?)?,
                body_radius_m: 0.5 * r.body_diameter(case)?,
                direction_rad: r.radial_direction_rad()?,
                fill: r.fill()?,
            };
            button.validate(&format!("{COMPONENTS_KEY}.{}", c.name))?;
            place(button.into())
        }
        ComponentShape::Plate => {
            let t = r.positive("thickness_m", c.thickness_m)?;
            let w = r.positive("width_m", c.width_m)?;
            let h = r.positive("height_m", c.height_m)?;
            let normal = match c.normal.unwrap_or_default() {
                PlateNormal::X => Axis::X,
                PlateNormal::Y => Axis::Y,
                PlateNormal::Z => Axis::Z,
            };
            place(FlatPlate::new(t, w, h, normal, r.fill()?).into())
        }
        ComponentShape::PointMass => {
            let m = r.positive("mass_kg", c.mass_kg)?;
            let point = match (c.inertia_kg_m2, c.products_of_inertia_kg_m2) {
                (None, None) => PointMass::new(m),
                (i, p) => {
                    let [ixx, iyy, izz] = i.unwrap_or([0.0; 3]);
                    let [ixy, ixz, iyz] = p.unwrap_or([0.0; 3]);
                    let inertia = InertiaComponents {
                        ixx_kg_m2: ixx,
                        iyy_kg_m2: iyy,
                        izz_kg_m2: izz,
                        ixy_kg_m2: ixy,
                        ixz_kg_m2: ixz,
                        iyz_kg_m2: iyz,
                    };
                    inertia.validate(&r.key("inertia_kg_m2"))?;
                    PointMass::with_inertia(m, inertia)
                }
            };
            place(point.into())
        }
        ComponentShape::Parachute => {
            let length = r.positive("length_m", c.length_m)?;
            let d = r.positive("outer_diameter_m", c.outer_diameter_m)?;
            let m = r.positive("mass_kg", c.mass_kg)?;
            if let Some(dc) = c.canopy_diameter_m {
                crate::error::require_positive(&r.key("canopy_diameter_m"), dc)?;
            }
            place(crate::vehicle::packed_parachute(length, d, m).into())
        }
        ComponentShape::FuelGrain => {
            let length = r.positive("length_m", c.length_m)?;
            let d = r.positive("outer_diameter_m", c.outer_diameter_m)?;
            let port = r.need("port_diameter_m", c.port_diameter_m)?;
            let port = r.inner_diameter("port_diameter_m", port, d, "outer_diameter_m", false)?;
            let volume = PI / 4.0 * (d * d - port * port) * length;
            let density = match r.fill()? {
                Fill::Density { density_kg_m3 } => density_kg_m3,
                Fill::Mass { mass_kg } => mass_kg / volume,
            };
            let position = crate::error::require_finite(&r.key("position_m"), c.position_m)?;
            Ok(PartKind::Grain {
                grain: FuelGrain::new(position, length, 0.5 * d, density),
                port_radius_m: 0.5 * port,
            })
        }
        ComponentShape::OxidizerTank => {
            let length = r.positive("length_m", c.length_m)?;
            let d = r.positive("inner_diameter_m", c.inner_diameter_m)?;
            let position = crate::error::require_finite(&r.key("position_m"), c.position_m)?;
            let (rho_l, rho_v, temperature) = match (c.liquid_density_kg_m3, c.vapour_density_kg_m3) {
                (Some(l), Some(v)) => {
                    if c.temperature_k.is_some() {
                        return Err(SdpsError::Config(format!(
                            "{}.{}: give temperature_k (saturated N2O) or liquid_density_kg_m3 and \
                             vapour_density_kg_m3, not both",
                            COMPONENTS_KEY, c.name
                        )));
                    }
                    let l = crate::error::require_positive(&r.key("liquid_density_kg_m3"), l)?;
                    let v = crate::error::require_non_negative(&r.key("vapour_density_kg_m3"), v)?;
                    if v >= l {
                        return Err(SdpsError::invalid(
                            r.key("vapour_density_kg_m3"),
                            v,
                            format!("a density below liquid_density_kg_m3 ({l})"),
                        ));
                    }
                    (l, v, None)
                }
                (None, None) => {
                    let t = match c.temperature_k {
                        Some(t) => t,
                        None => pad_temperature_k(case)?,
                    };
                    let what = if c.temperature_k.is_some() {
                        r.key("temperature_k")
                    } else {
                        format!("{} (default: the air at the pad)", r.key("temperature_k"))
                    };
                    let sat = n2o::saturation(n2o::check_temperature(&what, t)?)?;
                    (sat.liquid_density_kg_m3, sat.vapour_density_kg_m3, Some(t))
                }
                (l, _) => {
                    let field = if l.is_none() {
                        "liquid_density_kg_m3"
                    } else {
                        "vapour_density_kg_m3"
                    };
                    return Err(r.missing(field));
                }
            };
            Ok(PartKind::Tank {
                tank: OxidizerTank::new(position, length, 0.5 * d),
                liquid_density_kg_m3: rho_l,
                vapour_density_kg_m3: rho_v,
                temperature_k: temperature,
            })
        }
        _ => unreachable!("every shape is converted"),
    }
}

/// The materials of a case: the defaults plus `[vehicle.materials]`.
pub fn materials(extra: &BTreeMap<String, f64>) -> SdpsResult<Materials> {
    let mut m = Materials::new();
    for (name, &density) in extra {
        m.insert(name, density)
            .map_err(|_| SdpsError::invalid(format!("vehicle.materials.{name}"), density, "a density > 0 kg/m^3"))?;
    }
    Ok(m)
}

/// Converts and checks `vehicle.components` (None when the case gives
/// `vehicle.mass` instead), including the propellant's consistency with the
/// motor section.
///
/// A check and a build ask for the parts of the same case several times (the
/// mass, the motor, the rail guides, the vehicle's length); the conversion
/// (the nose's volume integrals, the key names of every check) is done once
/// per case and thread and the result copied: the parts are a function of the
/// case alone (no file is read), so a case equal to the last one converted on
/// this thread gets a copy, bit for bit the same.
pub fn vehicle_parts(case: &Case) -> SdpsResult<Option<VehicleParts>> {
    if case.vehicle.components.is_empty() {
        return Ok(None);
    }
    let kept = LAST_CONVERTED.with(|last| {
        let last = last.borrow();
        last.as_ref().filter(|(c, _)| c == case).map(|(_, parts)| parts.clone())
    });
    if let Some(parts) = kept {
        return parts;
    }
    let parts = convert_parts(case);
    LAST_CONVERTED.with(|last| *last.borrow_mut() = Some((case.clone(), parts.clone())));
    parts
}

thread_local! {
    /// The last case whose components were converted on this thread, and its parts.
    static LAST_CONVERTED: std::cell::RefCell<Option<(Case, SdpsResult<Option<VehicleParts>>)>> =
        const { std::cell::RefCell::new(None) };
}

/// Forgets this thread's last converted case and components ([`super::clear_caches`]).
pub(super) fn forget_last_converted() {
    LAST_CONVERTED.with(|last| *last.borrow_mut() = None);
    LAST_COMPONENTS.with(|last| *last.borrow_mut() = None);
}

/// What the conversion of one component reads besides the component itself:
/// the materials, the reference diameter (a fin's or a lug's default body
/// diameter) and the air at the pad (a tank's default temperature).
#[derive(Clone, PartialEq)]
struct ConversionContext {
    materials: BTreeMap<String, f64>,
    reference_diameter_m: Option<f64>,
    reference_area_m2: Option<f64>,
    atmosphere: crate::case::AtmosphereConfig,
    elevation_m: f64,
}

impl ConversionContext {
    fn of(case: &Case) -> Self {
        ConversionContext {
            materials: case.vehicle.materials.clone(),
            reference_diameter_m: case.vehicle.reference_diameter_m,
            reference_area_m2: case.vehicle.reference_area_m2,
            atmosphere: case.environment.atmosphere.clone(),
            elevation_m: case.launch.elevation_m,
        }
    }
}

type Converted = SdpsResult<(PartKind, Option<MassProperties>)>;
/// The components of a vehicle, each with its conversion, and what they were converted with.
type ConvertedComponents = (ConversionContext, Vec<(ComponentConfig, Converted)>);

thread_local! {
    /// The components of the last vehicle converted on this thread, each with
    /// its conversion, and what they were converted with: a case that changes
    /// one component (a Monte Carlo sample's payload mass) converts that one
    /// alone; the others (a nose's volume integrals) are copied, bit for bit
    /// what a conversion gives, as it reads nothing else.
    static LAST_COMPONENTS: std::cell::RefCell<Option<ConvertedComponents>> = const { std::cell::RefCell::new(None) };
}

fn convert_parts(case: &Case) -> SdpsResult<Option<VehicleParts>> {
    let v = &case.vehicle;
    let materials = materials(&v.materials)?;
    check_pod_sets(case)?;
    let context = ConversionContext::of(case);
    let same_context = LAST_COMPONENTS.with(|last| last.borrow().as_ref().is_some_and(|(c, _)| *c == context));
    let kept = |i: usize, c: &ComponentConfig| -> Option<Converted> {
        if !same_context {
            return None;
        }
        LAST_COMPONENTS.with(|last| {
            let last = last.borrow();
            let (config, converted) = last.as_ref()?.1.get(i)?;
            (config == c).then(|| converted.clone())
        })
    };
    let mut converted_now = Vec::with_capacity(v.components.len());
    let mut names = HashSet::new();
    let mut parts = Vec::with_capacity(v.components.len());
    let mut checked_mass = Vec::with_capacity(v.components.len());
    for (i, c) in v.components.iter().enumerate() {
        if c.name.trim().is_empty() || c.name.contains('.') || !names.insert(c.name.as_str()) {
            return Err(SdpsError::invalid(
                format!("{COMPONENTS_KEY}[{i}].name"),
                format!("{:?}", c.name),
                "a non-empty name without dots, used by no other component",
            ));
        }
        let allowed = c.shape.keys();
        if let Some(extra) = c.given_keys().into_iter().find(|k| !allowed.contains(k)) {
            return Err(SdpsError::Config(format!(
                "{}: not used by shape = \"{}\" (it takes {})",
                component_key(&c.name, extra),
                c.shape.name(),
                allowed.join(", ")
            )));
        }
        for (field, v) in [
            ("position_m", c.position_m),
            ("offset_y_m", c.offset_y_m),
            ("offset_z_m", c.offset_z_m),
        ] {
            bounds::within(&component_key(&c.name, field), v, bounds::MAX_DIMENSION_M, "m")?;
        }
        if c.finish.is_some() && c.roughness_m.is_some() {
            return Err(SdpsError::Config(format!(
                "{}: give finish or roughness_m, not both",
                component_key(&c.name, "roughness_m")
            )));
        }
        if let Some(d) = c.cant_deg {
            crate::error::require_in_range(&component_key(&c.name, "cant_deg"), d, -15.0, 15.0, "deg")?;
        }
        if let Some(cd) = c.cd_override {
            crate::error::require_in_range(&component_key(&c.name, "cd_override"), cd, 0.0, 100.0, "")?;
        }
        if let Some(k) = c.roughness_m {
            if !(k.is_finite() && (0.0..=0.01).contains(&k)) {
                return Err(SdpsError::invalid(
                    component_key(&c.name, "roughness_m"),
                    k,
                    "a roughness height from 0 to 0.01 m",
                ));
            }
        }
        let r = Reader {
            c,
            materials: &materials,
        };
        let conversion = kept(i, c).unwrap_or_else(|| convert(&r, case));
        converted_now.push((c.clone(), conversion.clone()));
        let (kind, mass) = conversion?;
        if let Some(pod) = &c.pod {
            let set = pod_set(case, c, pod)?;
            let PartKind::Fixed(comp) = kind else {
                return Err(SdpsError::invalid(
                    component_key(&c.name, "pod"),
                    format!("{pod:?}"),
                    "no pod for a fuel_grain or oxidizer_tank (the motor's propellant flies in the main body)",
                ));
            };
            let copies = pod_copies(&comp, set);
            checked_mass.extend(copies.iter().map(|copy| (copy.0.clone(), None)));
            parts.extend(copies.into_iter().map(|copy| Part {
                name: copy.0.name.clone(),
                shape: c.shape,
                kind: PartKind::Fixed(copy.0),
                pod: Some(PodCopy {
                    set: pod.clone(),
                    index: copy.1,
                    component: c.name.clone(),
                }),
            }));
            continue;
        }
        let dup = match kind {
            PartKind::Grain { .. } => parts.iter().any(|p: &Part| matches!(p.kind, PartKind::Grain { .. })),
            PartKind::Tank { .. } => parts.iter().any(|p: &Part| matches!(p.kind, PartKind::Tank { .. })),
            PartKind::Fixed(_) => false,
        };
        if dup {
            return Err(SdpsError::invalid(
                component_key(&c.name, "shape"),
                c.shape.name(),
                "one fuel_grain and one oxidizer_tank per vehicle (the motor has one of each)",
            ));
        }
        if let PartKind::Fixed(comp) = &kind {
            checked_mass.push((comp.clone(), mass));
        }
        parts.push(Part {
            name: c.name.clone(),
            shape: c.shape,
            kind,
            pod: None,
        });
    }
    LAST_COMPONENTS.with(|last| *last.borrow_mut() = Some((context, converted_now)));
    let mut out = VehicleParts {
        parts,
        checked_mass,
        oxidizer_mass_kg: 0.0,
        fuel_mass_kg: 0.0,
    };
    propellant(case, &mut out)?;
    Ok(Some(out))
}

/// The deployed canopy of a `parachute` component: a thin hemispherical shell
/// of `canopy_diameter_m` and the component's mass, apex at the component's
/// station. The flight treats the descent under canopy as a point mass (as
/// the paper does), so this inertia matters only to a model that keeps the
/// 6-DOF equations after deployment; the mass budget counts the packed
/// parachute (a solid cylinder).
pub fn deployed_canopy(c: &ComponentConfig) -> SdpsResult<Option<MassProperties>> {
    if c.shape != ComponentShape::Parachute {
        return Ok(None);
    }
    let (Some(d), Some(m)) = (c.canopy_diameter_m, c.mass_kg) else {
        return Ok(None);
    };
    let key = component_key(&c.name, "canopy");
    let shell = HemisphericalShell::new(d, m).mass_properties(&key)?;
    Ok(Some(shell.translated(&Vector3::new(
        -c.position_m,
        c.offset_y_m,
        c.offset_z_m,
    ))))
}
