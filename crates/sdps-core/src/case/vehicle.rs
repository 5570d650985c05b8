//! The schema of the vehicle as an ordered list of components in the case
//! file (`[[vehicle.components]]`); [`crate::build::parts`] converts them into
//! the placed primitives of [`crate::vehicle`].
//!
//! Users think in diameters and stations: every component gives its fore-end
//! station `position_m` (m aft of the nose tip) and its dimensions as
//! diameters; the conversion turns them into the primitives' radii and checks
//! every value first, so that an error names the key the user wrote, e.g.
//! `vehicle.components.nose.wall_m = 0.2: expected a wall thinner than half of
//! outer_diameter_m (0.1 m)`. The key path `vehicle.components.<name>.<field>`
//! is stable: Monte Carlo and sweeps name components by their `name`.
//!
//! Each solid takes exactly one of `material` (a name from the table of
//! [`crate::vehicle::materials`], extended by `[vehicle.materials]`),
//! `density_kg_m3`, or `mass_kg` (a weighed mass that keeps the shape's
//! distribution). A key that the shape does not use is an error, so that a
//! misplaced value is never silently ignored.
//!
//! Propellant parts: one `fuel_grain` (its mass is the motor's fuel) and one
//! `oxidizer_tank` (the contents only; its walls are a `tube` of their own,
//! and the oxidizer mass is `motor.oxidizer_mass_kg`). Their state during the
//! burn is computed by [`crate::vehicle::VehicleMass`].

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// What a component is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ComponentShape {
    /// Nose cones (length_m, outer_diameter_m = base diameter, wall_m; solid without a wall).
    TangentOgive,
    Conical,
    Elliptical,
    /// Parabolic series; `shape_parameter` = K from 0 to 1 (default 1, a full parabola).
    Parabolic,
    /// Power series r = R (x/L)^n; `shape_parameter` = n from 0 (excluded) to 1.
    PowerSeries,
    VonKarman,
    LvHaack,
    /// Haack series; `shape_parameter` = C from 0 (von Karman, the default) to 1/3 (LV-Haack),
    /// as OpenRocket's "Haack series" nose.
    Haack,
    /// A hollow cylinder: body tube, coupler, motor case, centring ring
    /// (length_m, outer_diameter_m and wall_m or inner_diameter_m).
    Tube,
    /// A solid disc or rod (length_m = thickness, outer_diameter_m).
    Bulkhead,
    /// A frustum: shoulder, transition or boattail (length_m, fore_diameter_m,
    /// aft_diameter_m, wall_m; solid without a wall).
    Transition,
    /// `count` trapezoidal fins evenly spaced in roll, the first at `roll_deg`.
    TrapezoidalFins,
    /// `count` elliptical fins (a half ellipse on the root chord: root_chord_m, span_m).
    EllipticalFins,
    /// `count` free-form fins: the outline `points_m` ([x, y] pairs, x aft of
    /// the root leading edge, y outward from the body), from [0, 0] to the root
    /// trailing edge [c_r, 0] (OpenRocket's free-form fin set).
    FreeformFins,
    /// `count` tube fins along the body (length_m, outer_diameter_m, and wall_m
    /// or inner_diameter_m), touching it (OpenRocket's tube fin set).
    TubeFins,
    /// A launch lug: a tube on the body surface in `radial_direction_deg`
    /// (length_m, outer_diameter_m, and inner_diameter_m or wall_m).
    LaunchLug,
    /// One rail button (OpenRocket's dimensions: outer_diameter_m,
    /// inner_diameter_m, height_m, base_height_m, flange_height_m) on the body
    /// surface in `radial_direction_deg`; `position_m` is the station of its axis.
    RailButton,
    /// A rectangular plate centred on the axis (thickness_m along `normal`, width_m, height_m).
    Plate,
    /// A point mass at the station (mass_kg, optional inertia about itself).
    PointMass,
    /// A packed parachute: a solid cylinder (length_m, outer_diameter_m, mass_kg).
    Parachute,
    /// The hybrid's fuel grain: outer_diameter_m, port_diameter_m, length_m.
    FuelGrain,
    /// The oxidizer inside its tank: inner_diameter_m, length_m.
    OxidizerTank,
}

impl ComponentShape {
    pub fn name(self) -> &'static str {
        match self {
            ComponentShape::TangentOgive => "tangent_ogive",
            ComponentShape::Conical => "conical",
            ComponentShape::Elliptical => "elliptical",
            ComponentShape::Parabolic => "parabolic",
            ComponentShape::PowerSeries => "power_series",
            ComponentShape::VonKarman => "von_karman",
            ComponentShape::LvHaack => "lv_haack",
            ComponentShape::Haack => "haack",
            ComponentShape::Tube => "tube",
            ComponentShape::Bulkhead => "bulkhead",
            ComponentShape::Transition => "transition",
            ComponentShape::TrapezoidalFins => "trapezoidal_fins",
            ComponentShape::EllipticalFins => "elliptical_fins",
            ComponentShape::FreeformFins => "freeform_fins",
            ComponentShape::TubeFins => "tube_fins",
            ComponentShape::LaunchLug => "launch_lug",
            ComponentShape::RailButton => "rail_button",
            ComponentShape::Plate => "plate",
            ComponentShape::PointMass => "point_mass",
            ComponentShape::Parachute => "parachute",
            ComponentShape::FuelGrain => "fuel_grain",
            ComponentShape::OxidizerTank => "oxidizer_tank",
        }
    }

    /// True for the nose shapes.
    pub fn is_nose(self) -> bool {
        matches!(
            self,
            ComponentShape::TangentOgive
                | ComponentShape::Conical
                | ComponentShape::Elliptical
                | ComponentShape::Parabolic
                | ComponentShape::PowerSeries
                | ComponentShape::VonKarman
                | ComponentShape::LvHaack
                | ComponentShape::Haack
        )
    }

    /// True for the planar fin sets (trapezoidal, elliptical, free-form).
    pub fn is_planar_fins(self) -> bool {
        matches!(
            self,
            ComponentShape::TrapezoidalFins | ComponentShape::EllipticalFins | ComponentShape::FreeformFins
        )
    }

    /// True for the components the airflow sees (they take `cd_override`).
    pub fn is_outer(self) -> bool {
        self.is_nose()
            || self.is_planar_fins()
            || matches!(
                self,
                ComponentShape::Tube
                    | ComponentShape::Transition
                    | ComponentShape::TubeFins
                    | ComponentShape::LaunchLug
                    | ComponentShape::RailButton
            )
    }

    /// The optional keys this shape reads (placement keys are always allowed).
    pub(crate) fn keys(self) -> &'static [&'static str] {
        const FILL: [&str; 3] = ["material", "density_kg_m3", "mass_kg"];
        macro_rules! with_fill {
            ($($k:literal),*) => {{
                const K: &[&str] = &[$($k,)* FILL[0], FILL[1], FILL[2]];
                K
            }};
        }
        match self {
            ComponentShape::Parabolic | ComponentShape::PowerSeries | ComponentShape::Haack => {
                with_fill!(
                    "length_m",
                    "outer_diameter_m",
                    "wall_m",
                    "shape_parameter",
                    "finish",
                    "roughness_m",
                    "cd_override"
                )
            }
            s if s.is_nose() => with_fill!(
                "length_m",
                "outer_diameter_m",
                "wall_m",
                "finish",
                "roughness_m",
                "cd_override"
            ),
            ComponentShape::Tube => with_fill!(
                "length_m",
                "outer_diameter_m",
                "wall_m",
                "inner_diameter_m",
                "finish",
                "roughness_m",
                "cd_override"
            ),
            ComponentShape::Bulkhead => with_fill!("length_m", "outer_diameter_m"),
            ComponentShape::Transition => with_fill!(
                "length_m",
                "fore_diameter_m",
                "aft_diameter_m",
                "wall_m",
                "finish",
                "roughness_m",
                "cd_override"
            ),
            ComponentShape::TrapezoidalFins => with_fill!(
                "count",
                "root_chord_m",
                "tip_chord_m",
                "span_m",
                "sweep_m",
                "thickness_m",
                "body_diameter_m",
                "cross_section",
                "cant_deg",
                "fillet_radius_m",
                "finish",
                "roughness_m",
                "cd_override"
            ),
            ComponentShape::EllipticalFins => with_fill!(
                "count",
                "root_chord_m",
                "span_m",
                "thickness_m",
                "body_diameter_m",
                "cross_section",
                "cant_deg",
                "fillet_radius_m",
                "finish",
                "roughness_m",
                "cd_override"
            ),
            ComponentShape::FreeformFins => with_fill!(
                "count",
                "points_m",
                "thickness_m",
                "body_diameter_m",
                "cross_section",
                "cant_deg",
                "fillet_radius_m",
                "finish",
                "roughness_m",
                "cd_override"
            ),
            ComponentShape::TubeFins => with_fill!(
                "count",
                "length_m",
                "outer_diameter_m",
                "wall_m",
                "inner_diameter_m",
                "body_diameter_m",
                "cant_deg",
                "finish",
                "roughness_m",
                "cd_override"
            ),
            ComponentShape::LaunchLug => with_fill!(
                "length_m",
                "outer_diameter_m",
                "wall_m",
                "inner_diameter_m",
                "body_diameter_m",
                "radial_direction_deg",
                "finish",
                "roughness_m",
                "cd_override"
            ),
            ComponentShape::RailButton => with_fill!(
                "outer_diameter_m",
                "inner_diameter_m",
                "height_m",
                "base_height_m",
                "flange_height_m",
                "body_diameter_m",
                "radial_direction_deg",
                "cd_override"
            ),
            ComponentShape::Plate => with_fill!("thickness_m", "width_m", "height_m", "normal"),
            ComponentShape::PointMass => &["mass_kg", "inertia_kg_m2", "products_of_inertia_kg_m2"],
            ComponentShape::Parachute => &["length_m", "outer_diameter_m", "mass_kg", "canopy_diameter_m"],
            ComponentShape::FuelGrain => with_fill!("length_m", "outer_diameter_m", "port_diameter_m"),
            ComponentShape::OxidizerTank => &[
                "length_m",
                "inner_diameter_m",
                "temperature_k",
                "liquid_density_kg_m3",
                "vapour_density_kg_m3",
            ],
            _ => unreachable!("every shape is listed"),
        }
    }
}

/// The axis a plate's thickness lies along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum PlateNormal {
    /// Across the vehicle (a bulkhead-like plate): width along y, height along z.
    #[default]
    X,
    /// Width along x, height along z.
    Y,
    /// Width along x, height along y.
    Z,
}

/// One component of the vehicle. Which keys apply depends on `shape`; a key
/// the shape does not use is an error. Lengths in m, stations aft of the nose tip.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ComponentConfig {
    /// Unique name; errors and Monte Carlo keys say `vehicle.components.<name>.<field>`.
    pub name: String,
    pub shape: ComponentShape,
    /// Station of the component's fore end (fins: the root leading edge), m aft of the nose tip.
    #[serde(default)]
    pub position_m: f64,
    /// The lower stage (`[[stages]]` name) the component belongs to; none: the
    /// upper stage, which flies `[motor]` and `[recovery]` to the end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stage: Option<String>,
    /// The pod set (`[[vehicle.pods]]` name) the component belongs to: it is
    /// flown once in each of the set's pods. Its `position_m` is a station
    /// along the vehicle axis as for any component; its offsets and roll are
    /// in the pod (about the pod's axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pod: Option<String>,
    /// Sideways offset of the component's axis (starboard, down), m.
    #[serde(default)]
    pub offset_y_m: f64,
    #[serde(default)]
    pub offset_z_m: f64,
    /// Roll about the vehicle axis, deg (+y toward +z); for fins, the first fin's angle from +y.
    #[serde(default)]
    pub roll_deg: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_diameter_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter_m: Option<f64>,
    /// Wall thickness normal to the surface, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fore_diameter_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aft_diameter_m: Option<f64>,
    /// Parabolic K, power-series n or Haack C.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape_parameter: Option<f64>,
    /// A material name (see `[vehicle.materials]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// The component's mass (for fins, the whole set), kg; 0 for a shape that
    /// weighs nothing (its mass counted elsewhere) but still shapes the aerodynamics.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Number of fins.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub root_chord_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_chord_m: Option<f64>,
    /// Semi-span from the body surface to the tip, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_m: Option<f64>,
    /// Distance the tip leading edge is aft of the root leading edge, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_m: Option<f64>,
    /// Diameter of the body under fins, a launch lug or a rail button
    /// (default: vehicle.reference_diameter_m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body_diameter_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// Plate: its height; rail button: its total height above the body, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<PlateNormal>,
    /// Point mass: moments about its own centre [Ixx, Iyy, Izz], kg m^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kg_m2: Option<[f64; 3]>,
    /// Point mass: products [Ixy, Ixz, Iyz] (Ixy = integral of x y dm), kg m^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub products_of_inertia_kg_m2: Option<[f64; 3]>,
    /// Parachute: diameter of the deployed canopy (a hemispherical shell), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub canopy_diameter_m: Option<f64>,
    /// Fuel grain: diameter of the (single, central) port at ignition, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub port_diameter_m: Option<f64>,
    /// Oxidizer tank: N2O temperature at ignition, K (default: the air at the pad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_k: Option<f64>,
    /// Oxidizer tank: liquid and vapour densities instead of saturated N2O, kg/m^3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub liquid_density_kg_m3: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vapour_density_kg_m3: Option<f64>,
    /// Outer surfaces (nose, tube, transition, fins): the surface finish, for
    /// the skin friction of the aerodynamics estimate (default: regular paint).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub finish: Option<Finish>,
    /// Outer surfaces: the roughness height instead of a finish, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness_m: Option<f64>,
    /// Fins: the shape of the leading and trailing edges (default: square).
    /// It also sets the fins' volume, as OpenRocket does: square 1.00,
    /// rounded 0.99, airfoil 0.85 of the slab of thickness_m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_section: Option<crate::aero::FinProfile>,
    /// Free-form fins: the outline as [x, y] points, m (x aft of the root
    /// leading edge, y outward from the body surface), from [0, 0] along the
    /// leading edge and the tip to the root trailing edge [c_r, 0]; the root
    /// closes it. Every point between the first and the last has y > 0, and
    /// the outline may not cross itself.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points_m: Option<Vec<[f64; 2]>>,
    /// Fins: cant angle of each fin, deg (-15 to 15). A positive cant gives a
    /// positive roll moment about the vehicle's +x axis (nose forward): the
    /// vehicle rolls clockwise seen from behind.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cant_deg: Option<f64>,
    /// Planar fins: radius of the concave root fillet on each side of each
    /// fin, m (its mass as OpenRocket computes it, of the fins' material; no
    /// wetted area, as in OpenRocket).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fillet_radius_m: Option<f64>,
    /// Outer components: the component's drag coefficient on the vehicle's
    /// reference area, at every Mach number, instead of its estimated
    /// friction, pressure and base drag (OpenRocket's "override drag
    /// coefficient", which is per instance: a fin set's cd_override is
    /// OpenRocket's value times the fin count). Each component overrides
    /// only itself. Its normal force is still estimated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Launch lugs and rail buttons: the radial direction from +y toward +z,
    /// deg (added to roll_deg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radial_direction_deg: Option<f64>,
    /// Rail buttons: height of the standoff between the body and the waist, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_height_m: Option<f64>,
    /// Rail buttons: height of the outer flange, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flange_height_m: Option<f64>,
}

/// A pod set (`[[vehicle.pods]]`, OpenRocket's pod set and, for now, a
/// parallel stage that does not separate): `count` identical pods evenly
/// spaced in roll on a ring of `radial_offset_m` about the vehicle axis, the
/// first at `angle_deg` from +y toward +z. A pod is made of the components
/// that name the set in `pod` (nose, tubes, transitions, fins and inner
/// components), each placed at its station along the vehicle axis as any
/// component, and copied into every pod: pod `i` is the set's components
/// turned by `angle_deg + 360 i / count` about the vehicle axis, with their
/// axis at `radial_offset_m` from it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PodSetConfig {
    /// Unique name; components name it in `pod`, errors say `vehicle.pods.<name>.<field>`.
    pub name: String,
    /// Number of pods (at least 1).
    pub count: u32,
    /// Distance of each pod's axis from the vehicle axis, m.
    pub radial_offset_m: f64,
    /// Roll angle of the first pod from +y toward +z, deg.
    #[serde(default)]
    pub angle_deg: f64,
}

/// Surface finishes and their roughness heights (the values of OpenRocket's
/// `ExternalComponent.Finish`; the roughness enters the skin friction of
/// Niskanen 2009, eq. 3.83).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Finish {
    /// 500 um.
    Rough,
    /// 150 um.
    Unfinished,
    /// 60 um.
    RegularPaint,
    /// 20 um.
    SmoothPaint,
    /// 2 um.
    Polished,
    /// 0 (a hydraulically smooth surface).
    Mirror,
}

impl Finish {
    /// The roughness height, m.
    pub fn roughness_m(self) -> f64 {
        match self {
            Finish::Rough => 500e-6,
            Finish::Unfinished => 150e-6,
            Finish::RegularPaint => 60e-6,
            Finish::SmoothPaint => 20e-6,
            Finish::Polished => 2e-6,
            Finish::Mirror => 0.0,
        }
    }
}

impl ComponentConfig {
    /// The surface roughness the component gives (a finish or a height), m.
    pub fn surface_roughness_m(&self) -> Option<f64> {
        self.roughness_m.or(self.finish.map(Finish::roughness_m))
    }
}

impl ComponentConfig {
    /// The optional keys given, by name.
    pub(crate) fn given_keys(&self) -> Vec<&'static str> {
        let f = |k: &'static str, set: bool| set.then_some(k);
        [
            f("length_m", self.length_m.is_some()),
            f("outer_diameter_m", self.outer_diameter_m.is_some()),
            f("inner_diameter_m", self.inner_diameter_m.is_some()),
            f("wall_m", self.wall_m.is_some()),
            f("fore_diameter_m", self.fore_diameter_m.is_some()),
            f("aft_diameter_m", self.aft_diameter_m.is_some()),
            f("shape_parameter", self.shape_parameter.is_some()),
            f("material", self.material.is_some()),
            f("density_kg_m3", self.density_kg_m3.is_some()),
            f("mass_kg", self.mass_kg.is_some()),
            f("count", self.count.is_some()),
            f("root_chord_m", self.root_chord_m.is_some()),
            f("tip_chord_m", self.tip_chord_m.is_some()),
            f("span_m", self.span_m.is_some()),
            f("sweep_m", self.sweep_m.is_some()),
            f("thickness_m", self.thickness_m.is_some()),
            f("body_diameter_m", self.body_diameter_m.is_some()),
            f("width_m", self.width_m.is_some()),
            f("height_m", self.height_m.is_some()),
            f("normal", self.normal.is_some()),
            f("inertia_kg_m2", self.inertia_kg_m2.is_some()),
            f("products_of_inertia_kg_m2", self.products_of_inertia_kg_m2.is_some()),
            f("canopy_diameter_m", self.canopy_diameter_m.is_some()),
            f("port_diameter_m", self.port_diameter_m.is_some()),
            f("temperature_k", self.temperature_k.is_some()),
            f("liquid_density_kg_m3", self.liquid_density_kg_m3.is_some()),
            f("vapour_density_kg_m3", self.vapour_density_kg_m3.is_some()),
            f("finish", self.finish.is_some()),
            f("roughness_m", self.roughness_m.is_some()),
            f("cross_section", self.cross_section.is_some()),
            f("points_m", self.points_m.is_some()),
            f("cant_deg", self.cant_deg.is_some()),
            f("fillet_radius_m", self.fillet_radius_m.is_some()),
            f("cd_override", self.cd_override.is_some()),
            f("radial_direction_deg", self.radial_direction_deg.is_some()),
            f("base_height_m", self.base_height_m.is_some()),
            f("flange_height_m", self.flange_height_m.is_some()),
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}
