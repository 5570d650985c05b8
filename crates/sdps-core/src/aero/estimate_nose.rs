//! Pressure drag of the nose cone at zero incidence, on its base area (N09 §3.4.3 and App. B;
//! N09 = S. Niskanen, M.Sc. thesis, Helsinki University of Technology, 2009).
//!
//! - **Cone and tangent ogive**: 0.8 sin^2 phi subsonic (N09 eq. 3.86, phi the joint angle) and
//!   the cone relation of the equivalent half-angle from Mach 1.3, faired between
//!   ([`forebody_pressure_drag`]; N09 App. B.2 and B.4: an ogive flies the drag of the cone of
//!   its length and diameter).
//! - **Elliptical, power, parabolic and Haack series** (N09 App. B.3): Stoney's measured
//!   pressure drag of fineness-ratio-3 noses against Mach number (W. E. Stoney, *Collection of
//!   zero-lift drag data on bodies of revolution from free-flight investigations*, NASA TR
//!   R-100, 1961, p. 16), carried to the nose's own fineness ratio f_N = L/d by N09 eq. B.9,
//!   C = C_0 (C_3 / C_0)^(log_4(f_N + 1)), where C_0 is the blunt cylinder's stagnation drag
//!   (eq. B.2); linear between the measured Mach numbers and held beyond the last one. Below the
//!   first measured Mach number the subsonic rise of N09 eq. 3.87, C = a M^b + C(M=0), with a and
//!   b fitted to the curve's value and slope there and C(M=0) = 0.8 sin^2 phi (eq. 3.86); the
//!   drag never falls below C(M=0) (N09: "non-decreasing in the subsonic region").
//! - **A parameter between two measured shapes**: the two laws weighted linearly in the
//!   parameter (N09 App. B.3: "for parametrized nose cone shapes the necessary curve is
//!   interpolated"); the power series runs from the blunt cylinder (n = 0) to the cone (n = 1),
//!   the parabolic series from the cone (k = 0).
//!
//! A blunt nose of the second group keeps a large part of its transonic drag at low subsonic
//! speed through eq. 3.87: an ellipsoid of f_N = 0.58 has C = 0.052 at Mach 0.26, a fifth of its
//! vehicle's drag in OpenRocket's stored flights of `base-drag-hack-short-wide.ork`.

use super::laws::{forebody_pressure_drag, stagnation_drag};
use crate::vehicle::NoseProfile;

/// One of Stoney's fineness-ratio-3 curves: pressure drag on the base area against Mach number
/// (NASA TR R-100, p. 16, as N09 App. B.3 tabulates them).
struct MeasuredCurve {
    mach: &'static [f64],
    cd: &'static [f64],
}

const ELLIPSOID: MeasuredCurve = MeasuredCurve {
    mach: &[1.2, 1.25, 1.3, 1.4, 1.6, 2.0, 2.4],
    cd: &[0.110, 0.128, 0.140, 0.148, 0.152, 0.159, 0.162],
};
const POWER_1_4: MeasuredCurve = MeasuredCurve {
    mach: &[1.2, 1.3, 1.4, 1.6, 1.8, 2.2, 2.6, 3.0, 3.6],
    cd: &[0.140, 0.156, 0.169, 0.192, 0.206, 0.227, 0.241, 0.249, 0.252],
};
const POWER_1_2: MeasuredCurve = MeasuredCurve {
    mach: &[0.925, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3, 1.7, 2.0],
    cd: &[0.0, 0.014, 0.050, 0.060, 0.059, 0.081, 0.084, 0.085, 0.078],
};
const POWER_3_4: MeasuredCurve = MeasuredCurve {
    mach: &[0.8, 0.9, 1.0, 1.06, 1.2, 1.4, 1.6, 2.0, 2.8, 3.4],
    cd: &[0.0, 0.015, 0.078, 0.121, 0.110, 0.098, 0.090, 0.084, 0.078, 0.074],
};
const VON_KARMAN: MeasuredCurve = MeasuredCurve {
    mach: &[0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 2.0, 3.0],
    cd: &[0.0, 0.010, 0.027, 0.055, 0.070, 0.081, 0.095, 0.097, 0.091, 0.083],
};
const LV_HAACK: MeasuredCurve = MeasuredCurve {
    mach: &[0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 2.0],
    cd: &[0.0, 0.010, 0.024, 0.066, 0.084, 0.100, 0.114, 0.117, 0.113],
};
const PARABOLIC_1_2: MeasuredCurve = MeasuredCurve {
    mach: &[0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.3, 1.5, 1.8],
    cd: &[0.0, 0.016, 0.042, 0.100, 0.126, 0.125, 0.100, 0.090, 0.088],
};
const PARABOLIC_3_4: MeasuredCurve = MeasuredCurve {
    mach: &[0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.7],
    cd: &[0.0, 0.023, 0.073, 0.098, 0.107, 0.106, 0.089, 0.082],
};
const PARABOLIC: MeasuredCurve = MeasuredCurve {
    mach: &[0.95, 0.975, 1.0, 1.05, 1.1, 1.2, 1.4, 1.7],
    cd: &[0.0, 0.016, 0.041, 0.092, 0.109, 0.119, 0.113, 0.108],
};

/// Every measured curve, for the checks of the tables.
#[cfg(test)]
const MEASURED: [&MeasuredCurve; 9] = [
    &ELLIPSOID,
    &POWER_1_4,
    &POWER_1_2,
    &POWER_3_4,
    &VON_KARMAN,
    &LV_HAACK,
    &PARABOLIC_1_2,
    &PARABOLIC_3_4,
    &PARABOLIC,
];

/// A law of the nose pressure drag against Mach number.
#[derive(Clone, Copy)]
enum Law {
    /// The cone relation of the nose's joint and half-apex angles.
    Cone,
    /// A flat face: the stagnation drag (N09 eq. B.2).
    Blunt,
    /// A fineness-3 curve carried to the nose's fineness ratio, with the subsonic rise.
    Measured(&'static MeasuredCurve),
}

/// The pressure drag law of one nose, prepared once for all Mach numbers.
#[derive(Clone)]
pub(crate) struct NosePressureDrag {
    /// The laws and their weights (summing to 1).
    laws: Vec<(f64, Law)>,
    /// Length over base diameter.
    fineness: f64,
    joint_angle_rad: f64,
    half_apex_angle_rad: f64,
}

impl NosePressureDrag {
    /// The law of a nose of `profile`, `length_m` and base radius `radius_m` whose surface meets
    /// the body at `joint_angle_rad` to the axis.
    pub(crate) fn new(profile: NoseProfile, length_m: f64, radius_m: f64, joint_angle_rad: f64) -> Self {
        // Between two measured (or limiting) shapes at parameters p0 < p1: weights linear in p.
        let between = |p: f64, p0: f64, a: Law, p1: f64, b: Law| {
            let t = ((p - p0) / (p1 - p0)).clamp(0.0, 1.0);
            vec![(1.0 - t, a), (t, b)]
        };
        use Law::{Blunt, Cone, Measured};
        let laws = match profile {
            NoseProfile::Conical | NoseProfile::TangentOgive => vec![(1.0, Cone)],
            NoseProfile::Elliptical => vec![(1.0, Measured(&ELLIPSOID))],
            NoseProfile::PowerSeries { n } => match n {
                n if n <= 0.25 => between(n, 0.0, Blunt, 0.25, Measured(&POWER_1_4)),
                n if n <= 0.5 => between(n, 0.25, Measured(&POWER_1_4), 0.5, Measured(&POWER_1_2)),
                n if n <= 0.75 => between(n, 0.5, Measured(&POWER_1_2), 0.75, Measured(&POWER_3_4)),
                n => between(n, 0.75, Measured(&POWER_3_4), 1.0, Cone),
            },
            NoseProfile::Parabolic { k } => match k {
                k if k <= 0.5 => between(k, 0.0, Cone, 0.5, Measured(&PARABOLIC_1_2)),
                k if k <= 0.75 => between(k, 0.5, Measured(&PARABOLIC_1_2), 0.75, Measured(&PARABOLIC_3_4)),
                k => between(k, 0.75, Measured(&PARABOLIC_3_4), 1.0, Measured(&PARABOLIC)),
            },
            NoseProfile::Haack { c } => between(c, 0.0, Measured(&VON_KARMAN), 1.0 / 3.0, Measured(&LV_HAACK)),
        };
        NosePressureDrag {
            laws: laws.into_iter().filter(|(w, _)| *w > 0.0).collect(),
            fineness: length_m / (2.0 * radius_m),
            joint_angle_rad,
            half_apex_angle_rad: radius_m.atan2(length_m),
        }
    }

    /// The pressure drag coefficient on the nose's base area at Mach `m`.
    pub(crate) fn cd(&self, m: f64) -> f64 {
        self.laws.iter().map(|(w, law)| w * self.law_cd(*law, m)).sum()
    }

    /// Whether the law carries Stoney's fineness-3 data beyond the fineness ratios 2..5 that N09
    /// App. B.3 deems within reasonable bounds of the extrapolation; the ratio if so.
    pub(crate) fn extrapolated_fineness(&self) -> Option<f64> {
        let measured = self.laws.iter().any(|(_, l)| matches!(l, Law::Measured(_)));
        (measured && !(2.0..=5.0).contains(&self.fineness)).then_some(self.fineness)
    }

    fn law_cd(&self, law: Law, m: f64) -> f64 {
        match law {
            Law::Cone => forebody_pressure_drag(m, self.joint_angle_rad, self.half_apex_angle_rad),
            Law::Blunt => stagnation_drag(m),
            Law::Measured(curve) => self.measured_cd(curve, m),
        }
    }

    /// N09 eq. B.9 at the measured Mach numbers, linear between; eq. 3.87 below the first.
    fn measured_cd(&self, curve: &MeasuredCurve, m: f64) -> f64 {
        let exponent = (self.fineness + 1.0).ln() / 4f64.ln();
        let at = |i: usize| {
            let (mach, c3) = (curve.mach[i], curve.cd[i]);
            let c0 = stagnation_drag(mach);
            c0 * (c3 / c0).powf(exponent)
        };
        let cd_mach0 = 0.8 * self.joint_angle_rad.sin().powi(2);
        let (m0, m1) = (curve.mach[0], curve.mach[1]);
        if m < m0 {
            let (c_low, slope) = (at(0), (at(1) - at(0)) / (m1 - m0));
            if c_low <= cd_mach0 {
                return cd_mach0;
            }
            // a M^b + C(0) through (m0, c_low) with slope `slope` there (every measured curve rises
            // from its first point, so b > 0).
            let b = m0 * slope / (c_low - cd_mach0);
            let a = (c_low - cd_mach0) / m0.powf(b);
            return a * m.powf(b) + cd_mach0;
        }
        let last = curve.mach.len() - 1;
        let measured = match curve.mach.iter().position(|&x| x > m) {
            None => at(last),
            Some(j) => {
                let (x0, x1) = (curve.mach[j - 1], curve.mach[j]);
                at(j - 1) + (at(j) - at(j - 1)) * (m - x0) / (x1 - x0)
            }
        };
        measured.max(cd_mach0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measured_curves_are_ordered_and_rise_from_their_first_point() {
        // The fit of eq. 3.87 needs a positive slope at the first measured Mach number.
        for c in MEASURED {
            assert_eq!(c.mach.len(), c.cd.len());
            assert!(c.mach.windows(2).all(|w| w[1] > w[0]));
            assert!(c.cd[1] > c.cd[0]);
        }
    }

    #[test]
    fn at_fineness_three_the_measured_curve_is_the_data() {
        // log_4(3 + 1) = 1: eq. B.9 returns Stoney's value itself (to rounding).
        let nose = NosePressureDrag::new(NoseProfile::Elliptical, 0.3, 0.05, 0.0);
        for (m, c) in ELLIPSOID.mach.iter().zip(ELLIPSOID.cd) {
            assert!((nose.cd(*m) - c).abs() < 1e-12, "Mach {m}");
        }
        // Held beyond the last measured Mach number.
        assert!((nose.cd(4.0) - 0.162).abs() < 1e-12);
    }

    #[test]
    fn the_subsonic_rise_meets_the_curve_with_its_value_and_slope() {
        let nose = NosePressureDrag::new(NoseProfile::Elliptical, 0.1, 0.05, 0.0);
        let h = 1e-7;
        let below = nose.cd(1.2 - h);
        let at = nose.cd(1.2);
        assert!((below - at).abs() < 1e-6, "{below} {at}");
        let slope_below = (nose.cd(1.2 - h) - nose.cd(1.2 - 2.0 * h)) / h;
        let slope_above = (nose.cd(1.2 + 2.0 * h) - nose.cd(1.2 + h)) / h;
        assert!((slope_below - slope_above).abs() < 1e-4 * slope_above.abs().max(1.0));
        // Zero slope and C(M=0) = 0.8 sin^2 0 = 0 at rest.
        assert_eq!(nose.cd(0.0), 0.0);
    }

    #[test]
    fn parameters_between_measured_shapes_blend_their_laws() {
        let (l, r) = (0.3, 0.05);
        let cd = |p: NoseProfile, m: f64| NosePressureDrag::new(p, l, r, 0.0).cd(m);
        let half = cd(NoseProfile::PowerSeries { n: 0.5 }, 1.5);
        let three_quarter = cd(NoseProfile::PowerSeries { n: 0.75 }, 1.5);
        let between = cd(NoseProfile::PowerSeries { n: 0.625 }, 1.5);
        assert!((between - 0.5 * (half + three_quarter)).abs() < 1e-12);
        // The limits: n -> 0 the flat face, a von Karman and an LV-Haack their own curves.
        assert!((cd(NoseProfile::PowerSeries { n: 1e-9 }, 2.0) - stagnation_drag(2.0)).abs() < 1e-6);
        assert!((cd(NoseProfile::VON_KARMAN, 2.0) - 0.091).abs() < 1e-12);
        assert!((cd(NoseProfile::LV_HAACK, 2.0) - 0.113).abs() < 1e-12);
    }
}
