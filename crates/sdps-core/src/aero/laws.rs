//! The empirical laws of the estimate that several components share: skin
//! friction, base and stagnation drag, leading-edge and forebody pressure
//! drag (Niskanen 2009, "N09", ch. 3 and App. B), the fin CP along the MAC,
//! and the blends and quadrature they use.

/// Lowest Mach number at which the skin friction (and any other
/// Reynolds-number law) is evaluated: below it the Reynolds number of a few
/// m/s would give the laminar-limit friction of a vehicle standing still
/// (N09 eq. 3.81), which no flight sees.
pub(crate) const MIN_FRICTION_MACH: f64 = 0.05;

/// Simpson's rule on n (even) panels.
pub(crate) fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// Cubic Hermite blend between (x0, y0, slope d0) and (x1, y1, slope d1).
pub(crate) fn hermite(x: f64, x0: f64, y0: f64, d0: f64, x1: f64, y1: f64, d1: f64) -> f64 {
    let h = x1 - x0;
    let t = ((x - x0) / h).clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * h * d0 + (-2.0 * t3 + 3.0 * t2) * y1 + (t3 - t2) * h * d1
}

/// Blends a subsonic law below `lo` with a supersonic law above `hi` by a
/// cubic Hermite in Mach matching values and slopes (N09 §3.1.2 treats the
/// transonic region "by some suitable interpolation function").
pub(crate) fn transonic(m: f64, lo: f64, hi: f64, sub: impl Fn(f64) -> f64, sup: impl Fn(f64) -> f64) -> f64 {
    if m <= lo {
        return sub(m);
    }
    if m >= hi {
        return sup(m);
    }
    let e = 1e-4;
    let d0 = (sub(lo) - sub(lo - e)) / e;
    let d1 = (sup(hi + e) - sup(hi)) / e;
    hermite(m, lo, sub(lo), d0, hi, sup(hi), d1)
}

/// Base drag coefficient on the base area (N09 eq. 3.94, from Fleeman/"[18] p. 23").
pub fn base_drag(m: f64) -> f64 {
    if m < 1.0 {
        0.12 + 0.13 * m * m
    } else {
        0.25 / m
    }
}

/// Stagnation-pressure drag of a blunt face on its frontal area (N09 eqs. B.1-B.2).
pub fn stagnation_drag(m: f64) -> f64 {
    let q_ratio = if m < 1.0 {
        1.0 + m * m / 4.0 + m.powi(4) / 40.0
    } else {
        1.84 - 0.76 / (m * m) + 0.166 / m.powi(4) + 0.035 / m.powi(6)
    };
    0.85 * q_ratio
}

/// Rounded leading-edge drag on the leading-edge frontal area (N09 eq. 3.89, Barrowman 1967).
pub(crate) fn rounded_le_drag(m: f64) -> f64 {
    if m < 0.9 {
        (1.0 - m * m).powf(-0.417) - 1.0
    } else if m < 1.0 {
        1.0 - 1.785 * (m - 0.9)
    } else {
        1.214 - 0.502 / (m * m) + 0.1095 / m.powi(4)
    }
}

/// Pressure drag of a conical forebody of half-angle eps on its base area:
/// 0.8 sin^2(phi) subsonic for a joint angle phi (N09 eq. 3.86, Hoerner p. 3-12);
/// 2.1 sin^2 eps + 0.5 sin eps / sqrt(M^2 - 1) from Mach 1.3 (the cone
/// relation of N09 App. B, after Hoerner p. 16-18); a Hermite blend between.
pub(crate) fn forebody_pressure_drag(m: f64, joint_angle: f64, half_angle: f64) -> f64 {
    let sub = 0.8 * joint_angle.sin().powi(2);
    let sup = |mm: f64| 2.1 * half_angle.sin().powi(2) + 0.5 * half_angle.sin() / (mm * mm - 1.0).sqrt();
    if m <= 0.8 {
        sub
    } else if m >= 1.3 {
        sup(m)
    } else {
        let t = (m - 0.8) / 0.5;
        sub + (sup(1.3) - sub) * t * t * (3.0 - 2.0 * t)
    }
}

/// Skin-friction coefficient with compressibility and roughness (N09 eqs. 3.78-3.84).
pub fn skin_friction(reynolds: f64, m: f64, roughness_m: f64, length_m: f64) -> f64 {
    if reynolds < 1e4 {
        return 1.48e-2;
    }
    let turb = 1.0 / (1.50 * reynolds.ln() - 5.6).powi(2);
    let sub_c = 1.0 - 0.1 * m * m;
    let sup_turb = 1.0 / (1.0 + 0.15 * m * m).powf(0.58);
    let sup_rough = 1.0 / (1.0 + 0.18 * m * m);
    // Subsonic below Mach 0.9, supersonic above 1.1, linear between (no jump at Mach 1).
    let blend = |a: f64, b: f64| {
        let t = ((m - 0.9) / 0.2).clamp(0.0, 1.0);
        a + t * (b - a)
    };
    let turb_c = turb * blend(sub_c, sup_turb);
    if roughness_m <= 0.0 {
        return turb_c;
    }
    let ratio = roughness_m / length_m;
    let re_crit = 51.0 * ratio.powf(-1.039);
    if reynolds > re_crit {
        let rough_c = 0.032 * ratio.powf(0.2) * blend(sub_c, sup_rough);
        rough_c.max(turb_c)
    } else {
        turb_c
    }
}

/// Relative position of a lifting surface's CP along its MAC (or chord):
/// 1/4 below Mach 0.5, the empirical (A beta - 0.67) / (2 A beta - 1) above
/// Mach 2 (N09 eq. 3.35, Fleeman), a cubic Hermite between (N09 uses a
/// quintic with the same end values). `aspect` is 2 s^2 / A_fin.
pub(crate) fn cp_fraction(aspect: f64, m: f64) -> f64 {
    let sup = |mm: f64| {
        let ab = aspect * (mm * mm - 1.0).sqrt();
        (ab - 0.67) / (2.0 * ab - 1.0)
    };
    if m <= 0.5 {
        0.25
    } else if m >= 2.0 {
        sup(m)
    } else {
        let d1 = (sup(2.0 + 1e-4) - sup(2.0)) / 1e-4;
        hermite(m, 0.5, 0.25, 0.0, 2.0, sup(2.0), d1)
    }
}
