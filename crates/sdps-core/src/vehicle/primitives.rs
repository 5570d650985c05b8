//! Constant-density geometric primitives with closed-form mass properties.
//!
//! Every primitive is described in its *component frame*: body axes (x
//! forward, y starboard, z down) with the origin on the vehicle axis at the
//! component's fore end, the shape lying along −x. [`Component`](super::Component)
//! places it at a station. Each solid takes a [`Fill`]: a density, or a mass
//! that overrides the density-derived one and keeps the shape's distribution.
//!
//! Formulas: box, cylinder, tube, cone and hemispherical shell from standard
//! tables (Meriam & Kraige, *Engineering Mechanics: Dynamics*, appendix B;
//! Beer & Johnston, *Vector Mechanics for Engineers*, inside back cover);
//! frusta by exact integration (see [`AxialIntegrals::frustum`]); the fin by
//! integrating the trapezoid's planform moments in closed form (below).

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{SdpsError, SdpsResult};

use super::mass::{
    field, finite, non_negative, parallel_axis_kg_m2, positive, Fill, InertiaComponents, MassModel, MassProperties,
    VolumeProperties,
};
use super::planform::{trapezoid_moments, TrapezoidMoments};
use super::revolution::AxialIntegrals;

/// Volume, first moment and second-moment tensor about the component origin
/// of a plate of thickness t on a planform (moments in the fin's plane: s aft
/// of the root leading edge, h outward from the root) whose root lies at
/// radius r_b along +y. With X = −s, Y = r_b + h, Z in [−t/2, t/2]:
/// ∫X² = t∫s², ∫Y² = t∫(r_b + h)², ∫Z² = A t³/12, ∫XY = −t∫s(r_b + h);
/// ∫XZ = ∫YZ = 0.
pub(crate) fn plate_origin_moments(p: &TrapezoidMoments, t: f64, rb: f64) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let v = t * p.area;
    let first = Vector3::new(-t * p.x, t * (rb * p.area + p.y), 0.0);
    let xx = t * p.xx;
    let yy = t * (rb * rb * p.area + 2.0 * rb * p.y + p.yy);
    let zz = p.area * t.powi(3) / 12.0;
    let xy = -t * (rb * p.x + p.xy);
    let about_origin = Matrix3::new(yy + zz, -xy, 0.0, -xy, xx + zz, 0.0, 0.0, 0.0, xx + yy);
    (v, first, about_origin)
}

/// A body axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
    Z,
}

/// A rectangular plate (a box) with its thickness along `normal`, centred on
/// the vehicle axis, fore face at the origin. The in-plane sides go along the
/// other two axes in x, y, z order: normal X -> width along y, height along z;
/// normal Y -> width along x, height along z; normal Z -> width along x,
/// height along y. I = m (b² + c²)/12 about each axis, b and c the other sides.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlatPlate {
    pub thickness_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    pub normal: Axis,
    pub fill: Fill,
}

impl FlatPlate {
    pub fn new(thickness_m: f64, width_m: f64, height_m: f64, normal: Axis, fill: Fill) -> Self {
        FlatPlate {
            thickness_m,
            width_m,
            height_m,
            normal,
            fill,
        }
    }

    /// Side lengths along x, y, z.
    pub fn sides_m(&self) -> Vector3<f64> {
        let (t, w, h) = (self.thickness_m, self.width_m, self.height_m);
        match self.normal {
            Axis::X => Vector3::new(t, w, h),
            Axis::Y => Vector3::new(w, t, h),
            Axis::Z => Vector3::new(w, h, t),
        }
    }

    pub fn volume_properties(&self, path: &str) -> SdpsResult<VolumeProperties> {
        positive(path, "thickness_m", self.thickness_m)?;
        positive(path, "width_m", self.width_m)?;
        positive(path, "height_m", self.height_m)?;
        let s = self.sides_m();
        let v = s.x * s.y * s.z;
        let sq = s.component_mul(&s);
        Ok(VolumeProperties {
            volume_m3: v,
            centroid_m: Vector3::new(-0.5 * s.x, 0.0, 0.0),
            second_moment_m5: Matrix3::from_diagonal(&Vector3::new(sq.y + sq.z, sq.x + sq.z, sq.x + sq.y)) * (v / 12.0),
        })
    }
}

/// A solid or hollow circular cylinder on the axis: tube (body tube, motor
/// case), annulus / ring (centring ring: a short tube), bulkhead (solid disc)
/// or solid rod. Ixx = m (R² + r²)/2, Iyy = Izz = m (3 (R² + r²) + L²)/12.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cylinder {
    pub length_m: f64,
    pub outer_radius_m: f64,
    #[serde(default)]
    pub inner_radius_m: f64,
    pub fill: Fill,
}

impl Cylinder {
    pub fn solid(length_m: f64, radius_m: f64, fill: Fill) -> Self {
        Cylinder {
            length_m,
            outer_radius_m: radius_m,
            inner_radius_m: 0.0,
            fill,
        }
    }

    pub fn tube(length_m: f64, outer_radius_m: f64, inner_radius_m: f64, fill: Fill) -> Self {
        Cylinder {
            length_m,
            outer_radius_m,
            inner_radius_m,
            fill,
        }
    }

    /// A ring of axial thickness `thickness_m`.
    pub fn annulus(thickness_m: f64, outer_radius_m: f64, inner_radius_m: f64, fill: Fill) -> Self {
        Cylinder::tube(thickness_m, outer_radius_m, inner_radius_m, fill)
    }

    /// A solid disc of axial thickness `thickness_m`.
    pub fn bulkhead(thickness_m: f64, radius_m: f64, fill: Fill) -> Self {
        Cylinder::solid(thickness_m, radius_m, fill)
    }

    pub fn volume_properties(&self, path: &str) -> SdpsResult<VolumeProperties> {
        let l = positive(path, "length_m", self.length_m)?;
        let big_r = positive(path, "outer_radius_m", self.outer_radius_m)?;
        let r = non_negative(path, "inner_radius_m", self.inner_radius_m)?;
        if r >= big_r {
            return Err(SdpsError::invalid(
                field(path, "inner_radius_m"),
                r,
                format!("a radius < outer_radius_m ({big_r})"),
            ));
        }
        let (r2, big_r2) = (r * r, big_r * big_r);
        let v = PI * (big_r2 - r2) * l;
        let jxx = v * (big_r2 + r2) / 2.0;
        let jyy = v * (3.0 * (big_r2 + r2) + l * l) / 12.0;
        Ok(VolumeProperties {
            volume_m3: v,
            centroid_m: Vector3::new(-0.5 * l, 0.0, 0.0),
            second_moment_m5: Matrix3::from_diagonal(&Vector3::new(jxx, jyy, jyy)),
        })
    }
}

/// A packed parachute: a solid cylinder of the given length, diameter and mass.
pub fn packed_parachute(length_m: f64, diameter_m: f64, mass_kg: f64) -> Cylinder {
    Cylinder::solid(length_m, 0.5 * diameter_m, Fill::mass(mass_kg))
}

/// A frustum (or cone) on the axis, radius `fore_radius_m` at the origin and
/// `aft_radius_m` at x = −`length_m`: a cone with either radius 0, a
/// transition or a boattail. Solid, or a shell of wall `wall_m` measured normal
/// to the surface: the exact difference between the outer frustum and the
/// inner one whose radius is smaller by t √(1 + (dr/dx)²) (clipped at the axis,
/// where the shell is solid). The ends are open.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frustum {
    pub length_m: f64,
    pub fore_radius_m: f64,
    pub aft_radius_m: f64,
    #[serde(default)]
    pub wall_m: Option<f64>,
    pub fill: Fill,
}

impl Frustum {
    pub fn solid(length_m: f64, fore_radius_m: f64, aft_radius_m: f64, fill: Fill) -> Self {
        Frustum {
            length_m,
            fore_radius_m,
            aft_radius_m,
            wall_m: None,
            fill,
        }
    }

    pub fn shell(length_m: f64, fore_radius_m: f64, aft_radius_m: f64, wall_m: f64, fill: Fill) -> Self {
        Frustum {
            length_m,
            fore_radius_m,
            aft_radius_m,
            wall_m: Some(wall_m),
            fill,
        }
    }

    pub fn volume_properties(&self, path: &str) -> SdpsResult<VolumeProperties> {
        let l = positive(path, "length_m", self.length_m)?;
        let r0 = non_negative(path, "fore_radius_m", self.fore_radius_m)?;
        let r1 = non_negative(path, "aft_radius_m", self.aft_radius_m)?;
        if r0 == 0.0 && r1 == 0.0 {
            return Err(SdpsError::invalid(
                field(path, "aft_radius_m"),
                r1,
                "a finite number > 0",
            ));
        }
        let outer = AxialIntegrals::frustum(0.0, l, r0, r1);
        let Some(t) = self.wall_m else {
            return Ok(outer.volume_properties());
        };
        let t = positive(path, "wall_m", t)?;
        let k = (r1 - r0) / l;
        let tr = t * (1.0 + k * k).sqrt();
        let (g0, g1) = (r0 - tr, r1 - tr);
        // The inner radius g(x) = g0 + (g1 - g0) x/L is linear: keep the part > 0.
        let inner = if g0 >= 0.0 && g1 >= 0.0 {
            AxialIntegrals::frustum(0.0, l, g0, g1)
        } else if g0 <= 0.0 && g1 <= 0.0 {
            AxialIntegrals::default()
        } else {
            let xc = l * g0 / (g0 - g1);
            if g0 > 0.0 {
                AxialIntegrals::frustum(0.0, xc, g0, 0.0)
            } else {
                AxialIntegrals::frustum(xc, l, 0.0, g1)
            }
        };
        Ok(outer.minus(&inner).volume_properties())
    }
}

/// One trapezoidal fin: a quadrilateral prism of thickness `thickness_m`.
/// In the component frame the root chord lies along the body surface at
/// radius `body_radius_m`, the root leading edge at the origin station; the fin
/// extends along +y (starboard) from y = body_radius_m to body_radius_m +
/// span_m and its thickness is centred on z = 0. The tip leading edge is
/// `sweep_m` aft of the root leading edge (negative for a forward-swept tip).
/// The thin slab between a round body and the flat root is ignored.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrapezoidalFin {
    pub root_chord_m: f64,
    pub tip_chord_m: f64,
    /// Semi-span from the body surface to the tip, m.
    pub span_m: f64,
    pub sweep_m: f64,
    pub thickness_m: f64,
    #[serde(default)]
    pub body_radius_m: f64,
    pub fill: Fill,
}

impl TrapezoidalFin {
    pub fn new(
        root_chord_m: f64,
        tip_chord_m: f64,
        span_m: f64,
        sweep_m: f64,
        thickness_m: f64,
        body_radius_m: f64,
        fill: Fill,
    ) -> Self {
        TrapezoidalFin {
            root_chord_m,
            tip_chord_m,
            span_m,
            sweep_m,
            thickness_m,
            body_radius_m,
            fill,
        }
    }

    /// With the sweep given as the leading-edge angle (from the radial direction).
    pub fn with_sweep_angle(
        root_chord_m: f64,
        tip_chord_m: f64,
        span_m: f64,
        sweep_angle_rad: f64,
        thickness_m: f64,
        body_radius_m: f64,
        fill: Fill,
    ) -> Self {
        TrapezoidalFin {
            root_chord_m,
            tip_chord_m,
            span_m,
            sweep_m: span_m * sweep_angle_rad.tan(),
            thickness_m,
            body_radius_m,
            fill,
        }
    }

    pub fn validate(&self, path: &str) -> SdpsResult<()> {
        positive(path, "root_chord_m", self.root_chord_m)?;
        non_negative(path, "tip_chord_m", self.tip_chord_m)?;
        positive(path, "span_m", self.span_m)?;
        finite(path, "sweep_m", self.sweep_m)?;
        positive(path, "thickness_m", self.thickness_m)?;
        non_negative(path, "body_radius_m", self.body_radius_m)?;
        Ok(())
    }

    /// The plate of the trapezoid's planform (see [`plate_origin_moments`] and
    /// the trapezoid's moments in [`super::planform`]).
    pub fn volume_properties(&self, path: &str) -> SdpsResult<VolumeProperties> {
        self.validate(path)?;
        let m = trapezoid_moments(self.root_chord_m, self.tip_chord_m, self.span_m, self.sweep_m);
        let (v, first, about_origin) = plate_origin_moments(&m, self.thickness_m, self.body_radius_m);
        Ok(VolumeProperties::from_origin_moments(v, first, about_origin))
    }
}

/// `count` identical fins evenly spaced in roll, the first at
/// `roll_offset_rad` from +y toward +z (positive roll about +x). An explicit
/// mass in `fin.fill` is the mass of one fin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinSet {
    pub fin: TrapezoidalFin,
    pub count: u32,
    #[serde(default)]
    pub roll_offset_rad: f64,
}

impl FinSet {
    pub fn new(fin: TrapezoidalFin, count: u32, roll_offset_rad: f64) -> Self {
        FinSet {
            fin,
            count,
            roll_offset_rad,
        }
    }
}

impl MassModel for FinSet {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        if self.count == 0 {
            return Err(SdpsError::invalid(field(path, "count"), self.count, "at least 1 fin"));
        }
        finite(path, "roll_offset_rad", self.roll_offset_rad)?;
        let one = self.fin.mass_properties(path)?;
        let n = self.count as f64;
        Ok((0..self.count)
            .map(|k| one.rolled(self.roll_offset_rad + 2.0 * PI * k as f64 / n))
            .sum())
    }
}

/// A point mass at the component origin, optionally with its own inertia
/// about its centre (products as ∫xy dm, body axes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMass {
    pub mass_kg: f64,
    #[serde(default)]
    pub inertia_kg_m2: Option<InertiaComponents>,
}

impl PointMass {
    pub fn new(mass_kg: f64) -> Self {
        PointMass {
            mass_kg,
            inertia_kg_m2: None,
        }
    }

    pub fn with_inertia(mass_kg: f64, inertia_kg_m2: InertiaComponents) -> Self {
        PointMass {
            mass_kg,
            inertia_kg_m2: Some(inertia_kg_m2),
        }
    }
}

impl MassModel for PointMass {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        let m = positive(path, "mass_kg", self.mass_kg)?;
        let inertia = match &self.inertia_kg_m2 {
            Some(i) => {
                i.validate(&field(path, "inertia_kg_m2"))?;
                i.tensor()
            }
            None => Matrix3::zeros(),
        };
        Ok(MassProperties::new(m, Vector3::zeros(), inertia))
    }
}

/// A parachute canopy as a thin hemispherical shell of the given diameter and
/// mass: pole (apex) at the component origin, the open rim a radius R aft.
/// CG at R/2 from the rim plane (toward the apex), I = ⅔ m R² about the axis
/// and about any rim diameter, so the transverse moment about the CG is
/// ⅔ m R² − m (R/2)² = 5/12 m R².
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HemisphericalShell {
    pub diameter_m: f64,
    pub mass_kg: f64,
}

impl HemisphericalShell {
    pub fn new(diameter_m: f64, mass_kg: f64) -> Self {
        HemisphericalShell { diameter_m, mass_kg }
    }
}

impl MassModel for HemisphericalShell {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
        let r = 0.5 * positive(path, "diameter_m", self.diameter_m)?;
        let m = positive(path, "mass_kg", self.mass_kg)?;
        let centre = Vector3::new(-r, 0.0, 0.0);
        let about_centre = Matrix3::identity() * (2.0 / 3.0 * m * r * r);
        let cg = Vector3::new(-0.5 * r, 0.0, 0.0);
        let inertia = about_centre - parallel_axis_kg_m2(m, &(cg - centre));
        Ok(MassProperties::new(m, cg, inertia))
    }
}

macro_rules! solid_mass_model {
    ($($t:ty),*) => {$(
        impl MassModel for $t {
            fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties> {
                self.volume_properties(path)?.with_fill(path, &self.fill)
            }
        }
    )*};
}

solid_mass_model!(FlatPlate, Cylinder, Frustum, TrapezoidalFin);
