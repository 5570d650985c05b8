//! A vehicle as an ordered list of named components placed at stations.

use std::collections::HashSet;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::{SdpsError, SdpsResult};

use super::fins::{PlanarFinSet, TubeFinSet};
use super::guides::{LaunchLug, RailButton};
use super::mass::{field, finite, MassModel, MassProperties};
use super::primitives::{Cylinder, FinSet, FlatPlate, Frustum, HemisphericalShell, PointMass, TrapezoidalFin};
use super::revolution::NoseCone;

/// Any primitive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Shape {
    FlatPlate(FlatPlate),
    Cylinder(Cylinder),
    Frustum(Frustum),
    NoseCone(NoseCone),
    Fin(TrapezoidalFin),
    FinSet(FinSet),
    /// Planar fins of any planform, with root fillets.
    PlanarFins(PlanarFinSet),
    TubeFins(TubeFinSet),
    LaunchLug(LaunchLug),
    RailButton(RailButton),
    PointMass(PointMass),
    Canopy(HemisphericalShell),
}

impl MassModel for Shape {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        match self {
            Shape::FlatPlate(s) => s.mass_properties(path),
            Shape::Cylinder(s) => s.mass_properties(path),
            Shape::Frustum(s) => s.mass_properties(path),
            Shape::NoseCone(s) => s.mass_properties(path),
            Shape::Fin(s) => s.mass_properties(path),
            Shape::FinSet(s) => s.mass_properties(path),
            Shape::PlanarFins(s) => s.mass_properties(path),
            Shape::TubeFins(s) => s.mass_properties(path),
            Shape::LaunchLug(s) => s.mass_properties(path),
            Shape::RailButton(s) => s.mass_properties(path),
            Shape::PointMass(s) => s.mass_properties(path),
            Shape::Canopy(s) => s.mass_properties(path),
        }
    }
}

macro_rules! into_shape {
    ($($t:ty => $v:ident),*) => {$(
        impl From<$t> for Shape {
            fn from(s: $t) -> Shape {
                Shape::$v(s)
            }
        }
    )*};
}

into_shape!(FlatPlate => FlatPlate, Cylinder => Cylinder, Frustum => Frustum, NoseCone => NoseCone,
    TrapezoidalFin => Fin, FinSet => FinSet, PointMass => PointMass, HemisphericalShell => Canopy,
    PlanarFinSet => PlanarFins, TubeFinSet => TubeFins, LaunchLug => LaunchLug, RailButton => RailButton);

/// A named primitive placed in the vehicle: its component-frame origin goes to
/// the station `position_m` aft of the nose tip (x = −position_m), shifted
/// sideways by (`offset_y_m`, `offset_z_m`), after a roll of `roll_rad` about
/// the component's own axis (+y toward +z).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Component {
    pub name: String,
    pub position_m: f64,
    #[serde(default)]
    pub offset_y_m: f64,
    #[serde(default)]
    pub offset_z_m: f64,
    #[serde(default)]
    pub roll_rad: f64,
    #[serde(flatten)]
    pub shape: Shape,
}

impl Component {
    pub fn new(name: impl Into<String>, position_m: f64, shape: impl Into<Shape>) -> Self {
        Component {
            name: name.into(),
            position_m,
            offset_y_m: 0.0,
            offset_z_m: 0.0,
            roll_rad: 0.0,
            shape: shape.into(),
        }
    }

    pub fn with_offset(mut self, offset_y_m: f64, offset_z_m: f64) -> Self {
        self.offset_y_m = offset_y_m;
        self.offset_z_m = offset_z_m;
        self
    }

    pub fn with_roll(mut self, roll_rad: f64) -> Self {
        self.roll_rad = roll_rad;
        self
    }

    /// Mass properties in the vehicle frame; `path` is the component's key path.
    pub fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        let x = finite(path, "position_m", self.position_m)?;
        let y = finite(path, "offset_y_m", self.offset_y_m)?;
        let z = finite(path, "offset_z_m", self.offset_z_m)?;
        let roll = finite(path, "roll_rad", self.roll_rad)?;
        let local = self.shape.mass_properties(path)?;
        Ok(local.rolled(roll).translated(&Vector3::new(-x, y, z)))
    }
}

/// One line of a mass budget.
#[derive(Debug, Clone, PartialEq)]
pub struct BudgetLine {
    pub name: String,
    pub mass_kg: f64,
    /// Distance of the component's CG aft of the nose tip, m.
    pub cg_station_m: f64,
    pub props: MassProperties,
}

/// A vehicle's composite mass properties and the per-component budget.
#[derive(Debug, Clone, PartialEq)]
pub struct MassBudget {
    pub total: MassProperties,
    pub lines: Vec<BudgetLine>,
}

/// The key prefix of components in a case file.
pub const COMPONENTS_KEY: &str = "vehicle.components";

/// An ordered list of named components. Errors name `vehicle.components.<name>.<field>`
/// (or another prefix, see [`Vehicle::with_key_prefix`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    pub components: Vec<Component>,
    #[serde(skip, default = "default_prefix")]
    key_prefix: String,
}

fn default_prefix() -> String {
    COMPONENTS_KEY.to_string()
}

impl Default for Vehicle {
    fn default() -> Self {
        Vehicle::new()
    }
}

impl Vehicle {
    pub fn new() -> Self {
        Vehicle {
            components: Vec::new(),
            key_prefix: default_prefix(),
        }
    }

    pub fn from_components(components: Vec<Component>) -> Self {
        Vehicle {
            components,
            key_prefix: default_prefix(),
        }
    }

    /// Uses `prefix.<name>.<field>` in errors (e.g. for a recovered configuration).
    pub fn with_key_prefix(mut self, prefix: impl Into<String>) -> Self {
        self.key_prefix = prefix.into();
        self
    }

    pub fn with(mut self, component: Component) -> Self {
        self.components.push(component);
        self
    }

    pub fn push(&mut self, component: Component) {
        self.components.push(component);
    }

    /// Each component's mass properties in the vehicle frame and the total.
    /// Names must be non-empty and unique (they are key paths).
    pub fn budget(&self) -> SdpsResult<MassBudget> {
        let mut seen = HashSet::new();
        let mut lines = Vec::with_capacity(self.components.len());
        for (i, c) in self.components.iter().enumerate() {
            if c.name.trim().is_empty() || !seen.insert(c.name.as_str()) {
                return Err(SdpsError::invalid(
                    format!("{}[{i}].name", self.key_prefix),
                    format!("{:?}", c.name),
                    "a non-empty name used by no other component",
                ));
            }
            let props = c.mass_properties(&field(&self.key_prefix, &c.name))?;
            lines.push(BudgetLine {
                name: c.name.clone(),
                mass_kg: props.mass_kg,
                cg_station_m: props.cg_station_m(),
                props,
            });
        }
        let total = lines.iter().map(|l| l.props).sum();
        Ok(MassBudget { total, lines })
    }

    /// The composite mass properties.
    pub fn mass_properties(&self) -> SdpsResult<MassProperties> {
        Ok(self.budget()?.total)
    }
}
