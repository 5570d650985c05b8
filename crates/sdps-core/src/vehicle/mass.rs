//! Mass properties of rigid parts, their composition and their time rates.
//!
//! Frames and signs (see the [`vehicle`](super) module docs): body axes, origin
//! at the nose tip, x forward, y starboard, z down. The inertia tensor is the
//! full symmetric matrix
//!
//! ```text
//!     [  Ixx  -Ixy  -Ixz ]        Ixx = ∫ (y² + z²) dm, ...
//! I = [ -Ixy   Iyy  -Iyz ]        Ixy = ∫ x y dm,  Ixz = ∫ x z dm,  Iyz = ∫ y z dm
//!     [ -Ixz  -Iyz   Izz ]
//! ```
//!
//! so the paper's moments A, B, C are the diagonal and its products of inertia
//! D = ∫yz dm, E = ∫xz dm, F = ∫xy dm appear as −D, −E, −F off the diagonal.
//! Moving the reference point by d uses the full-tensor parallel-axis
//! (Huygens–Steiner) theorem I_O = I_cg + m (|d|² E − d dᵀ), and a rotation R
//! maps I to R I Rᵀ (Goldstein, Poole & Safko, *Classical Mechanics*, 3rd ed.,
//! §5.3; Meriam & Kraige, *Engineering Mechanics: Dynamics*, appendix B).

use std::iter::Sum;
use std::ops::Add;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{require_finite, require_non_negative, require_positive, SdpsError, SdpsResult};

/// `path.name`, or `name` alone when the path is empty.
pub(crate) fn field(path: &str, name: &str) -> String {
    if path.is_empty() {
        name.to_string()
    } else {
        format!("{path}.{name}")
    }
}

/// [`require_positive`] on `path.name`; the key string is built only on failure.
pub(crate) fn positive(path: &str, name: &str, value: f64) -> SdpsResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        require_positive(&field(path, name), value)
    }
}

/// [`require_non_negative`] on `path.name`; the key string is built only on failure.
pub(crate) fn non_negative(path: &str, name: &str, value: f64) -> SdpsResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        require_non_negative(&field(path, name), value)
    }
}

/// [`require_finite`] on `path.name`; the key string is built only on failure.
pub(crate) fn finite(path: &str, name: &str, value: f64) -> SdpsResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        require_finite(&field(path, name), value)
    }
}

/// The parallel-axis term m (|d|² E − d dᵀ): add it to the tensor about the
/// centre of mass to get the tensor about a point at −d from the CG (d = cg − point).
pub fn parallel_axis_kg_m2(mass_kg: f64, offset_m: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * offset_m.norm_squared() - offset_m * offset_m.transpose()) * mass_kg
}

/// Time derivative of [`parallel_axis_kg_m2`] for a changing mass and offset:
/// ṁ S(d) + m (2 (d·ḋ) E − ḋ dᵀ − d ḋᵀ).
pub fn parallel_axis_rate_kg_m2_s(
    mass_kg: f64,
    mass_rate_kg_s: f64,
    offset_m: &Vector3<f64>,
    offset_rate_m_s: &Vector3<f64>,
) -> Matrix3<f64> {
    let d = offset_m;
    let dd = offset_rate_m_s;
    parallel_axis_kg_m2(mass_rate_kg_s, d)
        + (Matrix3::identity() * (2.0 * d.dot(dd)) - dd * d.transpose() - d * dd.transpose()) * mass_kg
}

/// Rotation by `roll_rad` about the body x axis (right-handed: +y turns toward +z).
pub fn roll_matrix(roll_rad: f64) -> Matrix3<f64> {
    let (s, c) = roll_rad.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Moments and products of inertia as six numbers, products as integrals
/// (`ixy_kg_m2` = ∫ x y dm). In the paper's notation A = `ixx`, B = `iyy`,
/// C = `izz`, D = `iyz`, E = `ixz`, F = `ixy`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaComponents {
    pub ixx_kg_m2: f64,
    pub iyy_kg_m2: f64,
    pub izz_kg_m2: f64,
    #[serde(default)]
    pub ixy_kg_m2: f64,
    #[serde(default)]
    pub ixz_kg_m2: f64,
    #[serde(default)]
    pub iyz_kg_m2: f64,
}

impl InertiaComponents {
    /// Principal-axis moments (no products).
    pub fn principal(ixx_kg_m2: f64, iyy_kg_m2: f64, izz_kg_m2: f64) -> Self {
        InertiaComponents {
            ixx_kg_m2,
            iyy_kg_m2,
            izz_kg_m2,
            ..Default::default()
        }
    }

    /// The tensor [[Ixx, −Ixy, −Ixz], [−Ixy, Iyy, −Iyz], [−Ixz, −Iyz, Izz]].
    pub fn tensor(&self) -> Matrix3<f64> {
        let (xy, xz, yz) = (self.ixy_kg_m2, self.ixz_kg_m2, self.iyz_kg_m2);
        Matrix3::new(
            self.ixx_kg_m2,
            -xy,
            -xz,
            -xy,
            self.iyy_kg_m2,
            -yz,
            -xz,
            -yz,
            self.izz_kg_m2,
        )
    }

    /// Reads a tensor back (symmetrising it).
    pub fn from_tensor(t: &Matrix3<f64>) -> Self {
        InertiaComponents {
            ixx_kg_m2: t[(0, 0)],
            iyy_kg_m2: t[(1, 1)],
            izz_kg_m2: t[(2, 2)],
            ixy_kg_m2: -0.5 * (t[(0, 1)] + t[(1, 0)]),
            ixz_kg_m2: -0.5 * (t[(0, 2)] + t[(2, 0)]),
            iyz_kg_m2: -0.5 * (t[(1, 2)] + t[(2, 1)]),
        }
    }

    /// Checks that the six numbers describe a physical body: finite, and the
    /// principal moments non-negative and obeying the triangle inequality
    /// (each at most the sum of the other two).
    pub fn validate(&self, field_name: &str) -> SdpsResult<()> {
        let t = self.tensor();
        let scale = t.abs().max();
        if !t.iter().all(|v| v.is_finite()) {
            return Err(SdpsError::invalid(
                field_name,
                format!("{self:?}"),
                "finite moments and products",
            ));
        }
        let e = t.symmetric_eigen().eigenvalues;
        let tol = 1e-9 * scale;
        let ok = e.iter().all(|&l| l >= -tol)
            && e[0] <= e[1] + e[2] + tol
            && e[1] <= e[0] + e[2] + tol
            && e[2] <= e[0] + e[1] + tol;
        if ok {
            Ok(())
        } else {
            Err(SdpsError::invalid(
                field_name,
                format!("{self:?}"),
                "a physical inertia (principal moments >= 0, each at most the sum of the other two)",
            ))
        }
    }
}

/// Mass, centre of mass and inertia tensor about the centre of mass, in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    pub mass_kg: f64,
    /// Centre of mass in body axes from the nose tip, m (x < 0 aft of the tip).
    pub cg_m: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body axes, kg m².
    pub inertia_cg_kg_m2: Matrix3<f64>,
}

impl Default for MassProperties {
    fn default() -> Self {
        MassProperties::ZERO
    }
}

impl MassProperties {
    /// Nothing: the neutral element of composition.
    pub const ZERO: MassProperties = MassProperties {
        mass_kg: 0.0,
        cg_m: Vector3::new(0.0, 0.0, 0.0),
        inertia_cg_kg_m2: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    pub fn new(mass_kg: f64, cg_m: Vector3<f64>, inertia_cg_kg_m2: Matrix3<f64>) -> Self {
        MassProperties {
            mass_kg,
            cg_m,
            inertia_cg_kg_m2,
        }
    }

    /// A point mass (no inertia about its own centre).
    pub fn point(mass_kg: f64, at_m: Vector3<f64>) -> Self {
        MassProperties::new(mass_kg, at_m, Matrix3::zeros())
    }

    /// Centre of mass as a station: distance aft of the nose tip, m (= −x).
    pub fn cg_station_m(&self) -> f64 {
        -self.cg_m.x
    }

    /// The inertia tensor about `point_m` (body axes), by the parallel-axis theorem.
    pub fn inertia_about(&self, point_m: &Vector3<f64>) -> Matrix3<f64> {
        self.inertia_cg_kg_m2 + parallel_axis_kg_m2(self.mass_kg, &(self.cg_m - point_m))
    }

    /// The tensor about the CG as six numbers (the paper's A..F).
    pub fn components(&self) -> InertiaComponents {
        InertiaComponents::from_tensor(&self.inertia_cg_kg_m2)
    }

    /// The same body moved by `offset_m`.
    pub fn translated(&self, offset_m: &Vector3<f64>) -> Self {
        MassProperties::new(self.mass_kg, self.cg_m + offset_m, self.inertia_cg_kg_m2)
    }

    /// The same body turned by the rotation matrix `rotation` about the frame origin.
    pub fn rotated(&self, rotation: &Matrix3<f64>) -> Self {
        MassProperties::new(
            self.mass_kg,
            rotation * self.cg_m,
            rotation * self.inertia_cg_kg_m2 * rotation.transpose(),
        )
    }

    /// The same body rolled by `roll_rad` about the body x axis (+y toward +z).
    pub fn rolled(&self, roll_rad: f64) -> Self {
        self.rotated(&roll_matrix(roll_rad))
    }

    /// Sum of parts (parallel-axis theorem about the combined CG).
    pub fn combine<'a>(parts: impl IntoIterator<Item = &'a MassProperties>) -> Self {
        parts.into_iter().fold(MassProperties::ZERO, |acc, p| acc + *p)
    }
}

impl Add for MassProperties {
    type Output = MassProperties;

    /// Two rigidly joined bodies. Zero total mass keeps the second body's CG.
    fn add(self, other: MassProperties) -> MassProperties {
        let m = self.mass_kg + other.mass_kg;
        let cg = if m > 0.0 {
            (self.cg_m * self.mass_kg + other.cg_m * other.mass_kg) / m
        } else {
            other.cg_m
        };
        let inertia = self.inertia_cg_kg_m2
            + other.inertia_cg_kg_m2
            + parallel_axis_kg_m2(self.mass_kg, &(self.cg_m - cg))
            + parallel_axis_kg_m2(other.mass_kg, &(other.cg_m - cg));
        MassProperties::new(m, cg, inertia)
    }
}

impl Sum for MassProperties {
    fn sum<I: Iterator<Item = MassProperties>>(iter: I) -> Self {
        iter.fold(MassProperties::ZERO, |a, b| a + b)
    }
}

/// Mass properties with their time derivatives, for parts that change during
/// the burn. `inertia_rate_kg_m2_s` is d/dt of `props.inertia_cg_kg_m2`, the
/// tensor about the (moving) centre of mass, in body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MassState {
    pub props: MassProperties,
    pub mass_rate_kg_s: f64,
    pub cg_rate_m_s: Vector3<f64>,
    pub inertia_rate_kg_m2_s: Matrix3<f64>,
}

impl MassState {
    /// A part that does not change.
    pub fn constant(props: MassProperties) -> Self {
        MassState {
            props,
            mass_rate_kg_s: 0.0,
            cg_rate_m_s: Vector3::zeros(),
            inertia_rate_kg_m2_s: Matrix3::zeros(),
        }
    }

    /// d/dt of the tensor about a point fixed in the body:
    /// İ_cg + d/dt[m (|d|² E − d dᵀ)] with d = cg − point.
    pub fn inertia_rate_about(&self, point_m: &Vector3<f64>) -> Matrix3<f64> {
        self.inertia_rate_kg_m2_s
            + parallel_axis_rate_kg_m2_s(
                self.props.mass_kg,
                self.mass_rate_kg_s,
                &(self.props.cg_m - point_m),
                &self.cg_rate_m_s,
            )
    }

    /// Sum of parts.
    pub fn combine<'a>(parts: impl IntoIterator<Item = &'a MassState>) -> Self {
        parts
            .into_iter()
            .fold(MassState::constant(MassProperties::ZERO), |acc, p| acc + *p)
    }
}

impl Add for MassState {
    type Output = MassState;

    /// Two parts: the sum of [`MassProperties`] and its exact time derivative
    /// (product rule on m, c = Σmᵢcᵢ/m and the parallel-axis terms).
    fn add(self, other: MassState) -> MassState {
        if self.is_axial() && other.is_axial() {
            return self.add_axial(&other);
        }
        let (a, b) = (&self.props, &other.props);
        let props = *a + *b;
        let m = props.mass_kg;
        let mdot = self.mass_rate_kg_s + other.mass_rate_kg_s;
        let cg_rate = if m > 0.0 {
            (a.cg_m * self.mass_rate_kg_s + self.cg_rate_m_s * a.mass_kg + b.cg_m * other.mass_rate_kg_s
                - props.cg_m * mdot
                + other.cg_rate_m_s * b.mass_kg)
                / m
        } else {
            other.cg_rate_m_s
        };
        let mut rate = self.inertia_rate_kg_m2_s + other.inertia_rate_kg_m2_s;
        for (part, s) in [(a, &self), (b, &other)] {
            rate += parallel_axis_rate_kg_m2_s(
                part.mass_kg,
                s.mass_rate_kg_s,
                &(part.cg_m - props.cg_m),
                &(s.cg_rate_m_s - cg_rate),
            );
        }
        MassState {
            props,
            mass_rate_kg_s: mdot,
            cg_rate_m_s: cg_rate,
            inertia_rate_kg_m2_s: rate,
        }
    }
}

impl MassState {
    /// CG on the body axis, a diagonal tensor, and rates that keep them so
    /// (a grain, a tank's contents, an axisymmetric vehicle).
    fn is_axial(&self) -> bool {
        let (c, i, cr, ir) = (
            &self.props.cg_m,
            &self.props.inertia_cg_kg_m2,
            &self.cg_rate_m_s,
            &self.inertia_rate_kg_m2_s,
        );
        let off_diagonal_zero = |m: &Matrix3<f64>| {
            m[(0, 1)] == 0.0
                && m[(0, 2)] == 0.0
                && m[(1, 2)] == 0.0
                && m[(1, 0)] == 0.0
                && m[(2, 0)] == 0.0
                && m[(2, 1)] == 0.0
        };
        c.y == 0.0 && c.z == 0.0 && cr.y == 0.0 && cr.z == 0.0 && off_diagonal_zero(i) && off_diagonal_zero(ir)
    }

    /// [`MassState`]'s sum for two axial parts: the same operations as the
    /// general sum (in the same order, so the same values to the bit) on the
    /// only entries that are not zero there. With offsets d = (d, 0, 0) the
    /// parallel-axis term m (|d|² E − d dᵀ) is m d² on the transverse axes and
    /// 0 on the axial one; its rate ṁ d² + 2 m d ḋ likewise. The mass model sums
    /// such parts on every evaluation of the burn.
    fn add_axial(&self, other: &MassState) -> MassState {
        let (a, b) = (&self.props, &other.props);
        let m = a.mass_kg + b.mass_kg;
        let (xa, xb) = (a.cg_m.x, b.cg_m.x);
        let x = if m > 0.0 {
            (xa * a.mass_kg + xb * b.mass_kg) / m
        } else {
            xb
        };
        let (da, db) = (xa - x, xb - x);
        let (ia, ib) = (&a.inertia_cg_kg_m2, &b.inertia_cg_kg_m2);
        let transverse = |k: usize| ia[(k, k)] + ib[(k, k)] + da * da * a.mass_kg + db * db * b.mass_kg;
        let inertia = Matrix3::from_diagonal(&Vector3::new(ia[(0, 0)] + ib[(0, 0)], transverse(1), transverse(2)));
        let (ma_dot, mb_dot) = (self.mass_rate_kg_s, other.mass_rate_kg_s);
        let mdot = ma_dot + mb_dot;
        let (ra, rb) = (self.cg_rate_m_s.x, other.cg_rate_m_s.x);
        let x_rate = if m > 0.0 {
            (xa * ma_dot + ra * a.mass_kg + xb * mb_dot - x * mdot + rb * b.mass_kg) / m
        } else {
            rb
        };
        let (dra, drb) = (ra - x_rate, rb - x_rate);
        let (ja, jb) = (&self.inertia_rate_kg_m2_s, &other.inertia_rate_kg_m2_s);
        let term = |mass: f64, rate: f64, d: f64, dd: f64| d * d * rate + 2.0 * (d * dd) * mass;
        let transverse_rate =
            |k: usize| ja[(k, k)] + jb[(k, k)] + term(a.mass_kg, ma_dot, da, dra) + term(b.mass_kg, mb_dot, db, drb);
        let rate = Matrix3::from_diagonal(&Vector3::new(
            ja[(0, 0)] + jb[(0, 0)],
            transverse_rate(1),
            transverse_rate(2),
        ));
        MassState {
            props: MassProperties::new(m, Vector3::new(x, 0.0, 0.0), inertia),
            mass_rate_kg_s: mdot,
            cg_rate_m_s: Vector3::new(x_rate, 0.0, 0.0),
            inertia_rate_kg_m2_s: rate,
        }
    }
}

impl Sum for MassState {
    fn sum<I: Iterator<Item = MassState>>(iter: I) -> Self {
        iter.fold(MassState::constant(MassProperties::ZERO), |a, b| a + b)
    }
}

/// How a shape gets its mass: a uniform density, or a measured mass that
/// overrides the density-derived one while keeping the shape's distribution
/// (the density becomes mass / volume). A material name is turned into a
/// density by [`Materials::fill`](super::Materials::fill).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum Fill {
    Density { density_kg_m3: f64 },
    Mass { mass_kg: f64 },
}

impl Fill {
    pub fn density(density_kg_m3: f64) -> Self {
        Fill::Density { density_kg_m3 }
    }

    pub fn mass(mass_kg: f64) -> Self {
        Fill::Mass { mass_kg }
    }
}

/// Volume, centroid and the second moments of a shape per unit density (the
/// inertia tensor a body of density 1 kg/m³ would have about its centroid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VolumeProperties {
    pub volume_m3: f64,
    pub centroid_m: Vector3<f64>,
    /// ∫ (|r|² E − r rᵀ) dV about the centroid, m⁵.
    pub second_moment_m5: Matrix3<f64>,
}

impl VolumeProperties {
    /// Builds from integrals about the frame origin: volume, ∫ r dV and
    /// ∫ (|r|² E − r rᵀ) dV.
    pub(crate) fn from_origin_moments(volume_m3: f64, first_m4: Vector3<f64>, second_origin_m5: Matrix3<f64>) -> Self {
        let c = first_m4 / volume_m3;
        VolumeProperties {
            volume_m3,
            centroid_m: c,
            second_moment_m5: second_origin_m5 - parallel_axis_kg_m2(volume_m3, &c),
        }
    }

    /// Mass properties for a fill; errors name `path.density_kg_m3` or `path.mass_kg`.
    pub fn with_fill(&self, path: &str, fill: &Fill) -> SdpsResult<MassProperties> {
        if !(self.volume_m3 > 0.0 && self.volume_m3.is_finite()) {
            return Err(SdpsError::invalid(
                field(path, "volume_m3"),
                self.volume_m3,
                "a shape with a finite volume > 0",
            ));
        }
        let density = match *fill {
            Fill::Density { density_kg_m3 } => positive(path, "density_kg_m3", density_kg_m3)?,
            // A weighed mass of 0 is a shape the air sees but that weighs nothing (an
            // OpenRocket component whose mass is overridden to 0, or counted elsewhere).
            Fill::Mass { mass_kg } => {
                crate::error::require_non_negative(&field(path, "mass_kg"), mass_kg)? / self.volume_m3
            }
        };
        Ok(MassProperties::new(
            density * self.volume_m3,
            self.centroid_m,
            self.second_moment_m5 * density,
        ))
    }
}

/// Anything with mass properties in its own component frame (origin on the
/// vehicle axis at the component's fore end, body axes). `path` is the
/// component's key path, used to name fields in errors.
pub trait MassModel {
    fn mass_properties(&self, path: &str) -> SdpsResult<MassProperties>;
}
