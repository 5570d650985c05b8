//! Drag of launch guides, as OpenRocket computes it (its TubeCalc /
//! LaunchLugCalc and RailButtonCalc, OpenRocket 23.09 and later; the earlier
//! N09 eqs. 3.95-3.96 are superseded there). Neither has a normal force or
//! skin friction ("doesn't add enough area to worry about").

use super::geometry::{LaunchLugGeometry, RailButtonGeometry};
use super::laws::{base_drag, stagnation_drag, MIN_FRICTION_MACH};

/// Pressure drag of a tube in the flow on the reference area (OpenRocket's
/// TubeCalc): the pressure loss of the flow through the bore, CD = f L / D on
/// the bore area, with the Darcy friction factor of Swamee and Jain (1976),
/// f = 0.25 / log10(eps / (3.7 D) + 5.74 / Re_D^0.9)^2 (Re_D on the bore
/// diameter), plus 0.7 (stagnation + base drag) on the frontal annulus.
/// A solid rod (r_i = 0) has only the frontal term.
#[allow(clippy::too_many_arguments)]
pub(crate) fn tube_pressure_drag(
    m: f64,
    speed_m_s: f64,
    kinematic_viscosity: f64,
    roughness_m: f64,
    length_m: f64,
    r_o: f64,
    r_i: f64,
    a_ref: f64,
) -> f64 {
    let inner_area = std::f64::consts::PI * r_i * r_i;
    let frontal = std::f64::consts::PI * r_o * r_o - inner_area;
    let bore = if r_i > 0.0 {
        let d = 2.0 * r_i;
        let re = speed_m_s * d / kinematic_viscosity;
        let f = 0.25 / (roughness_m / (3.7 * d) + 5.74 / re.powf(0.9)).log10().powi(2);
        f * length_m / d
    } else {
        0.0
    };
    (bore * inner_area + 0.7 * (stagnation_drag(m) + base_drag(m)) * frontal) / a_ref
}

/// A launch lug, prepared.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lug {
    pub owner: usize,
    pub length: f64,
    pub r_o: f64,
    pub r_i: f64,
    pub roughness: f64,
}

impl Lug {
    pub fn new(g: &LaunchLugGeometry, default_roughness: f64, owner: usize) -> Self {
        Lug {
            owner,
            length: g.length_m,
            r_o: g.outer_diameter_m / 2.0,
            r_i: g.inner_diameter_m / 2.0,
            roughness: g.roughness_m.unwrap_or(default_roughness),
        }
    }

    /// Pressure drag on the reference area; the speed (for the bore's
    /// Reynolds number) at Mach `max(m, 0.05)` as the skin friction.
    pub fn drag(&self, m: f64, speed_of_sound: f64, kinematic_viscosity: f64, a_ref: f64) -> f64 {
        let v = m.max(MIN_FRICTION_MACH) * speed_of_sound;
        tube_pressure_drag(
            m,
            v,
            kinematic_viscosity,
            self.roughness,
            self.length,
            self.r_o,
            self.r_i,
            a_ref,
        )
    }
}

/// Drag coefficient of a circular cylinder in crossflow on its frontal area
/// against Mach number: the values OpenRocket's RailButtonCalc transcribes
/// from Gowen and Perkins, "Drag of circular cylinders for a wide range of
/// Reynolds numbers and Mach numbers", NACA TN 2960 (1953), fig. 7.
const CYLINDER_CD_MACH: [(f64, f64); 12] = [
    (0.0, 1.2),
    (0.2, 1.22),
    (0.3, 1.25),
    (0.4, 1.3),
    (0.5, 1.4),
    (0.6, 1.5),
    (0.7, 1.6),
    (1.0, 2.1),
    (1.6, 1.5),
    (2.0, 1.45),
    (2.8, 1.33),
    (100.0, 1.33),
];

fn cylinder_cd(m: f64) -> f64 {
    let m = m.max(0.0);
    for w in CYLINDER_CD_MACH.windows(2) {
        let ((m0, c0), (m1, c1)) = (w[0], w[1]);
        if m <= m1 {
            return c0 + (c1 - c0) * (m - m0) / (m1 - m0);
        }
    }
    CYLINDER_CD_MACH[CYLINDER_CD_MACH.len() - 1].1
}

/// A rail button, prepared.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Button {
    pub owner: usize,
    /// Station of its axis, m aft of the nose tip.
    pub station: f64,
    pub height: f64,
    /// Frontal area: height x outer diameter less the waist's notch, m^2.
    pub frontal: f64,
}

impl Button {
    pub fn new(g: &RailButtonGeometry, owner: usize) -> Self {
        let inner_height = g.height_m - g.base_height_m - g.flange_height_m;
        Button {
            owner,
            station: g.position_m,
            height: g.height_m,
            frontal: g.height_m * g.outer_diameter_m - (g.outer_diameter_m - g.inner_diameter_m) * inner_height,
        }
    }

    /// Drag on the reference area (OpenRocket's RailButtonCalc): the button
    /// stands in the body's boundary layer, of thickness 0.37 x / Re_x^0.2 at
    /// its station x (turbulent flat plate); the mean Mach number over its
    /// height takes the speed as linear in the layer, (h - delta/2)/h M when
    /// it sticks out and (h/2)/delta M inside; the cylinder's CD at that Mach
    /// number is scaled to the free stream by (M_mean/M)^2 and, as
    /// OpenRocket does, multiplied by the stagnation-pressure drag.
    pub fn drag(&self, m: f64, speed_of_sound: f64, kinematic_viscosity: f64, a_ref: f64) -> f64 {
        let mm = m.max(MIN_FRICTION_MACH);
        let x = self.station.max(1e-6);
        let re_x = mm * speed_of_sound * x / kinematic_viscosity;
        let delta = 0.37 * x / re_x.powf(0.2);
        let ratio = if self.height > delta {
            (self.height - 0.5 * delta) / self.height
        } else {
            0.5 * self.height / delta
        };
        cylinder_cd(ratio * mm) * ratio * ratio * stagnation_drag(m) * self.frontal / a_ref
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Gowen-Perkins table is interpolated linearly and flat beyond Mach 2.8.
    #[test]
    fn cylinder_table_interpolates() {
        assert_eq!(cylinder_cd(0.0), 1.2);
        assert!((cylinder_cd(0.85) - (1.6 + 0.5 * 0.5)).abs() < 1e-15);
        assert_eq!(cylinder_cd(5.0), 1.33);
    }
}
