//! The coupled hybrid motor: N2O tank + injector + fuel grain + chamber + nozzle.
//!
//! Integrated states (`HYBRID_STATE_COUNT` = 3), in this order:
//! 0. tank N2O mass, kg;
//! 1. tank internal energy, J;
//! 2. port radius, m.
//!
//! Chamber pressure is **quasi-steady** (no chamber filling dynamics): at every
//! evaluation p_c solves the mass balance
//! `mdot_ox(p_c) + mdot_f(mdot_ox) = p_c A_t / c*(O/F, p_c)`
//! on [p_min, p_tank] (the residual falls monotonically from the inflow-dominated
//! low end to -p_tank A_t/c* at p_tank, where the injector flow stops), by the
//! secant method kept inside the bracket (bisection when it leaves it), started
//! from the previous evaluation's root (a warm start: integrator stages are close
//! together). The root is converged to round-off (1e-14 relative, a few ulps),
//! so the warm start changes only the cost: the same state gives the same root
//! whatever was evaluated before it. (At a looser 1e-10 the roots' last digits
//! followed the order of evaluations, and the Rosenbrock-W integrator's
//! finite-difference Jacobian, perturbing by ~1.5e-8 relative, amplified that
//! noise into its motor columns: a flight with its history differed from the
//! same flight without by 7.5e-6 of its apogee.)
//!
//! The motor burns while the port has not burnt through, the tank pressure
//! exceeds p_min and the balance has a root above p_min, where
//! `p_min = max(p_a / 0.5645, 1 kPa)`: below p_a / ((2/(g+1))^(g/(g-1))) at
//! g = 1.2 the nozzle no longer chokes and the model's p_c A_t / c* outflow no
//! longer holds (Sutton & Biblarz, eq. 3-20). [`HybridMotor::burn_margin`] is a
//! continuous function that is positive exactly while the motor burns, for the
//! integrator's event location.
//!
//! Hot path: the tank equilibrium is warm-started from its tabulated blowdown
//! path ([`super::tank::BlowdownPath`]), the two-phase injector uses the
//! process-wide HEM table ([`super::injector::hem_table`]), and the nozzle's
//! exit Mach number comes from a per-motor table in gamma
//! ([`super::nozzle::ExitMachTable`]). Nothing allocates.
//! The chamber filling time L* c* / (R T_c)-ish is a few ms, far shorter than the
//! tank and grain time scales, so the quasi-steady assumption is standard for
//! performance codes; it cannot capture ignition transients or combustion
//! instability.
//!
//! The nozzle uses the CEA throat gamma and the delivered c* (efficiency x CEA).
//! Burn-through or a flow too weak to choke the nozzle end the burn: the motor reports zero thrust while the oxidiser keeps
//! draining through the injector into the ambient pressure (cold-flow thrust is
//! neglected). Negative thrust from a grossly over-expanded nozzle at low p_c is
//! replaced by zero.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{require_non_negative, SdpsError, SdpsResult};

use super::combustion::{CombustionInput, CombustionOutput, CombustionTable};
use super::grain::{GrainConfig, GrainInput, GrainOutput};
use super::injector::{gas_orifice_flow, hem_table, HemTable, InjectorConfig};
use super::nozzle::{ExitMachTable, NozzleConfig, NozzleInput, NozzleOutput};
use super::tank::{tank_derivatives, Tank, TankConfig, TankFill, TankOutput, TankPhase, TankState};

/// Number of integrated states of a [`HybridMotor`].
pub const HYBRID_STATE_COUNT: usize = 3;

/// Lowest chamber pressure considered, Pa (vacuum operation).
const P_FLOOR_PA: f64 = 1.0e3;

/// Critical (choking) pressure ratio p*/p_c = (2/(g+1))^(g/(g-1)) at g = 1.2.
pub const CHOKING_PRESSURE_RATIO: f64 = 0.564_473_5;

/// Relative tolerance of the chamber-pressure root.
const PC_RTOL: f64 = 1e-14;

/// Everything that defines a hybrid motor.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridMotorConfig {
    pub tank: TankConfig,
    pub fill: TankFill,
    pub injector: InjectorConfig,
    pub grain: GrainConfig,
    /// Combustion table name, e.g. "paraffin/n2o" ([`CombustionTable::by_name`]).
    pub propellant: String,
    /// Delivered / ideal c*, in (0, 1].
    pub c_star_efficiency: f64,
    pub nozzle: NozzleConfig,
}

/// A validated hybrid motor with its filled tank.
#[derive(Debug)]
pub struct HybridMotor {
    pub config: HybridMotorConfig,
    pub tank: Tank,
    pub table: &'static CombustionTable,
    hem: &'static HemTable,
    exit_mach: ExitMachTable,
    /// Last chamber-pressure root, Pa, and the residual's slope there, kg/(s Pa)
    /// (f64 bits): the warm start.
    warm_pc: AtomicU64,
    warm_slope: AtomicU64,
}

impl Clone for HybridMotor {
    fn clone(&self) -> Self {
        HybridMotor {
            config: self.config.clone(),
            tank: self.tank.clone(),
            table: self.table,
            hem: self.hem,
            exit_mach: self.exit_mach.clone(),
            warm_pc: AtomicU64::new(self.warm_pc.load(Ordering::Relaxed)),
            warm_slope: AtomicU64::new(self.warm_slope.load(Ordering::Relaxed)),
        }
    }
}

/// Everything computed at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridOutput {
    pub thrust_n: f64,
    pub chamber_pressure_pa: f64,
    pub oxidizer_mass_flow_kg_s: f64,
    pub fuel_mass_flow_kg_s: f64,
    /// Total mass leaving the motor, kg/s (oxidiser + fuel).
    pub mass_flow_kg_s: f64,
    /// O/F (+inf with no fuel flow).
    pub o_f: f64,
    pub oxidizer_mass_kg: f64,
    pub fuel_mass_kg: f64,
    /// Oxidiser + fuel on board, kg.
    pub propellant_mass_kg: f64,
    /// True while combustion produces thrust.
    pub burning: bool,
    pub tank: TankOutput,
    /// d/dt of the tank's liquid and vapour masses, kg/s, and of the liquid density, kg/(m^3 s).
    pub liquid_mass_rate_kg_s: f64,
    pub vapour_mass_rate_kg_s: f64,
    pub liquid_density_rate_kg_m3_s: f64,
    pub grain: GrainOutput,
    /// Present while burning.
    pub combustion: Option<CombustionOutput>,
    /// Present while burning.
    pub nozzle: Option<NozzleOutput>,
    /// d/dt of [tank mass, tank internal energy, port radius].
    pub state_derivatives: [f64; HYBRID_STATE_COUNT],
}

/// One residual of the chamber mass balance and what it computed.
type Balance = (f64, f64, GrainOutput, CombustionOutput);

impl HybridMotor {
    /// Validates the configuration, fills the tank and precomputes its liquid runout.
    pub fn new(config: HybridMotorConfig) -> SdpsResult<Self> {
        config.tank.validate()?;
        config.injector.validate()?;
        config.grain.validate()?;
        config.nozzle.validate()?;
        config.grain.check_throat(config.nozzle.throat_area_m2)?;
        let eta = config.c_star_efficiency;
        if !(eta.is_finite() && eta > 0.0 && eta <= 1.0) {
            return Err(SdpsError::invalid("motor.c_star_efficiency", eta, "a number in (0, 1]"));
        }
        let table = CombustionTable::by_name(&config.propellant)?;
        let tank = Tank::new(config.tank, config.fill)?;
        let exit_mach = ExitMachTable::new(config.nozzle.exit_area_m2 / config.nozzle.throat_area_m2)?;
        Ok(HybridMotor {
            config,
            tank,
            table,
            hem: hem_table(),
            exit_mach,
            warm_pc: AtomicU64::new(f64::NAN.to_bits()),
            warm_slope: AtomicU64::new(f64::NAN.to_bits()),
        })
    }

    /// Initial [tank mass, tank internal energy, port radius].
    pub fn initial_state(&self) -> [f64; HYBRID_STATE_COUNT] {
        [
            self.tank.initial_state.n2o_mass_kg,
            self.tank.initial_state.internal_energy_j,
            self.config.grain.initial_port_radius_m,
        ]
    }

    /// Total propellant at ignition, kg.
    pub fn initial_propellant_mass_kg(&self) -> f64 {
        self.tank.initial_state.n2o_mass_kg + self.config.grain.fuel_mass_kg(self.config.grain.initial_port_radius_m)
    }

    /// Lowest chamber pressure at which the nozzle still chokes, Pa.
    #[inline]
    pub fn minimum_chamber_pressure_pa(&self, ambient_pressure_pa: f64) -> f64 {
        (ambient_pressure_pa / CHOKING_PRESSURE_RATIO).max(P_FLOOR_PA)
    }

    /// Oxidiser flow into `p2` from the tank state `tank`.
    #[inline]
    fn oxidizer_flow(&self, tank: &TankOutput, p2: f64) -> f64 {
        match tank.phase {
            TankPhase::TwoPhase => self.config.injector.saturated_liquid_flow(
                self.hem,
                tank.temperature_k,
                tank.pressure_pa,
                tank.liquid_density_kg_m3,
                p2,
            ),
            TankPhase::VapourOnly => {
                let cda = self.config.injector.discharge_coefficient * self.config.injector.area_m2;
                gas_orifice_flow(
                    cda,
                    tank.pressure_pa,
                    tank.vapour_density_kg_m3,
                    self.config.tank.vapour_gamma,
                    p2,
                )
                .0
            }
        }
    }

    /// Residual of the chamber mass balance at `pc`.
    #[inline]
    fn balance(&self, tank: &TankOutput, port_radius_m: f64, pc: f64) -> SdpsResult<Balance> {
        let mdot_ox = self.oxidizer_flow(tank, pc);
        let grain = self.config.grain.evaluate(&GrainInput {
            port_radius_m,
            oxidizer_mass_flow_kg_s: mdot_ox,
        })?;
        let of = if grain.fuel_mass_flow_kg_s > 0.0 {
            grain.o_f
        } else {
            1e3
        };
        let comb = self.table.lookup(&CombustionInput {
            o_f: of,
            chamber_pressure_pa: pc,
            c_star_efficiency: self.config.c_star_efficiency,
        })?;
        let r = mdot_ox + grain.fuel_mass_flow_kg_s - pc * self.config.nozzle.throat_area_m2 / comb.c_star_m_s;
        Ok((r, mdot_ox, grain, comb))
    }

    /// The root of the balance on (lo, hi), or None when the motor does not burn
    /// (no root above `lo`). The residual is negative at `hi` = p_tank and
    /// falls with p_c. Newton's step with the previous root's slope from the
    /// previous root, then secant steps kept inside the bracket; the sign at
    /// `lo` is only evaluated when the search needs it.
    fn solve_chamber(&self, tank: &TankOutput, r_port: f64, lo: f64, hi: f64) -> SdpsResult<Option<(f64, Balance)>> {
        let warm = f64::from_bits(self.warm_pc.load(Ordering::Relaxed));
        let slope = f64::from_bits(self.warm_slope.load(Ordering::Relaxed));
        let x0 = if warm > lo && warm < hi { warm } else { 0.5 * (lo + hi) };
        let (mut a, mut b) = (lo, hi);
        // Whether a point with a positive residual is known (then a root is bracketed).
        let mut a_known = false;
        let e0 = self.balance(tank, r_port, x0)?;
        if e0.0 > 0.0 {
            a = x0;
            a_known = true;
        } else {
            b = x0;
        }
        let newton_ok = slope.is_finite() && slope < 0.0;
        if newton_ok && (e0.0 / slope).abs() <= PC_RTOL * x0 && a_known {
            return Ok(Some((x0, e0)));
        }
        let mut x = if newton_ok {
            x0 - e0.0 / slope
        } else if a_known {
            x0 * (1.0 + 1e-4)
        } else {
            x0 * (1.0 - 1e-4)
        };
        let (mut x_prev, mut e_prev) = (x0, e0);
        for _ in 0..100 {
            if !(x > a && x < b) {
                if !a_known {
                    if self.balance(tank, r_port, lo)?.0 <= 0.0 {
                        return Ok(None);
                    }
                    a_known = true;
                }
                x = 0.5 * (a + b);
            }
            let e = self.balance(tank, r_port, x)?;
            if e.0 > 0.0 {
                a = x;
                a_known = true;
            } else {
                b = x;
            }
            let s = (e.0 - e_prev.0) / (x - x_prev);
            let next = if s.is_finite() && s != 0.0 {
                x - e.0 / s
            } else {
                0.5 * (a + b)
            };
            if e.0 == 0.0 || (next - x).abs() <= PC_RTOL * x || (b - a) <= PC_RTOL * x {
                if !a_known && self.balance(tank, r_port, lo)?.0 <= 0.0 {
                    return Ok(None);
                }
                self.warm_pc.store(x.to_bits(), Ordering::Relaxed);
                if s.is_finite() && s < 0.0 {
                    self.warm_slope.store(s.to_bits(), Ordering::Relaxed);
                }
                return Ok(Some((x, e)));
            }
            (x_prev, e_prev) = (x, e);
            x = next;
        }
        Err(SdpsError::Simulation(format!(
            "hybrid motor: the chamber pressure did not converge in [{lo:.0}, {hi:.0}] Pa"
        )))
    }

    /// Positive exactly while the motor burns at `state` and ambient pressure
    /// `ambient_pressure_pa`; continuous, for event location: the minimum of the
    /// web left (fraction of the outer radius), the tank pressure margin over
    /// p_min (fraction of p_tank) and the balance residual at p_min (fraction of
    /// p_tank A_t / 1000 m/s).
    pub fn burn_margin(&self, state: &[f64], ambient_pressure_pa: f64) -> SdpsResult<f64> {
        let (tank, port_radius) = self.tank_and_port(state)?;
        let g = &self.config.grain;
        let web = (g.outer_radius_m - port_radius) / g.outer_radius_m;
        let p_min = self.minimum_chamber_pressure_pa(ambient_pressure_pa);
        let p_tank = tank.pressure_pa;
        let pressure = (p_tank - p_min) / p_tank;
        if web <= 0.0 || pressure <= 0.0 {
            return Ok(web.min(pressure));
        }
        let scale = p_tank * self.config.nozzle.throat_area_m2 / 1000.0;
        let flow = self.balance(&tank, port_radius, p_min)?.0 / scale;
        Ok(web.min(pressure).min(flow))
    }

    fn tank_and_port(&self, state: &[f64]) -> SdpsResult<(TankOutput, f64)> {
        if state.len() < HYBRID_STATE_COUNT {
            return Err(SdpsError::invalid(
                "motor.state",
                state.len(),
                format!("{HYBRID_STATE_COUNT} states"),
            ));
        }
        let tank = self.tank.evaluate(&TankState {
            n2o_mass_kg: state[0],
            internal_energy_j: state[1],
        })?;
        Ok((tank, state[2]))
    }

    /// Thrust, flows and state derivatives at time `t_s` (the model is autonomous;
    /// `t_s` is accepted for the integrator's interface). `state` holds at least
    /// the motor's three states (more are ignored).
    pub fn evaluate(&self, _t_s: f64, state: &[f64], ambient_pressure_pa: f64) -> SdpsResult<HybridOutput> {
        let pa = require_non_negative("ambient_pressure_pa", ambient_pressure_pa)?;
        let (tank, port_radius) = self.tank_and_port(state)?;
        let grain_cfg = &self.config.grain;
        let p_min = self.minimum_chamber_pressure_pa(pa);
        let p_tank = tank.pressure_pa;
        let burned_through = port_radius >= grain_cfg.outer_radius_m;
        let solved = if !burned_through && p_tank > p_min {
            self.solve_chamber(&tank, port_radius, p_min, p_tank)?
        } else {
            None
        };

        let h_out = tank.outflow_enthalpy_j_kg;
        let oxidizer_mass_kg = tank.liquid_mass_kg + tank.vapour_mass_kg;
        let (mut out, mdot_ox) = match solved {
            Some((pc, (_, mdot_ox, grain, comb))) => {
                let input = NozzleInput {
                    chamber_pressure_pa: pc,
                    ambient_pressure_pa: pa,
                    gamma: comb.gamma_throat,
                    c_star_m_s: comb.c_star_m_s,
                };
                let nozzle = self
                    .config
                    .nozzle
                    .evaluate_at_mach(&input, self.exit_mach.mach(comb.gamma_throat));
                let d_tank = tank_derivatives(mdot_ox, h_out);
                let mdot_f = grain.fuel_mass_flow_kg_s;
                let out = HybridOutput {
                    thrust_n: nozzle.thrust_n.max(0.0),
                    chamber_pressure_pa: pc,
                    oxidizer_mass_flow_kg_s: mdot_ox,
                    fuel_mass_flow_kg_s: mdot_f,
                    mass_flow_kg_s: mdot_ox + mdot_f,
                    o_f: grain.o_f,
                    oxidizer_mass_kg,
                    fuel_mass_kg: grain.fuel_mass_kg,
                    propellant_mass_kg: oxidizer_mass_kg + grain.fuel_mass_kg,
                    burning: true,
                    tank,
                    liquid_mass_rate_kg_s: 0.0,
                    vapour_mass_rate_kg_s: 0.0,
                    liquid_density_rate_kg_m3_s: 0.0,
                    grain,
                    combustion: Some(comb),
                    nozzle: Some(nozzle),
                    state_derivatives: [
                        d_tank.n2o_mass_kg_s,
                        d_tank.internal_energy_w,
                        grain.port_radius_rate_m_s,
                    ],
                };
                (out, mdot_ox)
            }
            None => {
                // No combustion: oxidiser drains to ambient, no regression, no thrust.
                let mdot_ox = if p_tank > pa {
                    self.oxidizer_flow(&tank, pa)
                } else {
                    0.0
                };
                let grain = grain_cfg.evaluate(&GrainInput {
                    port_radius_m: port_radius,
                    oxidizer_mass_flow_kg_s: mdot_ox,
                })?;
                let d_tank = tank_derivatives(mdot_ox, h_out);
                let fuel = grain.fuel_mass_kg;
                let out = HybridOutput {
                    thrust_n: 0.0,
                    chamber_pressure_pa: pa,
                    oxidizer_mass_flow_kg_s: mdot_ox,
                    fuel_mass_flow_kg_s: 0.0,
                    mass_flow_kg_s: mdot_ox,
                    o_f: f64::INFINITY,
                    oxidizer_mass_kg,
                    fuel_mass_kg: fuel,
                    propellant_mass_kg: oxidizer_mass_kg + fuel,
                    burning: false,
                    tank,
                    liquid_mass_rate_kg_s: 0.0,
                    vapour_mass_rate_kg_s: 0.0,
                    liquid_density_rate_kg_m3_s: 0.0,
                    grain: GrainOutput {
                        port_radius_rate_m_s: 0.0,
                        fuel_mass_flow_kg_s: 0.0,
                        o_f: f64::INFINITY,
                        ..grain
                    },
                    combustion: None,
                    nozzle: None,
                    state_derivatives: [d_tank.n2o_mass_kg_s, d_tank.internal_energy_w, 0.0],
                };
                (out, mdot_ox)
            }
        };
        // Phase masses change along the tabulated path while liquid drains.
        let dm = -mdot_ox;
        if tank.phase == TankPhase::TwoPhase {
            let (dml, drho) = self.tank.path.liquid_slopes(self.tank.path.locate(state[0]));
            out.liquid_mass_rate_kg_s = dml * dm;
            out.vapour_mass_rate_kg_s = dm - dml * dm;
            out.liquid_density_rate_kg_m3_s = drho * dm;
        } else {
            out.vapour_mass_rate_kg_s = dm;
        }
        Ok(out)
    }
}
