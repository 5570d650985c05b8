//! Injector mass flow for self-pressurised N2O.
//!
//! Liquid (two-phase tank) upstream, after Dyer et al., "Modeling feed system
//! flow physics for self-pressurizing propellants", AIAA 2007-5702, and
//! Solomon, "Engineering model to calculate mass flow rate of a two-phase
//! saturated fluid through an injector orifice", Utah State Univ. (2011):
//!
//! - **SPI** (single-phase incompressible): `mdot = Cd A sqrt(2 rho_l (p1 - p2))`.
//! - **HEM** (homogeneous equilibrium, isentropic flash): `mdot = Cd A rho_2
//!   sqrt(2 (h1 - h2))`, with the downstream state at p2 on the saturation line
//!   at the upstream entropy, `x2 = (s1 - s_l2)/(s_v2 - s_l2)`. Properties from the
//!   ESDU 91022 correlations ([`super::n2o`]); s from the Gibbs relation. The HEM
//!   flux has a maximum over p2 (critical flow): below the critical downstream
//!   pressure the flow is choked at that maximum (found by golden-section search).
//! - **Dyer** non-equilibrium: `kappa = sqrt((p1 - p2)/(p_v - p2))` with p_v the
//!   vapour pressure at the upstream temperature, `mdot = Cd A [kappa/(1+kappa)
//!   G_SPI + 1/(1+kappa) G_HEM]`. For a saturated upstream (p1 = p_v) kappa = 1.
//!
//! Vapour upstream (after liquid runout): isentropic ideal-gas orifice flow,
//! choked when `p2/p1 <= (2/(gamma+1))^(gamma/(gamma-1))`:
//! choked `mdot = Cd A sqrt(gamma rho1 p1 (2/(gamma+1))^((gamma+1)/(gamma-1)))`,
//! otherwise `mdot = Cd A sqrt(2 rho1 p1 gamma/(gamma-1) [r^(2/gamma) - r^((gamma+1)/gamma)])`, r = p2/p1.
//!
//! Reverse flow (p2 >= p1) is not modelled: the flow is zero (check valve).
//!
//! Fast path for the coupled motor ([`InjectorConfig::saturated_liquid_flow`]):
//! a two-phase tank delivers *saturated* liquid (p1 = p_sat(T1), so Dyer's kappa
//! is 1), and the HEM flux then depends on (T1, p2/p1) alone. [`hem_table`]
//! tabulates it once per process (T1 from 183 K every 0.5 K, p2/p1 every 0.005;
//! the critical-flow limit is the running maximum of the unchoked flux from
//! p2/p1 = 1 downward, which is where the exact search finds it), as the ratio
//! G_HEM / sqrt(2 rho_l (p1 - p2)), which is smooth and tends to 1 as p2 -> p1;
//! lookups interpolate it bilinearly. The table reproduces [`hem_flux`] to
//! 2e-5 relative from 245 to 303 K (tests/suite/propulsion_models.rs).

use std::sync::OnceLock;

use crate::error::{require_non_negative, require_positive, SdpsError, SdpsResult};

use super::n2o;

/// Which two-phase model to use for a liquid upstream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InjectorModel {
    Spi,
    Hem,
    Dyer,
}

impl InjectorModel {
    /// "spi", "hem" or "dyer" (case-insensitive).
    pub fn from_name(name: &str) -> SdpsResult<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "spi" => Ok(InjectorModel::Spi),
            "hem" => Ok(InjectorModel::Hem),
            "dyer" | "nhne" => Ok(InjectorModel::Dyer),
            _ => Err(SdpsError::invalid(
                "injector.model",
                name,
                "one of \"spi\", \"hem\", \"dyer\"",
            )),
        }
    }
}

/// Orifice plate: model, discharge coefficient and total orifice area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InjectorConfig {
    pub model: InjectorModel,
    /// Discharge coefficient, 0 < Cd <= 1.
    pub discharge_coefficient: f64,
    /// Total geometric orifice area, m^2.
    pub area_m2: f64,
}

/// The fluid upstream of the injector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InjectorUpstream {
    /// Liquid at `temperature_k` (saturated or subcooled) under `pressure_pa` (>= p_sat(T)).
    Liquid { temperature_k: f64, pressure_pa: f64 },
    /// Gas (vapour-only tank).
    Gas {
        pressure_pa: f64,
        density_kg_m3: f64,
        gamma: f64,
    },
}

/// Inputs of one injector evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InjectorInput {
    pub upstream: InjectorUpstream,
    /// Pressure downstream of the orifice (chamber), Pa.
    pub downstream_pressure_pa: f64,
}

/// Result of one injector evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InjectorOutput {
    /// Mass flow of the chosen model, kg/s.
    pub mass_flow_kg_s: f64,
    /// SPI mass flow, kg/s (NaN for a gas upstream).
    pub spi_mass_flow_kg_s: f64,
    /// HEM mass flow, kg/s (NaN for a gas upstream).
    pub hem_mass_flow_kg_s: f64,
    /// Dyer's kappa (NaN unless the Dyer model is used; +inf for a subcooled upstream with p_v <= p2).
    pub kappa: f64,
    /// True when the HEM flux (liquid) or the gas flow is at its critical (choked) value.
    pub choked: bool,
}

impl InjectorConfig {
    /// Checks Cd in (0, 1] and area > 0.
    pub fn validate(&self) -> SdpsResult<()> {
        require_positive("injector.area_m2", self.area_m2)?;
        let cd = self.discharge_coefficient;
        if !(cd.is_finite() && cd > 0.0 && cd <= 1.0) {
            return Err(SdpsError::invalid(
                "injector.discharge_coefficient",
                cd,
                "a number in (0, 1]",
            ));
        }
        Ok(())
    }

    /// Mass flow through the injector.
    pub fn evaluate(&self, input: &InjectorInput) -> SdpsResult<InjectorOutput> {
        self.validate()?;
        let p2 = require_non_negative("injector.downstream_pressure_pa", input.downstream_pressure_pa)?;
        let cda = self.discharge_coefficient * self.area_m2;
        match input.upstream {
            InjectorUpstream::Liquid {
                temperature_k,
                pressure_pa,
            } => {
                let t1 = n2o::check_temperature("injector.upstream_temperature_k", temperature_k)?;
                let p1 = require_positive("injector.upstream_pressure_pa", pressure_pa)?;
                let pv = n2o::vapour_pressure_unchecked(t1);
                if p1 < pv * (1.0 - 1e-9) {
                    return Err(SdpsError::invalid(
                        "injector.upstream_pressure_pa",
                        p1,
                        format!("a pressure >= the vapour pressure {pv:.0} Pa at {t1} K (liquid upstream)"),
                    ));
                }
                let p1 = p1.max(pv);
                if p2 >= p1 {
                    return Ok(InjectorOutput {
                        mass_flow_kg_s: 0.0,
                        spi_mass_flow_kg_s: 0.0,
                        hem_mass_flow_kg_s: 0.0,
                        kappa: if self.model == InjectorModel::Dyer {
                            0.0
                        } else {
                            f64::NAN
                        },
                        choked: false,
                    });
                }
                let rho_l = n2o::liquid_density_unchecked(t1);
                let spi = cda * (2.0 * rho_l * (p1 - p2)).sqrt();
                let need_hem = self.model != InjectorModel::Spi;
                let (g_hem, choked) = if need_hem {
                    hem_flux(t1, p1, p2)
                } else {
                    (f64::NAN, false)
                };
                let hem = cda * g_hem;
                let (mdot, kappa) = match self.model {
                    InjectorModel::Spi => (spi, f64::NAN),
                    InjectorModel::Hem => (hem, f64::NAN),
                    InjectorModel::Dyer => {
                        if pv <= p2 {
                            (spi, f64::INFINITY)
                        } else {
                            let k = ((p1 - p2) / (pv - p2)).sqrt();
                            (k / (1.0 + k) * spi + 1.0 / (1.0 + k) * hem, k)
                        }
                    }
                };
                Ok(InjectorOutput {
                    mass_flow_kg_s: mdot,
                    spi_mass_flow_kg_s: spi,
                    hem_mass_flow_kg_s: hem,
                    kappa,
                    choked: choked && self.model != InjectorModel::Spi,
                })
            }
            InjectorUpstream::Gas {
                pressure_pa,
                density_kg_m3,
                gamma,
            } => {
                let p1 = require_positive("injector.upstream_pressure_pa", pressure_pa)?;
                let rho1 = require_positive("injector.upstream_density_kg_m3", density_kg_m3)?;
                if !(gamma > 1.0 && gamma < 2.0) {
                    return Err(SdpsError::invalid(
                        "injector.gamma",
                        gamma,
                        "a ratio of specific heats between 1 and 2",
                    ));
                }
                let (mdot, choked) = gas_orifice_flow(cda, p1, rho1, gamma, p2);
                Ok(InjectorOutput {
                    mass_flow_kg_s: mdot,
                    spi_mass_flow_kg_s: f64::NAN,
                    hem_mass_flow_kg_s: f64::NAN,
                    kappa: f64::NAN,
                    choked,
                })
            }
        }
    }
}

/// Isentropic ideal-gas orifice flow, kg/s, and whether it is choked.
pub fn gas_orifice_flow(cda_m2: f64, p1: f64, rho1: f64, gamma: f64, p2: f64) -> (f64, bool) {
    if p2 >= p1 {
        return (0.0, false);
    }
    let g = gamma;
    let r_crit = (2.0 / (g + 1.0)).powf(g / (g - 1.0));
    let r = p2 / p1;
    if r <= r_crit {
        let mdot = cda_m2 * (g * rho1 * p1 * (2.0 / (g + 1.0)).powf((g + 1.0) / (g - 1.0))).sqrt();
        (mdot, true)
    } else {
        let term = r.powf(2.0 / g) - r.powf((g + 1.0) / g);
        (cda_m2 * (2.0 * rho1 * p1 * g / (g - 1.0) * term.max(0.0)).sqrt(), false)
    }
}

/// HEM mass flux, kg/(m^2 s), for an isentropic flash from liquid at (t1, p1) to p2.
fn hem_flux_at(h1: f64, s1: f64, p2: f64) -> f64 {
    let t2 = n2o::saturation_temperature_unchecked(p2);
    let sl = n2o::liquid_entropy_unchecked(t2);
    let hl = n2o::liquid_enthalpy_unchecked(t2);
    let hv = n2o::vapour_enthalpy_unchecked(t2);
    let sv = sl + (hv - hl) / t2;
    let x = ((s1 - sl) / (sv - sl)).clamp(0.0, 1.0);
    let h2 = hl + x * (hv - hl);
    let v2 = (1.0 - x) / n2o::liquid_density_unchecked(t2) + x / n2o::vapour_density_unchecked(t2);
    let dh = (h1 - h2).max(0.0);
    (2.0 * dh).sqrt() / v2
}

/// HEM flux with critical-flow limit: (flux, choked).
///
/// Upstream liquid at t1 under p1 >= p_sat(t1): h1 = h_l(t1) + (p1 - p_sat)/rho_l
/// (isentropic compression of an incompressible liquid), s1 = s_l(t1).
pub fn hem_flux(t1: f64, p1: f64, p2: f64) -> (f64, bool) {
    let pv = n2o::vapour_pressure_unchecked(t1);
    let rho_l = n2o::liquid_density_unchecked(t1);
    let h1 = n2o::liquid_enthalpy_unchecked(t1) + (p1 - pv).max(0.0) / rho_l;
    let s1 = n2o::liquid_entropy_unchecked(t1);
    let p_floor = n2o::vapour_pressure_unchecked(n2o::T_MIN_K) * 1.0001;
    // The flash starts at p_v: between p_v and p1 the liquid only loses pressure
    // energy; flux for p2 in (p_v, p1) uses the subcooled branch.
    let flux = |p: f64| -> f64 {
        if p >= pv {
            rho_l * (2.0 * (h1 - n2o::liquid_enthalpy_unchecked(t1) - (p - pv) / rho_l).max(0.0)).sqrt()
        } else {
            hem_flux_at(h1, s1, p.max(p_floor))
        }
    };
    let p2c = p2.max(p_floor);
    // Unimodal in p2: if the flux still rises when p2 decreases slightly, the flow is not choked.
    let dp = 1e-4 * p1;
    if p2c + dp >= p1 || flux(p2c) > flux(p2c + dp) {
        return (flux(p2c), false);
    }
    // Golden-section search for the maximum flux on [p2, p1].
    let (mut a, mut b) = (p2c, p1);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - phi * (b - a);
    let mut d = a + phi * (b - a);
    let (mut fc, mut fd) = (flux(c), flux(d));
    for _ in 0..40 {
        if (b - a) < 1e-6 * p1 {
            break;
        }
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - phi * (b - a);
            fc = flux(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + phi * (b - a);
            fd = flux(d);
        }
    }
    (fc.max(fd), true)
}

const HEM_T0_K: f64 = n2o::T_MIN_K;
const HEM_DT_K: f64 = 0.5;
const HEM_NT: usize = 254; // 183 .. 309.5 K
const HEM_NR: usize = 201; // p2/p1 = 0, 0.005, .., 1

/// HEM flux of saturated N2O liquid vs (T1, p2/p1); see the module notes.
#[derive(Debug, Clone, PartialEq)]
pub struct HemTable {
    /// G_HEM / sqrt(2 rho_l p1 (1 - r)), row-major [T index][r index].
    ratio: Vec<f64>,
    /// Pressure ratio below which the flow is choked, per T node.
    critical_ratio: Vec<f64>,
}

/// The process-wide HEM table (built on first use, about 50 ms).
pub fn hem_table() -> &'static HemTable {
    static TABLE: OnceLock<HemTable> = OnceLock::new();
    TABLE.get_or_init(HemTable::build)
}

impl HemTable {
    fn build() -> Self {
        let mut ratio = vec![1.0; HEM_NT * HEM_NR];
        let mut critical_ratio = vec![0.0; HEM_NT];
        let dr = 1.0 / (HEM_NR - 1) as f64;
        let p_floor = n2o::vapour_pressure_unchecked(n2o::T_MIN_K) * 1.0001;
        for it in 0..HEM_NT {
            let t1 = (HEM_T0_K + it as f64 * HEM_DT_K).min(n2o::T_CRIT_K - 0.05);
            let p1 = n2o::vapour_pressure_unchecked(t1);
            let rho_l = n2o::liquid_density_unchecked(t1);
            let h1 = n2o::liquid_enthalpy_unchecked(t1);
            let s1 = n2o::liquid_entropy_unchecked(t1);
            let row = &mut ratio[it * HEM_NR..(it + 1) * HEM_NR];
            let mut g_max = 0.0f64;
            let mut r_crit = 0.0;
            for ir in (0..HEM_NR - 1).rev() {
                let r = ir as f64 * dr;
                let g = hem_flux_at(h1, s1, (r * p1).max(p_floor));
                if g >= g_max {
                    g_max = g;
                    r_crit = r;
                }
                row[ir] = g_max / (2.0 * rho_l * p1 * (1.0 - r)).sqrt();
            }
            row[HEM_NR - 1] = 1.0;
            critical_ratio[it] = r_crit;
        }
        HemTable { ratio, critical_ratio }
    }

    /// HEM mass flux, kg/(m^2 s), of saturated liquid at `t1` (p1 = p_sat(t1),
    /// liquid density `rho_l`) into `p2` < p1; and whether it is choked.
    #[inline]
    pub fn flux(&self, t1: f64, p1: f64, rho_l: f64, p2: f64) -> (f64, bool) {
        if p2 >= p1 {
            return (0.0, false);
        }
        let r = (p2 / p1).max(0.0);
        let ut = ((t1 - HEM_T0_K) / HEM_DT_K).clamp(0.0, (HEM_NT - 1) as f64);
        let it = (ut as usize).min(HEM_NT - 2);
        let ft = ut - it as f64;
        let ur = r * (HEM_NR - 1) as f64;
        let ir = (ur as usize).min(HEM_NR - 2);
        let fr = ur - ir as f64;
        let q = &self.ratio;
        let (a, b) = (it * HEM_NR + ir, (it + 1) * HEM_NR + ir);
        let lo = q[a] + fr * (q[a + 1] - q[a]);
        let hi = q[b] + fr * (q[b + 1] - q[b]);
        let phi = lo + ft * (hi - lo);
        let rc = self.critical_ratio[it] + ft * (self.critical_ratio[it + 1] - self.critical_ratio[it]);
        (phi * (2.0 * rho_l * (p1 - p2)).sqrt(), r < rc)
    }
}

impl InjectorConfig {
    /// Mass flow from saturated liquid (a two-phase tank: p1 = p_sat(t1), liquid
    /// density `rho_l`) into `p2`, with the tabulated HEM flux. The same models
    /// as [`InjectorConfig::evaluate`] (Dyer with kappa = 1), without its checks:
    /// for the motor's hot path after one validation.
    #[inline]
    pub fn saturated_liquid_flow(&self, table: &HemTable, t1: f64, p1: f64, rho_l: f64, p2: f64) -> f64 {
        if p2 >= p1 {
            return 0.0;
        }
        let cda = self.discharge_coefficient * self.area_m2;
        let spi = || cda * (2.0 * rho_l * (p1 - p2)).sqrt();
        let hem = || cda * table.flux(t1, p1, rho_l, p2).0;
        match self.model {
            InjectorModel::Spi => spi(),
            InjectorModel::Hem => hem(),
            InjectorModel::Dyer => 0.5 * (spi() + hem()),
        }
    }
}
