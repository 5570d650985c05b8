//! Propulsion models against independent references.
//!
//! - Nozzle: the gamma = 1.2 isentropic-flow values (Me, eps, CF at optimum
//!   expansion) of the classic textbook example (Sutton & Biblarz), recomputed
//!   from the closed-form relations.
//! - N2O: ../shared/validation/reference-values.md section 4 (ESDU 91022 column
//!   and CoolProp 8.1.0 column).
//! - CEA table: reference-values.md section 5 (rocketcea 1.2.3, 30 bar).
//! - Grain: closed-form port radius for constant oxidiser flow.
//! - Curves: real motor files in ../shared/validation/ (read in place, never
//!   copied; skipped with a message when absent).

use std::path::PathBuf;

use sdps_core::propulsion::combustion::{CombustionInput, CombustionTable};
use sdps_core::propulsion::curve::{self, ThrustCurve};
use sdps_core::propulsion::grain::{self, GrainConfig, GrainInput, RegressionLaw};
use sdps_core::propulsion::hybrid::{HybridMotor, HybridMotorConfig};
use sdps_core::propulsion::injector::{InjectorConfig, InjectorInput, InjectorModel, InjectorUpstream};
use sdps_core::propulsion::n2o;
use sdps_core::propulsion::nozzle::{self, NozzleConfig, NozzleInput};
use sdps_core::propulsion::tank::{tank_derivatives, Tank, TankConfig, TankFill, TankPhase, TankState};
use sdps_core::SdpsError;

const G0: f64 = 9.80665;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn field_of(e: &SdpsError) -> String {
    match e {
        SdpsError::InvalidValue { field, .. } => field.clone(),
        other => format!("{other}"),
    }
}

/// One classical Runge-Kutta step.
fn rk4<const N: usize>(y: [f64; N], dt: f64, f: impl Fn(&[f64; N]) -> [f64; N]) -> [f64; N] {
    let add = |a: &[f64; N], k: &[f64; N], h: f64| std::array::from_fn(|i| a[i] + h * k[i]);
    let k1 = f(&y);
    let k2 = f(&add(&y, &k1, 0.5 * dt));
    let k3 = f(&add(&y, &k2, 0.5 * dt));
    let k4 = f(&add(&y, &k3, dt));
    std::array::from_fn(|i| y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

fn validation_dir(sub: &str) -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/validation")
        .join(sub);
    if dir.exists() {
        Some(dir)
    } else {
        eprintln!(
            "SKIPPED: {} not found (../shared/validation/ from the project root)",
            dir.display()
        );
        None
    }
}

// ---------------------------------------------------------------- nozzle

fn noz(pc: f64, pa: f64, gamma: f64, c_star: f64) -> NozzleInput {
    NozzleInput {
        chamber_pressure_pa: pc,
        ambient_pressure_pa: pa,
        gamma,
        c_star_m_s: c_star,
    }
}

fn cea(t: &CombustionTable, o_f: f64, pc: f64, eta: f64) -> sdps_core::propulsion::CombustionOutput {
    let input = CombustionInput {
        o_f,
        chamber_pressure_pa: pc,
        c_star_efficiency: eta,
    };
    t.lookup(&input).unwrap()
}

fn grain_at(g: &GrainConfig, r: f64, mdot_ox: f64) -> sdps_core::propulsion::GrainOutput {
    let input = GrainInput {
        port_radius_m: r,
        oxidizer_mass_flow_kg_s: mdot_ox,
    };
    g.evaluate(&input).unwrap()
}

fn nozzle_cfg(eps: f64) -> NozzleConfig {
    NozzleConfig {
        throat_area_m2: 1.0e-3,
        exit_area_m2: eps * 1.0e-3,
        divergence_half_angle_rad: 0.0,
    }
}

#[test]
fn nozzle_matches_gamma_1_2_reference() {
    // gamma 1.2, pc/pe = 29.608 -> Me = 2.7548, eps = 4.7978, CF (p_e = p_a) = 1.4757.
    // The reference values carry 5 significant digits: tolerance 1e-4 relative.
    let g = 1.2;
    let me = nozzle::exit_mach_from_area_ratio(4.7978, g).unwrap();
    assert!(rel(me, 2.7548) < 1e-4, "Me = {me}");
    assert!(rel(nozzle::area_ratio_from_mach(2.7548, g), 4.7978) < 1e-4);
    let pc = 3.0e6;
    let cfg = nozzle_cfg(4.7978);
    let pe = pc / 29.608;
    let out = cfg.evaluate(&noz(pc, pe, g, 1500.0)).unwrap();
    assert!(rel(out.exit_pressure_pa, pe) < 2e-4, "pe = {}", out.exit_pressure_pa);
    assert!(
        rel(out.thrust_coefficient, 1.4757) < 1e-4,
        "CF = {}",
        out.thrust_coefficient
    );
    assert!(rel(out.mass_flow_kg_s, pc * 1e-3 / 1500.0) < 1e-12);
    assert!(!out.separation_likely);
    // Divergence factor of a 15 deg cone: (1 + cos 15 deg)/2 = 0.98296.
    let cone = NozzleConfig {
        divergence_half_angle_rad: 15f64.to_radians(),
        ..cfg
    };
    let o2 = cone.evaluate(&noz(pc, pe, g, 1500.0)).unwrap();
    assert!((o2.divergence_factor - 0.982963).abs() < 1e-6);
}

#[test]
fn nozzle_thrust_rises_by_pressure_term_with_altitude() {
    let cfg = nozzle_cfg(5.0);
    let input = |pa: f64| noz(2.5e6, pa, 1.16, 1580.0);
    let f0 = cfg.evaluate(&input(101_325.0)).unwrap().thrust_n;
    for pa in [89_874.6, 54_019.9, 22_699.96, 5_529.3, 0.0] {
        let f = cfg.evaluate(&input(pa)).unwrap().thrust_n;
        let expected = (101_325.0 - pa) * cfg.exit_area_m2;
        assert!(
            ((f - f0) - expected).abs() < 1e-9 * f0,
            "pa {pa}: dF = {} vs {expected}",
            f - f0
        );
    }
    // Summerfield: p_e < 0.4 p_a flags separation (here at low chamber pressure).
    let low = cfg
        .evaluate(&NozzleInput {
            chamber_pressure_pa: 6.0e5,
            ..input(101_325.0)
        })
        .unwrap();
    assert!(low.exit_pressure_pa < 0.4 * 101_325.0 && low.separation_likely);
}

#[test]
fn nozzle_rejects_bad_geometry() {
    let ok = noz(2e6, 1e5, 1.2, 1500.0);
    let neg = NozzleConfig {
        throat_area_m2: -1e-3,
        exit_area_m2: 4e-3,
        divergence_half_angle_rad: 0.0,
    };
    assert_eq!(field_of(&neg.evaluate(&ok).unwrap_err()), "nozzle.throat_area_m2");
    let small = NozzleConfig {
        throat_area_m2: 1e-3,
        exit_area_m2: 0.5e-3,
        divergence_half_angle_rad: 0.0,
    };
    assert_eq!(field_of(&small.evaluate(&ok).unwrap_err()), "nozzle.exit_area_m2");
    let bad_gamma = NozzleInput { gamma: 0.9, ..ok };
    assert_eq!(
        field_of(&nozzle_cfg(4.0).evaluate(&bad_gamma).unwrap_err()),
        "nozzle.gamma"
    );
}

// ---------------------------------------------------------------- N2O

/// (T degC, p_sat bar, rho_l, rho_v) ESDU column, and (p_sat bar, rho_l, rho_v, h_fg kJ/kg) CoolProp column.
const N2O_REF: [(f64, [f64; 3], [f64; 4]); 6] = [
    (-20.0, [18.007, 995.42, 46.82], [17.971, 998.07, 46.73, 276.5]),
    (0.0, [31.266, 907.41, 84.86], [31.221, 907.07, 85.17, 232.7]),
    (10.0, [40.070, 853.49, 114.45], [40.012, 852.17, 114.91, 204.9]),
    (20.0, [50.601, 786.55, 158.09], [50.525, 785.10, 157.99, 169.9]),
    (25.0, [56.599, 743.88, 190.02], [56.518, 742.93, 188.77, 147.6]),
    (30.0, [63.149, 687.99, 236.71], [63.075, 688.11, 232.70, 118.4]),
];

#[test]
fn n2o_matches_esdu_table() {
    // Same correlations: only the table's rounding (5 significant digits) remains; 0.05 %.
    for (tc, esdu, _) in N2O_REF {
        let s = n2o::saturation(tc + 273.15).unwrap();
        assert!(rel(s.pressure_pa / 1e5, esdu[0]) < 5e-4, "{tc} C p {}", s.pressure_pa);
        assert!(
            rel(s.liquid_density_kg_m3, esdu[1]) < 5e-4,
            "{tc} C rho_l {}",
            s.liquid_density_kg_m3
        );
        assert!(
            rel(s.vapour_density_kg_m3, esdu[2]) < 5e-4,
            "{tc} C rho_v {}",
            s.vapour_density_kg_m3
        );
    }
}

#[test]
fn n2o_agrees_with_coolprop_within_stated_spread() {
    // reference-values.md: from -20 to 25 C the sources agree to 0.2 % in pressure, 0.3 % in liquid density.
    for (tc, _, cp) in N2O_REF.iter().filter(|r| r.0 <= 25.0) {
        let s = n2o::saturation(tc + 273.15).unwrap();
        assert!(rel(s.pressure_pa / 1e5, cp[0]) < 2e-3, "{tc} C p");
        assert!(rel(s.liquid_density_kg_m3, cp[1]) < 3e-3, "{tc} C rho_l");
        // Enthalpy of vaporisation (ESDU h_v - h_l vs CoolProp): 1.5 % up to 25 C.
        let hfg = s.vaporisation_enthalpy_j_kg / 1e3;
        assert!(rel(hfg, cp[3]) < 1.5e-2, "{tc} C h_fg {hfg} vs {}", cp[3]);
    }
}

#[test]
fn n2o_derived_properties_are_consistent() {
    for t in [200.0, 240.0, 273.15, 293.15, 303.0] {
        let s = n2o::saturation(t).unwrap();
        // Clausius-Clapeyron with the ESDU slope: the independent fits agree to a few per cent.
        let dpdt = n2o::vapour_pressure_slope_unchecked(t);
        let clap = t * (1.0 / s.vapour_density_kg_m3 - 1.0 / s.liquid_density_kg_m3) * dpdt;
        assert!(
            rel(clap, s.vaporisation_enthalpy_j_kg) < 0.04,
            "{t} K Clapeyron {clap} vs {}",
            s.vaporisation_enthalpy_j_kg
        );
        // Analytic dp/dT against a central difference.
        let fd = (n2o::vapour_pressure_unchecked(t + 1e-3) - n2o::vapour_pressure_unchecked(t - 1e-3)) / 2e-3;
        assert!(rel(dpdt, fd) < 1e-6);
        // Inverse saturation temperature.
        assert!((n2o::saturation_temperature_k(s.pressure_pa).unwrap() - t).abs() < 1e-8);
        // u = h - p/rho.
        assert!(
            (s.liquid_internal_energy_j_kg - (s.liquid_enthalpy_j_kg - s.pressure_pa / s.liquid_density_kg_m3)).abs()
                < 1e-6
        );
        assert!(
            s.liquid_cp_j_kg_k > 1500.0 && s.liquid_cp_j_kg_k < 6000.0,
            "cp_l {}",
            s.liquid_cp_j_kg_k
        );
    }
    // Liquid entropy against an independent Simpson integration of the Gibbs relation
    // ds_l = (dh_l - dp/rho_l)/T with finite-difference slopes.
    let slope = |t: f64| {
        let h = 1e-4;
        let dh = (n2o::liquid_enthalpy_unchecked(t + h) - n2o::liquid_enthalpy_unchecked(t - h)) / (2.0 * h);
        let dp = (n2o::vapour_pressure_unchecked(t + h) - n2o::vapour_pressure_unchecked(t - h)) / (2.0 * h);
        (dh - dp / n2o::liquid_density_unchecked(t)) / t
    };
    let simpson = |a: f64, b: f64| {
        let n = 2000;
        let h = (b - a) / n as f64;
        let mut s = slope(a) + slope(b);
        for i in 1..n {
            s += slope(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    };
    for t in [190.0, 230.0, 260.3, 273.15, 288.0, 300.0] {
        let expected = simpson(273.15, t);
        let got = n2o::liquid_entropy_unchecked(t);
        assert!((got - expected).abs() < 1e-3, "s_l({t}) = {got} vs {expected}");
    }
}

#[test]
fn n2o_rejects_temperatures_outside_esdu_range() {
    for t in [150.0, 182.0, 310.0, f64::NAN] {
        let e = n2o::saturation(t).unwrap_err();
        assert_eq!(field_of(&e), "n2o.temperature_k", "{t}");
    }
    assert_eq!(
        field_of(&n2o::saturation_temperature_k(8.0e6).unwrap_err()),
        "n2o.pressure_pa"
    );
}

// ---------------------------------------------------------------- CEA table

#[test]
fn cea_table_reproduces_reference_at_30_bar() {
    // (O/F, c*, Tc, M kg/kmol, gamma_c, gamma_t) from reference-values.md section 5.
    let rows = [
        (4.0, 1497.6, 2511.2, 21.25, 1.2638, 1.2761),
        (5.0, 1571.1, 2938.6, 23.13, 1.2200, 1.2369),
        (6.0, 1607.9, 3187.6, 24.55, 1.1808, 1.1951),
        (7.0, 1616.6, 3294.9, 25.56, 1.1570, 1.1608),
        (7.5, 1613.1, 3314.7, 25.95, 1.1512, 1.1513),
        (8.0, 1606.7, 3321.3, 26.28, 1.1478, 1.1459),
        (9.0, 1590.1, 3311.7, 26.82, 1.1450, 1.1418),
    ];
    let t = CombustionTable::by_name("paraffin/n2o").unwrap();
    for (of, cs, tc, m, gc, gt) in rows {
        let o = cea(t, of, 30e5, 1.0);
        assert!(rel(o.c_star_m_s, cs) < 5e-3, "O/F {of}: c* {}", o.c_star_m_s);
        assert!(rel(o.chamber_temperature_k, tc) < 5e-3, "O/F {of}: Tc");
        assert!(rel(o.molar_mass_kg_mol * 1e3, m) < 5e-3, "O/F {of}: M");
        assert!(rel(o.gamma, gc) < 5e-3, "O/F {of}: gamma");
        assert!(rel(o.gamma_throat, gt) < 5e-3, "O/F {of}: gamma_t");
        assert!(!o.o_f_clamped && !o.pressure_clamped);
    }
    // Efficiency, clamping and the HTPB table.
    let o = cea(t, 20.0, 100e5, 0.95);
    assert!(o.o_f_clamped && o.pressure_clamped);
    assert!(rel(o.c_star_m_s, 0.95 * o.c_star_ideal_m_s) < 1e-12);
    let h = CombustionTable::by_name("HTPB").unwrap();
    let oh = cea(h, 7.0, 30e5, 1.0);
    assert!(oh.c_star_m_s > 1450.0 && oh.c_star_m_s < 1650.0);
    // Bilinear between nodes: midpoint of two O/F nodes at a node pressure is their mean.
    let at = |of: f64| cea(t, of, 30e5, 1.0).c_star_m_s;
    assert!((at(7.125) - 0.5 * (at(7.0) + at(7.25))).abs() < 1e-9);
}

#[test]
fn cea_errors_name_the_field() {
    assert_eq!(
        field_of(&CombustionTable::by_name("lox/kerosene").unwrap_err()),
        "combustion.propellant"
    );
    let bad = "o_f,chamber_pressure_pa,c_star_m_s,gamma,molar_mass_kg_mol,chamber_temperature_k\n1,5e5,1000,1.2,0.02,2000\n1,x,1,1,1,1\n";
    match CombustionTable::parse("t", bad, "bad.csv").unwrap_err() {
        SdpsError::File { line, .. } => assert_eq!(line, Some(3)),
        e => panic!("{e}"),
    }
}

// ---------------------------------------------------------------- tank

fn tank_cfg(volume_m3: f64) -> TankConfig {
    TankConfig {
        volume_m3,
        vapour_gamma: 1.3,
    }
}

fn tank_20c() -> Tank {
    let cfg = tank_cfg(0.012);
    Tank::new(
        cfg,
        TankFill::LiquidFractionAtTemperature {
            liquid_volume_fraction: 0.85,
            temperature_k: 293.15,
        },
    )
    .unwrap()
}

#[test]
fn tank_blowdown_pressure_falls_then_vapour_phase() {
    let tank = tank_20c();
    let s0 = tank.initial_state;
    let out0 = tank.evaluate(&s0).unwrap();
    // The fill state comes back at its temperature and ESDU pressure.
    assert!((out0.temperature_k - 293.15).abs() < 1e-6, "T0 {}", out0.temperature_k);
    assert!(rel(out0.pressure_pa, 50.601e5) < 5e-4);
    assert_eq!(out0.phase, TankPhase::TwoPhase);
    assert!(rel(out0.liquid_mass_kg, 0.85 * 0.012 * 786.55) < 1e-3);

    // Constant outflow of 1 kg/s, RK4 in time.
    let mdot = 1.0;
    let dt = 0.01;
    let rate = |y: &[f64; 2]| {
        let s = TankState {
            n2o_mass_kg: y[0],
            internal_energy_j: y[1],
        };
        let d = tank_derivatives(mdot, tank.evaluate(&s).unwrap().outflow_enthalpy_j_kg);
        [d.n2o_mass_kg_s, d.internal_energy_w]
    };
    let mut s = s0;
    let mut t = 0.0;
    let mut last_p = out0.pressure_pa;
    let mut runout_t = None;
    let p_stop = 5.0e5;
    loop {
        let y = rk4([s.n2o_mass_kg, s.internal_energy_j], dt, rate);
        (s.n2o_mass_kg, s.internal_energy_j) = (y[0], y[1]);
        t += dt;
        let o = tank.evaluate(&s).unwrap();
        // Mass conservation: phases add up, and the total falls by mdot t.
        assert!((o.liquid_mass_kg + o.vapour_mass_kg - s.n2o_mass_kg).abs() < 1e-9);
        assert!((s.n2o_mass_kg - (s0.n2o_mass_kg - mdot * t)).abs() < 1e-9);
        assert!(o.pressure_pa < last_p, "pressure rose at t = {t}");
        if o.phase == TankPhase::VapourOnly && runout_t.is_none() {
            runout_t = Some(t);
            // Pressure is continuous through the runout (within one step's drop).
            assert!(rel(o.pressure_pa, tank.runout.pressure_pa) < 0.02);
        }
        if runout_t.is_some() {
            assert_eq!(o.phase, TankPhase::VapourOnly, "vapour phase must persist");
            assert_eq!(o.liquid_mass_kg, 0.0);
        }
        last_p = o.pressure_pa;
        if o.pressure_pa < p_stop {
            break;
        }
        assert!(t < 20.0);
    }
    let tr = runout_t.expect("liquid runout");
    // The precomputed runout mass is where the integrated path crosses it.
    assert!((s0.n2o_mass_kg - mdot * tr - tank.runout.n2o_mass_kg).abs() < mdot * dt + 1e-9);
    // Runout: the remaining vapour fills the tank at the runout temperature's saturated density.
    let rv = n2o::vapour_density_unchecked(tank.runout.temperature_k);
    assert!(rel(tank.runout.vapour_density_kg_m3, rv) < 1e-6);
    // Adiabatic liquid drain cools the tank.
    assert!(tank.runout.temperature_k < 293.15 - 5.0);
}

#[test]
fn tank_rejects_empty_overfilled_and_out_of_range() {
    let cfg = tank_cfg(0.01);
    let fill = |m: f64, t: f64| {
        cfg.state_from_fill(TankFill::MassAtTemperature {
            n2o_mass_kg: m,
            temperature_k: t,
        })
    };
    assert_eq!(field_of(&fill(0.0, 290.0).unwrap_err()), "tank.n2o_mass_kg");
    assert_eq!(field_of(&fill(9.0, 290.0).unwrap_err()), "tank.n2o_mass_kg"); // > rho_l V
    assert_eq!(field_of(&fill(5.0, 320.0).unwrap_err()), "tank.temperature_k");
    let neg = tank_cfg(-1.0);
    assert_eq!(field_of(&neg.validate().unwrap_err()), "tank.volume_m3");
    let tank = tank_20c();
    let empty = TankState {
        n2o_mass_kg: 0.0,
        internal_energy_j: 0.0,
    };
    assert_eq!(field_of(&tank.evaluate(&empty).unwrap_err()), "tank.n2o_mass_kg");
}

// ---------------------------------------------------------------- injector

#[test]
fn injector_models_behave() {
    let cfg = |model| InjectorConfig {
        model,
        discharge_coefficient: 0.7,
        area_m2: 5e-5,
    };
    let t1 = 293.15;
    let p1 = n2o::vapour_pressure_unchecked(t1);
    let input = |p2| InjectorInput {
        upstream: InjectorUpstream::Liquid {
            temperature_k: t1,
            pressure_pa: p1,
        },
        downstream_pressure_pa: p2,
    };
    let p2 = 25e5;
    let spi = cfg(InjectorModel::Spi).evaluate(&input(p2)).unwrap();
    let rho = n2o::liquid_density_unchecked(t1);
    assert!(rel(spi.mass_flow_kg_s, 0.7 * 5e-5 * (2.0 * rho * (p1 - p2)).sqrt()) < 1e-12);
    let hem = cfg(InjectorModel::Hem).evaluate(&input(p2)).unwrap();
    let dyer = cfg(InjectorModel::Dyer).evaluate(&input(p2)).unwrap();
    // Saturated upstream: flashing cuts the flow well below SPI; Dyer's kappa = 1 averages them.
    assert!(hem.mass_flow_kg_s < 0.6 * spi.mass_flow_kg_s && hem.mass_flow_kg_s > 0.0);
    assert!((dyer.kappa - 1.0).abs() < 1e-9);
    assert!(rel(dyer.mass_flow_kg_s, 0.5 * (spi.mass_flow_kg_s + hem.mass_flow_kg_s)) < 1e-12);
    // HEM chokes: below the critical pressure the flow stops rising.
    let deep = cfg(InjectorModel::Hem).evaluate(&input(2e5)).unwrap();
    let deeper = cfg(InjectorModel::Hem).evaluate(&input(1.5e5)).unwrap();
    assert!(deep.choked && rel(deep.mass_flow_kg_s, deeper.mass_flow_kg_s) < 1e-9);
    // For saturated N2O at 20 C the HEM critical pressure ratio is about 0.7: 25 bar is already choked,
    // 45 bar is not, and the unchoked flux is below the critical one.
    assert!(hem.choked && rel(hem.mass_flow_kg_s, deep.mass_flow_kg_s) < 1e-9);
    let high = cfg(InjectorModel::Hem).evaluate(&input(45e5)).unwrap();
    assert!(!high.choked && high.mass_flow_kg_s < deep.mass_flow_kg_s);
    // No reverse flow.
    assert_eq!(
        cfg(InjectorModel::Dyer)
            .evaluate(&input(p1 + 1e5))
            .unwrap()
            .mass_flow_kg_s,
        0.0
    );
    // Gas: continuous at the critical pressure ratio, constant when choked.
    let g = 1.3;
    let gas = |p2: f64| {
        cfg(InjectorModel::Dyer)
            .evaluate(&InjectorInput {
                upstream: InjectorUpstream::Gas {
                    pressure_pa: 30e5,
                    density_kg_m3: 70.0,
                    gamma: g,
                },
                downstream_pressure_pa: p2,
            })
            .unwrap()
    };
    let pcrit = 30e5 * (2.0 / (g + 1.0)).powf(g / (g - 1.0));
    assert!(
        rel(
            gas(pcrit * 0.999999).mass_flow_kg_s,
            gas(pcrit * 1.000001).mass_flow_kg_s
        ) < 1e-5
    );
    assert!(gas(1e5).choked && (gas(1e5).mass_flow_kg_s - gas(5e5).mass_flow_kg_s).abs() < 1e-12);
    // Bad inputs.
    let bad = InjectorConfig {
        area_m2: -1e-5,
        ..cfg(InjectorModel::Spi)
    };
    assert_eq!(field_of(&bad.evaluate(&input(p2)).unwrap_err()), "injector.area_m2");
    assert_eq!(
        field_of(&InjectorModel::from_name("swirl").unwrap_err()),
        "injector.model"
    );
}

// ---------------------------------------------------------------- grain

#[test]
fn grain_regression_matches_closed_form() {
    let preset = grain::paraffin_n2o();
    let g = GrainConfig::with_preset(&preset, 1, 0.02, 0.05, 0.4);
    g.validate().unwrap();
    let mdot_ox = 1.2;
    let dt = 0.005;
    let mut r = [g.initial_port_radius_m];
    let mut t = 0.0;
    for _ in 0..800 {
        r = rk4(r, dt, |r| [grain_at(&g, r[0], mdot_ox).port_radius_rate_m_s]);
        t += dt;
    }
    let r = r[0];
    let exact = g.analytic_port_radius_m(mdot_ox, t).unwrap();
    assert!(rel(r, exact) < 1e-10, "r {r} vs {exact}");
    // Hand evaluation of the closed form, n = 0.5: r^2 = r0^2 + 2 a (mdot/pi)^0.5 t.
    let hand = (0.02f64.powi(2) + 2.0 * 1.55e-4 * (mdot_ox / std::f64::consts::PI).sqrt() * t).sqrt();
    assert!(rel(exact, hand) < 1e-12);
    // O/F and fuel flow.
    let o = grain_at(&g, 0.03, mdot_ox);
    let gox = mdot_ox / (std::f64::consts::PI * 0.03 * 0.03);
    let rdot = 1.55e-4 * gox.sqrt();
    assert!(
        rel(
            o.fuel_mass_flow_kg_s,
            924.0 * 2.0 * std::f64::consts::PI * 0.03 * 0.4 * rdot
        ) < 1e-12
    );
    assert!(rel(o.o_f, mdot_ox / o.fuel_mass_flow_kg_s) < 1e-12);
    // Burn-through.
    let b = grain_at(&g, 0.0501, mdot_ox);
    assert!(b.burned_through && b.fuel_mass_flow_kg_s == 0.0 && b.port_radius_rate_m_s == 0.0 && b.fuel_mass_kg == 0.0);
    // Unit conversion: 0.155 mm/s with G in g/(cm^2 s) is 1e-3 * 0.155 * 10^-0.5 in SI.
    let cgs = RegressionLaw::from_mm_s_with_g_cm2_s(0.155, 0.5);
    assert!(rel(cgs.a_si, 4.901_530_4e-5) < 1e-7);
    // Same rate either way: 10 g/(cm^2 s) = 100 kg/(m^2 s).
    assert!(rel(cgs.rate_m_s(100.0), 1e-3 * 0.155 * 10f64.sqrt()) < 1e-12);
    // HTPB preset (Doran 2007): 0.417 mm/s at 1 g/(cm^2 s) = 10 kg/(m^2 s).
    let h = grain::htpb_n2o();
    assert!(rel(h.law.rate_m_s(10.0), 0.417e-3) < 1e-12);
    assert_eq!(h.density_kg_m3, 930.0);
    // Two ports share the flow.
    let g2 = GrainConfig { port_count: 2, ..g };
    let o2 = grain_at(&g2, 0.03, 2.0 * mdot_ox);
    assert!(rel(o2.fuel_mass_flow_kg_s, 2.0 * o.fuel_mass_flow_kg_s) < 1e-12);
}

#[test]
fn grain_rejects_bad_configuration() {
    let p = grain::paraffin_n2o();
    let g = GrainConfig::with_preset(&p, 1, 0.05, 0.05, 0.4);
    assert_eq!(field_of(&g.validate().unwrap_err()), "grain.initial_port_radius_m");
    let g = GrainConfig::with_preset(&p, 1, 0.02, 0.05, -0.4);
    assert_eq!(field_of(&g.validate().unwrap_err()), "grain.length_m");
    let g = GrainConfig::with_preset(&p, 1, 0.02, 0.05, 0.4);
    // Throat (r = 25 mm) larger than the port (r = 20 mm).
    let e = g.check_throat(std::f64::consts::PI * 0.025f64.powi(2)).unwrap_err();
    assert!(
        matches!(e, SdpsError::Config(ref m) if m.contains("nozzle.throat_area_m2")),
        "{e}"
    );
    assert_eq!(field_of(&grain::fuel_preset("unobtainium").unwrap_err()), "grain.fuel");
}

// ---------------------------------------------------------------- thrust curves

#[test]
fn eng_files_from_validation_folder() {
    let Some(dir) = validation_dir("flights") else { return };
    // AeroTech K828FJ: CASE.md gives a nominal (rated) impulse of 2157 N s; the trapezoid of the
    // file's own points, with the RASP (0, 0) start, is 2072.10 N s (3.9 % lower): 5 % tolerance.
    let k = curve::load_file(&dir.join("bella-lui-2020/AeroTech_K828FJ.eng")).unwrap();
    assert_eq!(k.len(), 1);
    let k = curve::select(&k, "k828fj").unwrap();
    assert_eq!(k.manufacturer, "AT");
    assert!((k.diameter_m - 0.054).abs() < 1e-12 && (k.length_m - 0.579).abs() < 1e-12);
    assert_eq!(k.delays, "6-10-14-18");
    assert_eq!(k.points()[0], (0.0, 0.0));
    assert_eq!(k.points().len(), 28);
    assert!(rel(k.total_impulse_ns(), 2157.0) < 0.05, "I = {}", k.total_impulse_ns());
    assert!((k.total_impulse_ns() - 2072.1023).abs() < 1e-6);
    assert!((k.end_time_s() - 2.5).abs() < 1e-12);
    assert!((k.peak_thrust_n() - 1303.79).abs() < 1e-9);
    // Sanity: specific impulse implied by the header's propellant mass.
    let isp = k.total_impulse_ns() / (k.propellant_mass_kg * G0);
    assert!((120.0..260.0).contains(&isp), "Isp {isp}");
    // Cesaroni 4895L1395: the designation's leading number is the total impulse.
    let l = curve::load_file(&dir.join("ndrt-2020/Cesaroni_4895L1395-P.eng")).unwrap();
    let l = &l[0];
    assert_eq!(l.name, "L1395-BS");
    assert!(rel(l.total_impulse_ns(), 4895.0) < 0.02, "I = {}", l.total_impulse_ns());
    let isp = l.total_impulse_ns() / (l.propellant_mass_kg * G0);
    assert!((150.0..260.0).contains(&isp), "Isp {isp}");
    // Propellant drains with impulse.
    let mid = l.sample(1.0);
    assert!(
        rel(
            mid.propellant_mass_kg,
            l.propellant_mass_kg * (1.0 - l.impulse_to(1.0) / l.total_impulse_ns())
        ) < 1e-12
    );
    assert_eq!(l.sample(10.0).propellant_mass_kg, 0.0);
    assert_eq!(l.sample(10.0).thrust_n, 0.0);
}

#[test]
fn csv_files_from_validation_folder() {
    if let Some(dir) = validation_dir("flights/defiance-mk4") {
        // No header; one repeated row; CASE.md: trapezoid impulse ~ 38,151 N s, peak 6,772.7 N at 1.036 s.
        let c = &curve::load_file(&dir.join("Thrust_curve.csv")).unwrap()[0];
        assert_eq!(c.points().len(), 554);
        assert!(
            rel(c.total_impulse_ns(), 38_151.0) < 1e-4,
            "I = {}",
            c.total_impulse_ns()
        );
        assert!((c.peak_thrust_n() - 6772.7).abs() < 0.1);
        assert!((c.thrust_at(1.036) - c.peak_thrust_n()).abs() < 1e-9);
    }
    let Some(dir) = validation_dir("openrocket/motors") else {
        return;
    };
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("csv") {
            continue;
        }
        let c = &curve::load_file(&path).unwrap()[0];
        // Curves rebuilt from a stored time series (`*_as_flown.csv`, see the
        // folder's README) carry no database impulse to compare with.
        let Some((_, stored)) = c.metadata.iter().find(|(k, _)| k == "totalImpulse_Ns") else {
            continue;
        };
        let header_i: f64 = stored.parse().unwrap();
        // OpenRocket's stored total impulse is the same trapezoid of the same points.
        assert!(
            rel(c.total_impulse_ns(), header_i) < 1e-3,
            "{}: {} vs {header_i}",
            path.display(),
            c.total_impulse_ns()
        );
        assert!(
            c.propellant_mass_kg > 0.0 && c.propellant_mass_kg < c.total_mass_kg,
            "{}",
            path.display()
        );
        let isp = c.total_impulse_ns() / (c.propellant_mass_kg * G0);
        assert!((40.0..300.0).contains(&isp), "{}: Isp {isp}", path.display());
        n += 1;
    }
    assert!(n >= 20, "only {n} motor CSVs");
}

const TWO_MOTORS: &str =
    "; two motors\nA1 18 70 3-5 0.01 0.02 Test\n0.1 5\n0.5 0\nB2 24 95 P 0.02 0.04 Test ; inline\n0 0\n0.2 10\n1.0 0\n";

#[test]
fn eng_parsing_multi_motor_and_errors() {
    let c = curve::parse_eng(TWO_MOTORS, "two.eng").unwrap();
    assert_eq!(c.len(), 2);
    assert_eq!(c[0].points(), vec![(0.0, 0.0), (0.1, 5.0), (0.5, 0.0)]);
    assert_eq!(curve::select(&c, "B2").unwrap().points().len(), 3);
    let e = curve::select(&c, "C3").unwrap_err();
    assert!(format!("{e}").contains("A1, B2"), "{e}");
    let line_of = |text: &str| match curve::parse_eng(text, "bad.eng").unwrap_err() {
        SdpsError::File { line, .. } => line,
        e => panic!("{e}"),
    };
    assert_eq!(line_of("0.1 5\n"), Some(1)); // data before a header
    assert_eq!(line_of("; c\nA1 18 70 3 0.01 0.02 T\n0.1 5\n0.2 five\n"), Some(4));
    assert_eq!(line_of("A1 18 70 3 0.01 0.02 T\n0.1 5\n0.1 6\n"), Some(3)); // time not increasing
    assert_eq!(line_of("A1 x 70 3 0.01 0.02 T\n0.1 5\n"), Some(1));
    assert_eq!(line_of("A1 18 70 3 0.01 0.02 T\n0.1 -5\n"), Some(2));
}

#[test]
fn eng_and_rse_round_trip() {
    let src = match validation_dir("flights") {
        Some(dir) => curve::load_file(&dir.join("bella-lui-2020/AeroTech_K828FJ.eng"))
            .unwrap()
            .remove(0),
        None => curve::parse_eng(TWO_MOTORS, "two.eng").unwrap().remove(1),
    };
    let back = curve::parse_eng(&src.to_eng(), "rt.eng").unwrap().remove(0);
    assert_eq!(back.points(), src.points());
    assert_eq!(back.name, src.name);
    assert_eq!(back.delays, src.delays);
    assert!((back.propellant_mass_kg - src.propellant_mass_kg).abs() < 1e-9);
    assert!((back.diameter_m - src.diameter_m).abs() < 1e-9);
    let rse = src.to_rse();
    let back = curve::parse_rse(&rse, "rt.rse").unwrap().remove(0);
    assert_eq!(back.points(), src.points());
    assert!((back.total_mass_kg - src.total_mass_kg).abs() < 1e-6);
    assert_eq!(back.manufacturer, src.manufacturer);
}

#[test]
fn rse_parsing_and_errors() {
    let text = r#"<?xml version="1.0" encoding="UTF-8"?>
<engine-database>
 <engine-list>
  <engine code="H100" mfg='Test &amp; Co' dia="29." len="124." initWt="200." propWt="100." delays="6,10" Type="reload">
   <comments>made-up test motor: a < b</comments>
   <!-- a comment <eng-data t="9" f="9"/> -->
   <data>
    <eng-data t="0.05" f="120." m="99."/>
    <eng-data  cg="62" t = "0.5" f="110" m="50"/>
    <eng-data t="1.0" f="0." m="0."/>
   </data>
  </engine>
 </engine-list>
</engine-database>
"#;
    let c = curve::parse_rse(text, "t.rse").unwrap();
    assert_eq!(c.len(), 1);
    let c = &c[0];
    assert_eq!(c.name, "H100");
    assert_eq!(c.manufacturer, "Test & Co");
    assert_eq!(c.points(), vec![(0.0, 0.0), (0.05, 120.0), (0.5, 110.0), (1.0, 0.0)]);
    assert!((c.propellant_mass_kg - 0.1).abs() < 1e-12 && (c.diameter_m - 0.029).abs() < 1e-12);
    let line_of = |text: &str| match curve::parse_rse(text, "bad.rse").unwrap_err() {
        SdpsError::File { line, .. } => line,
        e => panic!("{e}"),
    };
    let no_prop = "<engine-database>\n<engine code=\"X\" dia=\"1\" len=\"1\" initWt=\"1\">\n<data><eng-data t=\"0\" f=\"1\"/></data></engine>\n";
    assert_eq!(line_of(no_prop), Some(2));
    let bad_f = "<engine code=\"X\" dia=\"1\" len=\"1\" initWt=\"1\" propWt=\"1\">\n<data>\n<eng-data t=\"0.1\" f=\"abc\"/>\n</data></engine>";
    assert_eq!(line_of(bad_f), Some(3));
    let unquoted = "<engine code=X dia=\"1\">\n</engine>";
    assert_eq!(line_of(unquoted), Some(1));
    let unclosed =
        "\n<engine code=\"X\" dia=\"1\" len=\"1\" initWt=\"1\" propWt=\"1\">\n<eng-data t=\"0.1\" f=\"1\"/>\n";
    assert_eq!(line_of(unclosed), Some(2));
}

#[test]
fn csv_and_constant_curves() {
    let c = curve::parse_csv(
        "time_s,thrust_n\n0,0\n0.5,100\n0.5,100\n1.5,100\n2,0\n",
        "c.csv",
        "test",
    )
    .unwrap();
    assert_eq!(c.points().len(), 4);
    assert!(rel(c.total_impulse_ns(), 25.0 + 100.0 + 25.0) < 1e-12);
    assert!((c.impulse_to(1.0) - 75.0).abs() < 1e-12);
    let e = curve::parse_csv("time_s,thrust_n\n0,0\n0.5,abc\n", "c.csv", "t").unwrap_err();
    assert!(matches!(e, SdpsError::File { line: Some(3), .. }), "{e}");
    let e = curve::parse_csv("0,0\n0.5,1\n0.4,2\n", "c.csv", "t").unwrap_err();
    assert!(matches!(e, SdpsError::File { line: Some(3), .. }), "{e}");
    let k = ThrustCurve::constant(500.0, 4.0, 2.0).unwrap();
    assert!(rel(k.total_impulse_ns(), 2000.0) < 1e-12);
    let s = k.sample(1.0);
    assert!(rel(s.propellant_mass_kg, 1.5) < 1e-12 && rel(s.mass_flow_kg_s, 0.5) < 1e-12 && s.burning);
    assert!(rel(k.average_thrust_n(), 500.0) < 1e-12);
    assert_eq!(k.sample(4.5).thrust_n, 0.0);
    assert_eq!(
        field_of(&ThrustCurve::constant(-1.0, 4.0, 2.0).unwrap_err()),
        "motor.thrust_n"
    );
}

// ---------------------------------------------------------------- hybrid motor

fn hybrid_config() -> HybridMotorConfig {
    let preset = grain::paraffin_n2o();
    let rt: f64 = 0.0185;
    let at = std::f64::consts::PI * rt * rt;
    HybridMotorConfig {
        tank: tank_cfg(0.012),
        fill: TankFill::LiquidFractionAtTemperature {
            liquid_volume_fraction: 0.85,
            temperature_k: 293.15,
        },
        injector: InjectorConfig {
            model: InjectorModel::Dyer,
            discharge_coefficient: 0.7,
            area_m2: 6.0e-5,
        },
        grain: GrainConfig::with_preset(&preset, 1, 0.025, 0.05, 0.5),
        propellant: preset.combustion_table.to_string(),
        c_star_efficiency: 0.95,
        nozzle: NozzleConfig {
            throat_area_m2: at,
            exit_area_m2: 4.5 * at,
            divergence_half_angle_rad: 15f64.to_radians(),
        },
    }
}

#[test]
fn hybrid_motor_burn_conserves_mass() {
    let motor = HybridMotor::new(hybrid_config()).unwrap();
    let m0 = motor.initial_propellant_mass_kg();
    let pa = 101_325.0;
    let y0 = motor.initial_state();
    let first = motor.evaluate(0.0, &y0, pa).unwrap();
    assert!(first.burning && first.thrust_n > 1000.0, "F0 = {}", first.thrust_n);
    assert!(first.chamber_pressure_pa > pa && first.chamber_pressure_pa < first.tank.pressure_pa);
    assert!((2.0..12.0).contains(&first.o_f), "O/F {}", first.o_f);
    // Nozzle flow equals injector + fuel flow (quasi-steady balance).
    assert!(rel(first.nozzle.unwrap().mass_flow_kg_s, first.mass_flow_kg_s) < 1e-6);
    // Lower ambient pressure adds exactly (p_a0 - p_a) A_e at the same state.
    let vac = motor.evaluate(0.0, &y0, 0.0).unwrap();
    assert!(((vac.thrust_n - first.thrust_n) - pa * motor.config.nozzle.exit_area_m2).abs() < 1e-6 * first.thrust_n);

    // States: the motor's three, plus the expelled mass and the impulse.
    let f = |y: &[f64; 5]| {
        let o = motor.evaluate(0.0, &y[..3], pa).unwrap();
        let d = o.state_derivatives;
        [d[0], d[1], d[2], o.mass_flow_kg_s, o.thrust_n]
    };
    let dt = 0.01;
    let mut t = 0.0;
    let mut y = [y0[0], y0[1], y0[2], 0.0, 0.0];
    let mut saw_vapour_burn = false;
    loop {
        y = rk4(y, dt, f);
        t += dt;
        let (expelled, o) = (y[3], motor.evaluate(0.0, &y[..3], pa).unwrap());
        // Mass: on board + expelled = initial.
        assert!(
            (o.propellant_mass_kg + expelled - m0).abs() < 1e-6 * m0,
            "t {t}: {} + {expelled} vs {m0}",
            o.propellant_mass_kg
        );
        if o.burning && o.tank.phase == TankPhase::VapourOnly {
            saw_vapour_burn = true;
        }
        if !o.burning || t > 30.0 {
            break;
        }
    }
    assert!(
        saw_vapour_burn,
        "the burn should continue on vapour after liquid runout"
    );
    assert!(t > 2.0 && t < 30.0, "burn time {t}");
    // Delivered specific impulse over the burn is plausible for paraffin/N2O at sea level.
    let (expelled, impulse) = (y[3], y[4]);
    let isp = impulse / (expelled * G0);
    assert!((150.0..260.0).contains(&isp), "Isp {isp}, I {impulse}, m {expelled}");
}

#[test]
fn hybrid_rejects_bad_configuration() {
    let mut c = hybrid_config();
    c.nozzle.throat_area_m2 = std::f64::consts::PI * 0.03f64.powi(2);
    c.nozzle.exit_area_m2 = 4.0 * c.nozzle.throat_area_m2;
    assert!(matches!(HybridMotor::new(c).unwrap_err(), SdpsError::Config(_)));
    let mut c = hybrid_config();
    c.propellant = "lox/kerosene".into();
    assert_eq!(field_of(&HybridMotor::new(c).unwrap_err()), "combustion.propellant");
    let mut c = hybrid_config();
    c.fill = TankFill::MassAtTemperature {
        n2o_mass_kg: 0.0,
        temperature_k: 293.15,
    };
    assert_eq!(field_of(&HybridMotor::new(c).unwrap_err()), "tank.n2o_mass_kg");
    let mut c = hybrid_config();
    c.nozzle.throat_area_m2 = -1.0;
    assert_eq!(field_of(&HybridMotor::new(c).unwrap_err()), "nozzle.throat_area_m2");
}

#[test]
fn thrust_and_impulse_in_one_search_equals_the_separate_lookups() {
    // The combined lookup of the flight's hot path must agree with thrust_at and
    // impulse_to (the exact integral of the interpolant) everywhere, ends included.
    let curve = sdps_core::propulsion::curve::ThrustCurve::new(
        "test",
        &[(0.0, 0.0), (0.1, 800.0), (0.5, 650.0), (2.0, 600.0), (2.4, 0.0)],
        1.0,
        2.0,
    )
    .unwrap();
    for i in 0..=250 {
        let t = i as f64 * 0.01;
        let (f, imp) = curve.thrust_and_impulse(t);
        assert!((f - curve.thrust_at(t)).abs() < 1e-9, "t = {t}");
        assert!((imp - curve.impulse_to(t)).abs() < 1e-9, "t = {t}");
    }
}

// ---------------------------------------------------------------- hot-path tables

#[test]
fn hem_table_reproduces_the_exact_flux() {
    // The tabulated HEM flux of saturated liquid against the exact isentropic
    // flash with its golden-section critical-flow search (injector::hem_flux).
    let table = sdps_core::propulsion::injector::hem_table();
    let mut worst: f64 = 0.0;
    for t1 in [245.3, 262.7, 275.15, 288.4, 296.9, 303.1] {
        let p1 = n2o::vapour_pressure_unchecked(t1);
        let rho_l = n2o::liquid_density_unchecked(t1);
        for r in [0.05, 0.2, 0.37, 0.5, 0.61, 0.73, 0.85, 0.93, 0.985] {
            let (exact, choked) = sdps_core::propulsion::injector::hem_flux(t1, p1, r * p1);
            let (fast, fast_choked) = table.flux(t1, p1, rho_l, r * p1);
            worst = worst.max(rel(fast, exact));
            if (r - 0.6).abs() > 0.1 {
                assert_eq!(choked, fast_choked, "T {t1} r {r}");
            }
        }
    }
    // Bilinear interpolation on 0.5 K x 0.005 nodes of a smooth ratio (measured
    // 2.1e-5); 1e-4 is far below the spread between the two-phase models
    // themselves (~10 %).
    assert!(worst < 1e-4, "worst relative error {worst}");
}

#[test]
fn exit_mach_table_matches_the_exact_inversion() {
    for eps in [1.5, 4.0, 12.0, 40.0] {
        let table = sdps_core::propulsion::nozzle::ExitMachTable::new(eps).unwrap();
        for g in [1.05, 1.137, 1.2, 1.255, 1.33, 1.4] {
            let exact = sdps_core::propulsion::nozzle::exit_mach_from_area_ratio(eps, g).unwrap();
            assert!(rel(table.mach(g), exact) < 1e-9, "eps {eps} g {g}");
        }
    }
}

/// A long .rse (60,000 points, as a logged static fire exported by a tool)
/// keeps every point and still names the right line of a bad point: the line
/// numbers are counted once through the file, not from its start at every tag.
#[test]
fn rse_of_sixty_thousand_points_parses_with_its_line_numbers() {
    let n = 60_000;
    let mut text = String::from(
        "<engine-database>\n<engine code=\"L1\" dia=\"75\" len=\"500\" initWt=\"3000\" propWt=\"1500\">\n<data>\n",
    );
    for i in 0..n {
        let t = (i + 1) as f64 * 1e-4;
        text.push_str(&format!("<eng-data t=\"{t}\" f=\"{}\"/>\n", 1000.0 + (i % 7) as f64));
    }
    text.push_str("</data>\n</engine>\n</engine-database>\n");
    let start = std::time::Instant::now();
    let c = curve::parse_rse(&text, "long.rse").unwrap().remove(0);
    println!("parsed {n} points in {:?}", start.elapsed());
    assert_eq!(c.points().len(), n + 1); // the curve starts at (0, 0)
                                         // A bad value in the last point is on line n + 3.
    let bad = text.replacen(
        &format!("f=\"{}\"/>\n</data>", 1000.0 + ((n - 1) % 7) as f64),
        "f=\"x\"/>\n</data>",
        1,
    );
    match curve::parse_rse(&bad, "long.rse").unwrap_err() {
        SdpsError::File { line, .. } => assert_eq!(line, Some(n + 3)),
        e => panic!("{e}"),
    }
}
