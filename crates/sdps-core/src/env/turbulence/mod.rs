//! Atmospheric turbulence (the Dryden and von Karman models of MIL-F-8785C /
//! MIL-HDBK-1797) and a discrete 1-cosine gust, added to the mean wind.
//!
//! # The field the vehicle flies through
//! MIL-F-8785C gives the turbulence as spectra in space (Taylor's frozen-field
//! hypothesis): the vehicle flies through a field that does not change while it
//! passes. A sounding rocket's path through the air is close to vertical on the
//! way up and under its parachutes on the way down, so the field here is a
//! function of altitude alone: one realisation, drawn before the flight from the
//! case's seed, of three velocity components against height. The vertical
//! component is the longitudinal one along that path and the two horizontal
//! ones are lateral (MIL-F-8785C 3.7.2.1, spatial frequency Omega in rad/m).
//! The vertical one is generated only on request (`vertical = true`): it changes
//! the airspeed of a climbing rocket, not its angle of attack, and in a field
//! frozen in altitude a canopy would hover for ever wherever an updraft equals
//! its descent rate.
//!
//! - longitudinal (vertical): Phi_w(Omega) = sigma_w^2 (2 L_w / pi) / (1 + (L_w Omega)^2)
//! - lateral (north, east):   Phi_v(Omega) = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2
//!
//! (one-sided spectra: each integrates to sigma^2 over Omega from 0 to infinity;
//! MIL-HDBK-1797 writes the lateral form with 2 L_v for the same spectrum).
//! A time history at airspeed V has Phi(omega) = Phi(Omega) / V, omega = V Omega.
//!
//! `model = "von_karman"` flies the von Karman spectra instead, through the rational
//! filters of MIL-HDBK-1797 (see [`von_karman`]), with MIL-F-8785C's von Karman scale
//! length of 2500 ft above 2000 ft (the low-altitude scales are those of both forms).
//!
//! # Intensities and scale lengths (MIL-F-8785C 3.7.2.3, MIL-HDBK-1797 Fig. 260-262)
//! With h the height above ground in feet (at least 10 ft):
//! - low altitude (h < 1000 ft): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2;
//!   sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, with
//!   W20 the wind speed at 20 ft (MIL: 15, 30, 45 kt for light, moderate, severe);
//! - medium and high altitude (h > 2000 ft): L = 1750 ft (Dryden) or 2500 ft (von
//!   Karman), sigma_u = sigma_v = sigma_w
//!   from the probability-of-exceedance curves (MIL-F-8785C Fig. 7) of the severity:
//!   light 1e-2, moderate 1e-3, severe 1e-5;
//! - from 1000 to 2000 ft both are interpolated linearly in h.
//!
//! An intensity table of the case replaces the sigmas (the same sigma for the three
//! components) and keeps the scale lengths.
//!
//! # Generation
//! Each component is a unit-variance process in the scaled distance
//! xi = integral of dh / L(h), where it is stationary with unit scale, multiplied by
//! sigma(h). The processes are advanced from grid node to grid node with their exact
//! discretisation (the state transition exp(A dxi) and the process-noise covariance
//! P - Phi P Phi^T of the stationary covariance P), so the samples have the Dryden
//! autocorrelation exactly, whatever the step: R_w(r) = sigma^2 exp(-r/L) and
//! R_v(r) = sigma^2 exp(-r/L) (1 - r / (2 L)). Between nodes the field is linear.
//! The normal draws come from a ChaCha8 stream: the flight's seed (and in a Monte
//! Carlo run the sample's own stream), so a flight stays a pure function of its inputs.
//!
//! # Discrete gust
//! The 1-cosine gust (MIL-F-8785C 3.7.3, FAR 25.341) in altitude:
//! v = (V_m / 2) (1 - cos(2 pi (h - h0) / d)) for h0 <= h <= h0 + d, zero elsewhere,
//! horizontal, from a meteorological direction; its peak V_m is at h0 + d / 2.

pub mod von_karman;

use crate::error::{SdpsError, SdpsResult};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One foot, m.
const FT_M: f64 = 0.3048;
/// One knot, m/s.
const KNOT_M_S: f64 = 1852.0 / 3600.0;
/// Height of the low-altitude reference wind W20, m (20 ft).
pub const W20_HEIGHT_M: f64 = 20.0 * FT_M;
/// Spacing of the generated field, m: resolves wavelengths of a few metres, well
/// below those a sounding rocket's pitch dynamics respond to (tens of metres).
pub const FIELD_STEP_M: f64 = 2.0;

/// MIL-F-8785C Fig. 7: altitudes of the intensity table, ft.
const POE_ALTITUDE_FT: [f64; 12] = [
    500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0,
];
/// MIL-F-8785C Fig. 7: rms intensity (ft/s) at probability of exceedance 1e-2
/// (light), 1e-3 (moderate) and 1e-5 (severe).
const POE_LIGHT_FT_S: [f64; 12] = [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0];
const POE_MODERATE_FT_S: [f64; 12] = [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0];
const POE_SEVERE_FT_S: [f64; 12] = [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1];

/// Severity of the turbulence (MIL-F-8785C 3.7.2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    /// W20 = 15 kt; exceedance probability 1e-2 above 2000 ft.
    #[default]
    Light,
    /// W20 = 30 kt; 1e-3.
    Moderate,
    /// W20 = 45 kt; 1e-5.
    Severe,
}

impl Severity {
    /// MIL-F-8785C's wind at 20 ft for the severity, m/s.
    pub fn wind_20ft_m_s(self) -> f64 {
        KNOT_M_S
            * match self {
                Severity::Light => 15.0,
                Severity::Moderate => 30.0,
                Severity::Severe => 45.0,
            }
    }

    fn high_altitude_table_ft_s(self) -> &'static [f64; 12] {
        match self {
            Severity::Light => &POE_LIGHT_FT_S,
            Severity::Moderate => &POE_MODERATE_FT_S,
            Severity::Severe => &POE_SEVERE_FT_S,
        }
    }
}

/// Which spectra the random field has (MIL-F-8785C 3.7.2.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceModel {
    /// Rational spectra, generated exactly (L = 1750 ft above 2000 ft).
    #[default]
    Dryden,
    /// The von Karman spectra through MIL-HDBK-1797's rational approximations
    /// (within 4.6 % up to 10 rad per scale length; L = 2500 ft above 2000 ft).
    VonKarman,
}

impl TurbulenceModel {
    /// The medium- and high-altitude scale length, ft (MIL-F-8785C 3.7.2.3).
    fn high_altitude_scale_ft(self) -> f64 {
        match self {
            TurbulenceModel::Dryden => 1750.0,
            TurbulenceModel::VonKarman => 2500.0,
        }
    }
}

/// The `[environment.turbulence]` section of a case.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceConfig {
    /// "dryden" (default) or "von_karman": the spectra of the random field.
    #[serde(default)]
    pub model: TurbulenceModel,
    /// "light" (default), "moderate" or "severe": the MIL-F-8785C intensities.
    #[serde(default)]
    pub severity: Severity,
    /// Wind speed at 20 ft (6.1 m) above ground for the low-altitude intensities, m/s
    /// (default: the severity's 15, 30 or 45 kt, or the mean wind with `w20_from_wind`).
    #[serde(default)]
    pub wind_20ft_m_s: Option<f64>,
    /// Take W20 from the case's mean wind at 6.1 m above the pad (a sounding's or a
    /// weather file's data) instead of the severity's value.
    #[serde(default)]
    pub w20_from_wind: bool,
    /// Rows of [height above ground m, rms intensity m/s] that replace the MIL
    /// intensities (linear between rows, the end values held outside).
    #[serde(default)]
    pub intensity: Option<Vec<[f64; 2]>>,
    /// Seed of the field of a single flight (a Monte Carlo sample draws its own).
    #[serde(default)]
    pub seed: u64,
    /// Height above ground up to which the field is generated, m (default 30000);
    /// the intensity goes to zero over its last 10 %.
    #[serde(default)]
    pub ceiling_agl_m: Option<f64>,
    /// A discrete 1-cosine gust added to the turbulence.
    #[serde(default)]
    pub gust: Option<GustConfig>,
    /// Turn the random turbulence off (only the gust, if any).
    #[serde(default)]
    pub gust_only: bool,
    /// Also the vertical component (off by default: in a field frozen in altitude a
    /// canopy hovers wherever an updraft equals its descent rate, which real,
    /// evolving turbulence does not hold it at).
    #[serde(default)]
    pub vertical: bool,
}

/// A discrete 1-cosine gust in altitude.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GustConfig {
    /// Peak horizontal gust speed V_m, m/s.
    pub speed_m_s: f64,
    /// Meteorological direction the gust comes from, deg.
    pub from_deg: f64,
    /// Height above ground where the gust starts, m.
    pub start_agl_m: f64,
    /// Altitude band of the whole 1-cosine, m (its peak is half-way).
    pub length_m: f64,
}

/// Default height of the generated field, m.
pub const DEFAULT_CEILING_AGL_M: f64 = 30_000.0;

/// rms intensities and scale lengths at one height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurbulenceParameters {
    /// Horizontal (lateral) components, m/s.
    pub sigma_horizontal_m_s: f64,
    /// Vertical (longitudinal along the path) component, m/s.
    pub sigma_vertical_m_s: f64,
    pub scale_horizontal_m: f64,
    pub scale_vertical_m: f64,
}

/// The checked turbulence settings of a flight.
#[derive(Debug, Clone, PartialEq)]
pub struct TurbulenceSpec {
    pub model: TurbulenceModel,
    pub severity: Severity,
    pub wind_20ft_m_s: f64,
    /// (height above ground m, sigma m/s) rows replacing the MIL intensities.
    pub intensity: Option<Vec<(f64, f64)>>,
    pub ground_elevation_m: f64,
    pub ceiling_agl_m: f64,
    /// Whether the random field is generated (false: gust only).
    pub random: bool,
    /// Whether it has a vertical component.
    pub vertical: bool,
}

impl TurbulenceSpec {
    /// Checks a case's section; `mean_w20_m_s` is the mean wind speed at 20 ft
    /// above the pad (used with `w20_from_wind`).
    pub fn from_config(c: &TurbulenceConfig, ground_elevation_m: f64, mean_w20_m_s: f64) -> SdpsResult<Self> {
        const KEY: &str = "environment.turbulence";
        if c.w20_from_wind && c.wind_20ft_m_s.is_some() {
            return Err(SdpsError::Config(format!(
                "{KEY}: give wind_20ft_m_s or w20_from_wind, not both"
            )));
        }
        let w20 = match (c.wind_20ft_m_s, c.w20_from_wind) {
            (Some(w), _) => {
                if !(w.is_finite() && (0.0..=100.0).contains(&w)) {
                    return Err(SdpsError::invalid(
                        format!("{KEY}.wind_20ft_m_s"),
                        w,
                        "a wind speed from 0 to 100 m/s",
                    ));
                }
                w
            }
            (None, true) => mean_w20_m_s,
            (None, false) => c.severity.wind_20ft_m_s(),
        };
        let intensity = match &c.intensity {
            None => None,
            Some(rows) => {
                if rows.is_empty() {
                    return Err(SdpsError::invalid(
                        format!("{KEY}.intensity"),
                        "[]",
                        "rows of [height above ground m, rms intensity m/s]",
                    ));
                }
                let mut out: Vec<(f64, f64)> = Vec::with_capacity(rows.len());
                for (i, r) in rows.iter().enumerate() {
                    if !r[0].is_finite() || out.last().is_some_and(|p| r[0] <= p.0) {
                        return Err(SdpsError::invalid(
                            format!("{KEY}.intensity[{i}][0]"),
                            r[0],
                            "heights above ground, strictly increasing",
                        ));
                    }
                    if !(r[1].is_finite() && (0.0..=50.0).contains(&r[1])) {
                        return Err(SdpsError::invalid(
                            format!("{KEY}.intensity[{i}][1]"),
                            r[1],
                            "an rms intensity from 0 to 50 m/s",
                        ));
                    }
                    out.push((r[0], r[1]));
                }
                Some(out)
            }
        };
        let ceiling = c.ceiling_agl_m.unwrap_or(DEFAULT_CEILING_AGL_M);
        if !(ceiling.is_finite() && (100.0..=200_000.0).contains(&ceiling)) {
            return Err(SdpsError::invalid(
                format!("{KEY}.ceiling_agl_m"),
                ceiling,
                "a height from 100 to 200000 m",
            ));
        }
        Ok(TurbulenceSpec {
            model: c.model,
            severity: c.severity,
            wind_20ft_m_s: w20,
            intensity,
            ground_elevation_m,
            ceiling_agl_m: ceiling,
            random: !c.gust_only,
            vertical: c.vertical,
        })
    }

    /// Intensities and scale lengths at a height above ground (MIL-F-8785C 3.7.2.3).
    pub fn parameters_at(&self, height_agl_m: f64) -> TurbulenceParameters {
        let h_ft = (height_agl_m / FT_M).max(10.0);
        let low = |h_ft: f64| {
            let d = 0.177 + 0.000823 * h_ft;
            let sigma_w = 0.1 * self.wind_20ft_m_s;
            TurbulenceParameters {
                sigma_horizontal_m_s: sigma_w / d.powf(0.4),
                sigma_vertical_m_s: sigma_w,
                scale_horizontal_m: h_ft / d.powf(1.2) * FT_M,
                scale_vertical_m: h_ft * FT_M,
            }
        };
        let scale_high_m = self.model.high_altitude_scale_ft() * FT_M;
        let high = |h_ft: f64| {
            let sigma = interpolate(&POE_ALTITUDE_FT, self.severity.high_altitude_table_ft_s(), h_ft) * FT_M;
            TurbulenceParameters {
                sigma_horizontal_m_s: sigma,
                sigma_vertical_m_s: sigma,
                scale_horizontal_m: scale_high_m,
                scale_vertical_m: scale_high_m,
            }
        };
        let mut p = if h_ft <= 1000.0 {
            low(h_ft)
        } else if h_ft >= 2000.0 {
            high(h_ft)
        } else {
            let (a, b) = (low(1000.0), high(2000.0));
            let f = (h_ft - 1000.0) / 1000.0;
            let mix = |x: f64, y: f64| x + f * (y - x);
            TurbulenceParameters {
                sigma_horizontal_m_s: mix(a.sigma_horizontal_m_s, b.sigma_horizontal_m_s),
                sigma_vertical_m_s: mix(a.sigma_vertical_m_s, b.sigma_vertical_m_s),
                scale_horizontal_m: mix(a.scale_horizontal_m, b.scale_horizontal_m),
                scale_vertical_m: mix(a.scale_vertical_m, b.scale_vertical_m),
            }
        };
        if let Some(rows) = &self.intensity {
            let sigma = interpolate_rows(rows, height_agl_m);
            p.sigma_horizontal_m_s = sigma;
            p.sigma_vertical_m_s = sigma;
        }
        // Fade out over the top 10 % of the field, so it ends continuously.
        let fade = ((self.ceiling_agl_m - height_agl_m) / (0.1 * self.ceiling_agl_m)).clamp(0.0, 1.0);
        p.sigma_horizontal_m_s *= fade;
        p.sigma_vertical_m_s *= fade;
        p
    }
}

/// Linear interpolation in a table, the end values held outside.
fn interpolate(x: &[f64], y: &[f64], at: f64) -> f64 {
    let n = x.len();
    if at <= x[0] {
        return y[0];
    }
    if at >= x[n - 1] {
        return y[n - 1];
    }
    let i = x.partition_point(|&v| v <= at) - 1;
    y[i] + (at - x[i]) / (x[i + 1] - x[i]) * (y[i + 1] - y[i])
}

/// Linear interpolation in (x, y) rows, the end values held outside.
fn interpolate_rows(rows: &[(f64, f64)], at: f64) -> f64 {
    let n = rows.len();
    if at <= rows[0].0 {
        return rows[0].1;
    }
    if at >= rows[n - 1].0 {
        return rows[n - 1].1;
    }
    let i = rows.partition_point(|r| r.0 <= at) - 1;
    let (a, b) = (rows[i], rows[i + 1]);
    a.1 + (at - a.0) / (b.0 - a.0) * (b.1 - a.1)
}

/// A unit-variance process with the longitudinal (first-order) Dryden
/// autocorrelation exp(-|dxi|), advanced exactly by steps in scaled distance.
#[derive(Debug, Clone, Copy)]
pub struct LongitudinalProcess {
    x: f64,
}

impl LongitudinalProcess {
    /// Starts from the stationary distribution N(0, 1).
    pub fn new(rng: &mut ChaCha8Rng) -> Self {
        LongitudinalProcess {
            x: rng.sample(StandardNormal),
        }
    }

    /// The current value.
    pub fn value(&self) -> f64 {
        self.x
    }

    /// Advances by `dxi` scale lengths: x' = e^-dxi x + sqrt(1 - e^-2dxi) n.
    pub fn step(&mut self, dxi: f64, rng: &mut ChaCha8Rng) {
        let n: f64 = rng.sample(StandardNormal);
        let a = (-dxi).exp();
        self.x = a * self.x + (-(-2.0 * dxi).exp_m1()).sqrt() * n;
    }
}

/// A unit-variance process with the lateral (second-order) Dryden spectrum
/// (1 + 3 Omega^2) / (1 + Omega^2)^2 in scaled distance: the realisation
/// x2' = -x2 + w, x1' = -x1 + x2, y = (1 - sqrt 3) x1 + sqrt 3 x2 of
/// H(s) = (1 + sqrt(3) s) / (1 + s)^2 driven by unit white noise, whose stationary
/// covariance is P = [[1/4, 1/4], [1/4, 1/2]] (so var y = 1).
#[derive(Debug, Clone, Copy)]
pub struct LateralProcess {
    x1: f64,
    x2: f64,
}

impl LateralProcess {
    /// Starts from the stationary distribution N(0, P).
    pub fn new(rng: &mut ChaCha8Rng) -> Self {
        let (n1, n2): (f64, f64) = (rng.sample(StandardNormal), rng.sample(StandardNormal));
        // Cholesky factor of P: [[1/2, 0], [1/2, 1/2]].
        LateralProcess {
            x1: 0.5 * n1,
            x2: 0.5 * n1 + 0.5 * n2,
        }
    }

    /// The current value.
    pub fn value(&self) -> f64 {
        (1.0 - 3f64.sqrt()) * self.x1 + 3f64.sqrt() * self.x2
    }

    /// Advances by `dxi` scale lengths. Phi = e^-d [[1, d], [0, 1]] and the
    /// process noise Q = P - Phi P Phi^T:
    /// q11 = 1/4 - e^-2d (1/4 + d/2 + d^2/2), q12 = 1/4 - e^-2d (1/4 + d/2), q22 = (1 - e^-2d)/2.
    pub fn step(&mut self, d: f64, rng: &mut ChaCha8Rng) {
        let (n1, n2): (f64, f64) = (rng.sample(StandardNormal), rng.sample(StandardNormal));
        let e = (-d).exp();
        let e2 = e * e;
        let one_minus_e2 = -(-2.0 * d).exp_m1();
        let q11 = (0.25 * one_minus_e2 - e2 * (0.5 * d + 0.5 * d * d)).max(0.0);
        let q12 = 0.25 * one_minus_e2 - e2 * 0.5 * d;
        let q22 = 0.5 * one_minus_e2;
        let l11 = q11.sqrt();
        let l21 = if l11 > 0.0 { q12 / l11 } else { 0.0 };
        let l22 = (q22 - l21 * l21).max(0.0).sqrt();
        let x1 = e * (self.x1 + d * self.x2) + l11 * n1;
        let x2 = e * self.x2 + l21 * n1 + l22 * n2;
        self.x1 = x1;
        self.x2 = x2;
    }
}

/// A discrete 1-cosine gust, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Gust {
    pub peak_ned_m_s: Vector3<f64>,
    pub start_msl_m: f64,
    pub length_m: f64,
}

impl Gust {
    /// Checks a case's gust; `ground_elevation_m` places it above the pad.
    pub fn from_config(g: &GustConfig, ground_elevation_m: f64) -> SdpsResult<Self> {
        const KEY: &str = "environment.turbulence.gust";
        if !(g.speed_m_s.is_finite() && (0.0..=100.0).contains(&g.speed_m_s)) {
            return Err(SdpsError::invalid(
                format!("{KEY}.speed_m_s"),
                g.speed_m_s,
                "a gust speed from 0 to 100 m/s",
            ));
        }
        crate::error::require_finite(&format!("{KEY}.from_deg"), g.from_deg)?;
        crate::error::require_finite(&format!("{KEY}.start_agl_m"), g.start_agl_m)?;
        if !(g.length_m.is_finite() && g.length_m > 0.0 && g.length_m <= 10_000.0) {
            return Err(SdpsError::invalid(
                format!("{KEY}.length_m"),
                g.length_m,
                "a gust length above 0 and up to 10000 m",
            ));
        }
        Ok(Gust {
            peak_ned_m_s: super::wind::wind_from_direction_ned(g.speed_m_s, g.from_deg),
            start_msl_m: ground_elevation_m + g.start_agl_m,
            length_m: g.length_m,
        })
    }

    /// The gust at an altitude MSL, NED m/s.
    #[inline]
    pub fn at(&self, altitude_msl_m: f64) -> Vector3<f64> {
        let x = (altitude_msl_m - self.start_msl_m) / self.length_m;
        if !(0.0..=1.0).contains(&x) {
            return Vector3::zeros();
        }
        self.peak_ned_m_s * (0.5 * (1.0 - (2.0 * std::f64::consts::PI * x).cos()))
    }
}

/// One realisation of the turbulence against altitude, on a uniform grid from the ground.
#[derive(Debug, Clone, PartialEq)]
pub struct TurbulenceField {
    pub spec: TurbulenceSpec,
    /// NED components at the nodes h_k = ground + k step, m/s.
    north_m_s: Vec<f64>,
    east_m_s: Vec<f64>,
    down_m_s: Vec<f64>,
}

impl TurbulenceField {
    /// The ChaCha8 stream of a single flight's field.
    pub fn rng_for_seed(seed: u64) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(seed)
    }

    /// Draws the field: three independent unit processes in their scaled
    /// distances, times the local intensities.
    pub fn generate(spec: TurbulenceSpec, rng: &mut ChaCha8Rng) -> Self {
        let nodes = (spec.ceiling_agl_m / FIELD_STEP_M).ceil() as usize + 1;
        let (mut north, mut east, mut down) = (
            Vec::with_capacity(nodes),
            Vec::with_capacity(nodes),
            Vec::with_capacity(nodes),
        );
        if spec.random && spec.model == TurbulenceModel::VonKarman {
            let mut pn = von_karman::LateralVonKarman::lateral(rng);
            let mut pe = von_karman::LateralVonKarman::lateral(rng);
            let mut pd = von_karman::LongitudinalVonKarman::longitudinal(rng);
            for k in 0..nodes {
                let h = k as f64 * FIELD_STEP_M;
                let p = spec.parameters_at(h);
                north.push(p.sigma_horizontal_m_s * pn.value());
                east.push(p.sigma_horizontal_m_s * pe.value());
                down.push(if spec.vertical {
                    p.sigma_vertical_m_s * pd.value()
                } else {
                    0.0
                });
                let mid = spec.parameters_at(h + 0.5 * FIELD_STEP_M);
                pn.step(FIELD_STEP_M / mid.scale_horizontal_m, rng);
                pe.step(FIELD_STEP_M / mid.scale_horizontal_m, rng);
                pd.step(FIELD_STEP_M / mid.scale_vertical_m, rng);
            }
        } else if spec.random {
            let mut pn = LateralProcess::new(rng);
            let mut pe = LateralProcess::new(rng);
            let mut pd = LongitudinalProcess::new(rng);
            for k in 0..nodes {
                let h = k as f64 * FIELD_STEP_M;
                let p = spec.parameters_at(h);
                north.push(p.sigma_horizontal_m_s * pn.value());
                east.push(p.sigma_horizontal_m_s * pe.value());
                down.push(if spec.vertical {
                    p.sigma_vertical_m_s * pd.value()
                } else {
                    0.0
                });
                // Step to the next node with the scale length at the midpoint.
                let mid = spec.parameters_at(h + 0.5 * FIELD_STEP_M);
                pn.step(FIELD_STEP_M / mid.scale_horizontal_m, rng);
                pe.step(FIELD_STEP_M / mid.scale_horizontal_m, rng);
                pd.step(FIELD_STEP_M / mid.scale_vertical_m, rng);
            }
        }
        TurbulenceField {
            spec,
            north_m_s: north,
            east_m_s: east,
            down_m_s: down,
        }
    }

    /// The turbulence at an altitude MSL, NED m/s (zero above the field and for
    /// a gust-only spec; the ground node's value below the pad).
    #[inline]
    pub fn at(&self, altitude_msl_m: f64) -> Vector3<f64> {
        let n = self.north_m_s.len();
        if n == 0 {
            return Vector3::zeros();
        }
        let s = ((altitude_msl_m - self.spec.ground_elevation_m) / FIELD_STEP_M).max(0.0);
        if s >= (n - 1) as f64 {
            return Vector3::zeros();
        }
        let i = s as usize;
        let f = s - i as f64;
        let lerp = |v: &[f64]| v[i] + f * (v[i + 1] - v[i]);
        Vector3::new(lerp(&self.north_m_s), lerp(&self.east_m_s), lerp(&self.down_m_s))
    }

    /// The field's nodes: heights above ground (m) and NED components (m/s).
    pub fn nodes(&self) -> impl Iterator<Item = (f64, Vector3<f64>)> + '_ {
        (0..self.north_m_s.len()).map(move |k| {
            (
                k as f64 * FIELD_STEP_M,
                Vector3::new(self.north_m_s[k], self.east_m_s[k], self.down_m_s[k]),
            )
        })
    }
}

/// Turbulence and a gust on top of a mean wind: what the flight sees.
#[derive(Debug, Clone, PartialEq)]
pub struct Disturbances {
    pub turbulence: Option<TurbulenceField>,
    pub gust: Option<Gust>,
}

impl Disturbances {
    /// The disturbance velocity at an altitude MSL, NED m/s.
    #[inline]
    pub fn at(&self, altitude_msl_m: f64) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        if let Some(t) = &self.turbulence {
            v += t.at(altitude_msl_m);
        }
        if let Some(g) = &self.gust {
            v += g.at(altitude_msl_m);
        }
        v
    }

    /// Draws the turbulence field again from another stream (a Monte Carlo sample's).
    pub fn redraw(&mut self, rng: &mut ChaCha8Rng) {
        if let Some(t) = self.turbulence.take() {
            self.turbulence = Some(TurbulenceField::generate(t.spec, rng));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(severity: Severity) -> TurbulenceSpec {
        TurbulenceSpec::from_config(
            &TurbulenceConfig {
                severity,
                ..Default::default()
            },
            0.0,
            0.0,
        )
        .unwrap()
    }

    #[test]
    fn low_altitude_parameters_follow_mil_f_8785c() {
        // At 100 ft with W20 = 30 kt (moderate): sigma_w = 3 kt; d = 0.177 + 0.0823 = 0.2593,
        // L_u = 100 / d^1.2 ft, sigma_u = sigma_w / d^0.4 (hand-evaluated closed forms).
        let p = spec(Severity::Moderate).parameters_at(100.0 * FT_M);
        let d: f64 = 0.2593;
        assert!((p.sigma_vertical_m_s - 3.0 * KNOT_M_S).abs() < 1e-12);
        assert!((p.sigma_horizontal_m_s - 3.0 * KNOT_M_S / d.powf(0.4)).abs() < 1e-12);
        assert!((p.scale_vertical_m - 100.0 * FT_M).abs() < 1e-12);
        assert!((p.scale_horizontal_m - 100.0 / d.powf(1.2) * FT_M).abs() < 1e-9);
        // At 1000 ft the horizontal and vertical intensities meet (d = 1): isotropic.
        let q = spec(Severity::Moderate).parameters_at(1000.0 * FT_M);
        assert!((q.sigma_horizontal_m_s - q.sigma_vertical_m_s).abs() < 1e-3 * q.sigma_vertical_m_s);
    }

    #[test]
    fn high_altitude_parameters_are_the_exceedance_table() {
        // 15000 ft, severe: 22.1 ft/s (MIL-F-8785C Fig. 7), L = 1750 ft.
        let p = spec(Severity::Severe).parameters_at(15000.0 * FT_M);
        assert!((p.sigma_horizontal_m_s - 22.1 * FT_M).abs() < 1e-12);
        assert!((p.scale_vertical_m - 1750.0 * FT_M).abs() < 1e-12);
        // Light turbulence vanishes above 45000 ft.
        assert_eq!(
            spec(Severity::Light).parameters_at(50000.0 * FT_M).sigma_vertical_m_s,
            0.0
        );
    }

    #[test]
    fn von_karman_scale_length_is_2500_ft_aloft_and_the_low_altitude_one_below() {
        // MIL-F-8785C 3.7.2.3: 2500 ft for the von Karman form above 2000 ft, 1750 ft for
        // Dryden; below 1000 ft both forms share L_w = h.
        let vk = TurbulenceSpec {
            model: TurbulenceModel::VonKarman,
            ..spec(Severity::Moderate)
        };
        assert!((vk.parameters_at(5000.0 * FT_M).scale_horizontal_m - 2500.0 * FT_M).abs() < 1e-9);
        assert!(
            (spec(Severity::Moderate).parameters_at(5000.0 * FT_M).scale_horizontal_m - 1750.0 * FT_M).abs() < 1e-9
        );
        assert_eq!(
            vk.parameters_at(300.0 * FT_M),
            spec(Severity::Moderate).parameters_at(300.0 * FT_M)
        );
    }

    #[test]
    fn gust_is_one_minus_cosine() {
        let g = Gust::from_config(
            &GustConfig {
                speed_m_s: 10.0,
                from_deg: 270.0,
                start_agl_m: 100.0,
                length_m: 50.0,
            },
            400.0,
        )
        .unwrap();
        // From the west: blows toward the east (+east). Peak at the middle, zero at the ends.
        assert!((g.at(525.0).y - 10.0).abs() < 1e-12);
        assert!(g.at(500.0).norm() < 1e-12 && g.at(550.0).norm() < 1e-12);
        assert!((g.at(512.5).y - 5.0).abs() < 1e-12);
        assert_eq!(g.at(499.0), Vector3::zeros());
    }
}
