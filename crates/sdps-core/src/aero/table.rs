//! Aerodynamic coefficient tables: the sdps CSV format (see
//! docs/models/aerodynamics.md), and the grid they are interpolated on.
//!
//! A table is a set of rows; each row is one grid point, given by its axis
//! columns, and carries the coefficients there:
//!
//! | axis column | meaning |
//! |---|---|
//! | `mach` (required) | free-stream Mach number |
//! | `alpha_deg` | angle of attack, deg: the total angle of attack (0..180) for an axisymmetric table, the paper's alpha = atan2(w, u) for a table with a `beta_deg` axis |
//! | `beta_deg` | sideslip asin(v / V), deg |
//! | `thrust_fraction` or `power_on` | motor state, 0 (off) .. 1 (nominal thrust); `power_on` is the 0/1 flag |
//!
//! Coefficient columns: `cd`, `cl`, `cy` (wind axes, the paper's Eq. 2);
//! `ca`, `cn` (axial and normal force, body axes); `cn_alpha_per_rad`
//! (normal-force slope); `cp_station_m` (centre of pressure, m aft of the nose
//! tip); `cl_roll`, `cm_pitch`, `cn_yaw` (moment coefficients about the moment
//! reference station); `clp`, `cmq`, `cnr` (damping derivatives per rad);
//! `cn_q`, `cy_r` (pitch- and yaw-rate normal and side force per unit
//! omega d / 2V); `cl_forcing` (roll moment at zero roll rate, e.g. fin cant;
//! it does not make a table six-component). Next to a `cn` or `cl` column,
//! `cn_alpha_per_rad` is the linear normal-force slope the rate terms use
//! (docs/models/aero-rates.md). Any
//! coefficient may instead come as a pair `X_power_off`, `X_power_on`, which
//! makes the motor state an axis (the plume coupling: values blend linearly
//! with the thrust fraction). Header names are case-insensitive, which is
//! why the moment columns carry their axis (`cl_roll` is not `cl`).
//!
//! Rows must be sorted by mach, then alpha_deg, beta_deg, thrust_fraction,
//! and form a complete grid (every combination of the axis values once).

use super::grid::{Grid, GridAxis, AXES, BETA, MACH, MAX_VALUES, THRUST};
use crate::error::{SdpsError, SdpsResult};
use std::path::{Path, PathBuf};

/// The coefficients a table can carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coef {
    Cd = 0,
    Ca,
    Cl,
    Cy,
    Cn,
    CnAlpha,
    Cp,
    ClRoll,
    CmPitch,
    CnYaw,
    Clp,
    Cmq,
    Cnr,
    /// Pitch-rate normal force CN_q (per unit q d / 2V), at the CG.
    CnQ,
    /// Yaw-rate side force CY_r (per unit r d / 2V), at the CG.
    CyR,
    /// Roll moment at zero roll rate (fin cant), on the roll reference length.
    ClForcing,
}

/// Number of coefficient kinds.
pub const COEFS: usize = 16;
/// Column names, in [`Coef`] order.
pub const COEF_NAMES: [&str; COEFS] = [
    "cd",
    "ca",
    "cl",
    "cy",
    "cn",
    "cn_alpha_per_rad",
    "cp_station_m",
    "cl_roll",
    "cm_pitch",
    "cn_yaw",
    "clp",
    "cmq",
    "cnr",
    "cn_q",
    "cy_r",
    "cl_forcing",
];
const ALL: [Coef; COEFS] = [
    Coef::Cd,
    Coef::Ca,
    Coef::Cl,
    Coef::Cy,
    Coef::Cn,
    Coef::CnAlpha,
    Coef::Cp,
    Coef::ClRoll,
    Coef::CmPitch,
    Coef::CnYaw,
    Coef::Clp,
    Coef::Cmq,
    Coef::Cnr,
    Coef::CnQ,
    Coef::CyR,
    Coef::ClForcing,
];
/// Axis column names, indexed by the grid axis kinds.
pub const AXIS_NAMES: [&str; AXES] = ["mach", "alpha_deg", "beta_deg", "thrust_fraction"];

impl Coef {
    pub fn name(self) -> &'static str {
        COEF_NAMES[self as usize]
    }
    pub fn from_name(name: &str) -> Option<Coef> {
        COEF_NAMES.iter().position(|n| *n == name).map(|i| ALL[i])
    }
}

/// How a table's forces are to be read (decided once, when it is loaded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceSet {
    /// Axisymmetric: an axial coefficient (`ca`, or `cd` read as axial) and a
    /// normal force in the crossflow plane (`cn`, or `cn_alpha_per_rad` x alpha).
    AxialNormal,
    /// Axisymmetric wind-axis set `cd`, `cl` converted to axial/normal.
    DragLift,
    /// Six components: wind-axis `cd`, `cl`, `cy` at (alpha, beta).
    WindAxes,
}

/// One column of values per grid point, with the file line of each point.
pub struct Rows {
    /// Axis values per row, by axis kind (None: the table has no such column).
    pub axes: [Option<Vec<f64>>; AXES],
    /// Coefficient values per row.
    pub coefs: [Option<Vec<f64>>; COEFS],
    pub lines: Vec<usize>,
}

impl Rows {
    pub fn new() -> Self {
        Rows {
            axes: Default::default(),
            coefs: Default::default(),
            lines: Vec::new(),
        }
    }
}

impl Default for Rows {
    fn default() -> Self {
        Self::new()
    }
}

/// A coefficient table on a rectilinear grid.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroTable {
    pub grid: Grid,
    /// Coefficient -> index among the grid's values.
    slot: [Option<usize>; COEFS],
    /// Source line of each node, for error messages.
    node_lines: Vec<usize>,
    pub source: PathBuf,
    pub force_set: ForceSet,
    /// Things the reader did that the user should know (dropped rows, units).
    pub notes: Vec<String>,
}

/// The earlier name of the table type (a Mach-only file is still a valid table).
pub type MachTable = AeroTable;

fn header_error(path: &Path, msg: impl Into<String>) -> SdpsError {
    SdpsError::file(path, Some(1), msg.into())
}

impl AeroTable {
    /// Reads a table file in any supported format (sdps CSV, RASAero II
    /// export, headerless Mach,CD curve), detected from its first line.
    pub fn from_path(path: &Path) -> SdpsResult<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SdpsError::file(path, None, format!("cannot read the aerodynamics table: {e}")))?;
        Self::from_str_any(path, &text)
    }

    /// Parses text in any supported format; `path` names the file in errors.
    pub fn from_str_any(path: &Path, text: &str) -> SdpsResult<Self> {
        match super::import::detect(text) {
            super::import::Format::RasAero => super::import::rasaero_from_str(path, text),
            super::import::Format::DragCurve => super::import::drag_curve_from_str(path, text),
            super::import::Format::Sdps => Self::from_csv_str(path, text),
        }
    }

    /// Reads an sdps-format table file.
    pub fn from_csv_path(path: &Path) -> SdpsResult<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SdpsError::file(path, None, format!("cannot read the aerodynamics table: {e}")))?;
        Self::from_csv_str(path, &text)
    }

    /// Parses sdps-format table text; `path` names the file in errors.
    pub fn from_csv_str(path: &Path, text: &str) -> SdpsResult<Self> {
        let mut reader = crate::csv_file::reader(text);
        let headers: Vec<String> = reader
            .headers()
            .map_err(|e| header_error(path, format!("cannot read the header: {e}")))?
            .iter()
            .map(|h| h.to_ascii_lowercase())
            .collect();
        // What each column is: an axis, a coefficient, or one side of a power-off/on pair.
        #[derive(Clone, Copy)]
        enum Role {
            Axis(usize),
            PowerFlag,
            Coef(Coef),
            Off(Coef),
            On(Coef),
        }
        let mut roles = Vec::with_capacity(headers.len());
        for (c, h) in headers.iter().enumerate() {
            if headers[..c].contains(h) {
                return Err(header_error(path, format!("column '{h}' appears twice")));
            }
            let role = if let Some(k) = AXIS_NAMES.iter().position(|n| n == h) {
                Role::Axis(k)
            } else if h == "power_on" {
                Role::PowerFlag
            } else if let Some(coef) = Coef::from_name(h) {
                Role::Coef(coef)
            } else if let Some(coef) = h.strip_suffix("_power_off").and_then(Coef::from_name) {
                Role::Off(coef)
            } else if let Some(coef) = h.strip_suffix("_power_on").and_then(Coef::from_name) {
                Role::On(coef)
            } else {
                return Err(header_error(
                    path,
                    format!(
                        "unknown column '{h}'; known columns: {}, power_on, {} (each coefficient also as \
                         NAME_power_off and NAME_power_on)",
                        AXIS_NAMES.join(", "),
                        COEF_NAMES.join(", ")
                    ),
                ));
            };
            roles.push(role);
        }
        let has = |f: &dyn Fn(&Role) -> bool| roles.iter().any(f);
        if !has(&|r| matches!(r, Role::Axis(MACH))) {
            return Err(header_error(path, "missing column 'mach'"));
        }
        let paired = has(&|r| matches!(r, Role::Off(_) | Role::On(_)));
        let thrust_col = has(&|r| matches!(r, Role::Axis(THRUST)));
        let flag_col = has(&|r| matches!(r, Role::PowerFlag));
        if [paired, thrust_col, flag_col].iter().filter(|b| **b).count() > 1 {
            return Err(header_error(
                path,
                "give the motor state one way: a 'thrust_fraction' column, a 'power_on' column, or \
                 NAME_power_off/NAME_power_on column pairs",
            ));
        }
        for coef in ALL {
            let plain = has(&|r| matches!(r, Role::Coef(c) if *c == coef));
            let off = has(&|r| matches!(r, Role::Off(c) if *c == coef));
            let on = has(&|r| matches!(r, Role::On(c) if *c == coef));
            let name = coef.name();
            if off != on {
                return Err(header_error(
                    path,
                    format!("give both '{name}_power_off' and '{name}_power_on', or neither"),
                ));
            }
            if plain && off {
                return Err(header_error(
                    path,
                    format!("give '{name}', or both '{name}_power_off' and '{name}_power_on', not all three"),
                ));
            }
        }

        let mut rows = Rows::new();
        let mut prev: Option<([f64; AXES], usize)> = None;
        for record in reader.records() {
            let record = record.map_err(|e| crate::csv_file::row_error(path, e))?;
            let line = crate::csv_file::line_of(&record).unwrap_or(0);
            let mut values = Vec::with_capacity(headers.len());
            for (c, name) in headers.iter().enumerate() {
                let cell = record.get(c).unwrap_or("");
                let v: f64 = cell.parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| {
                    SdpsError::file(
                        path,
                        Some(line),
                        format!("column '{name}': '{cell}' is not a finite number"),
                    )
                })?;
                values.push(v);
            }
            // Sorted by mach, then alpha, beta, thrust: non-monotonic rows are an error.
            let mut key = [0.0; AXES];
            for (c, role) in roles.iter().enumerate() {
                match role {
                    Role::Axis(k) => key[*k] = values[c],
                    Role::PowerFlag => key[THRUST] = values[c],
                    _ => {}
                }
            }
            if let Some((p, _)) = prev {
                if key.partial_cmp(&p) != Some(std::cmp::Ordering::Greater) {
                    let k = (0..AXES).find(|&k| key[k] != p[k]).unwrap_or(0);
                    let what = if k == MACH && key[MACH] < p[MACH] {
                        format!("{} does not increase (previous row {})", key[MACH], p[MACH])
                    } else {
                        format!(
                            "rows must be sorted by mach, then alpha_deg, beta_deg, thrust_fraction, each grid \
                             point once; this row ({}) does not follow the previous one",
                            fmt_point(&key)
                        )
                    };
                    return Err(SdpsError::file(
                        path,
                        Some(line),
                        format!("column '{}': {what}", AXIS_NAMES[k]),
                    ));
                }
            }
            prev = Some((key, line));
            // One row, or two (power off at thrust 0, power on at thrust 1).
            let states: &[(f64, bool)] = if paired {
                &[(0.0, false), (1.0, true)]
            } else {
                &[(0.0, false)]
            };
            for &(thrust, on) in states {
                for (c, role) in roles.iter().enumerate() {
                    let v = values[c];
                    match *role {
                        Role::Axis(k) => push(&mut rows.axes[k], v),
                        Role::PowerFlag => {
                            if v != 0.0 && v != 1.0 {
                                return Err(SdpsError::file(
                                    path,
                                    Some(line),
                                    format!("column 'power_on': {v} is not 0 or 1"),
                                ));
                            }
                            push(&mut rows.axes[THRUST], v)
                        }
                        Role::Coef(coef) => push(&mut rows.coefs[coef as usize], v),
                        Role::Off(coef) if !on => push(&mut rows.coefs[coef as usize], v),
                        Role::On(coef) if on => push(&mut rows.coefs[coef as usize], v),
                        _ => {}
                    }
                }
                if paired {
                    push(&mut rows.axes[THRUST], thrust);
                }
                rows.lines.push(line);
            }
        }
        if rows.lines.is_empty() {
            return Err(SdpsError::file(path, None, "the table has a header but no data rows"));
        }
        // Column-specific checks.
        if let Some(m) = &rows.axes[MACH] {
            if let Some(i) = m.iter().position(|v| *v < 0.0) {
                return Err(SdpsError::file(
                    path,
                    Some(rows.lines[i]),
                    format!("column 'mach': {} is negative", m[i]),
                ));
            }
        }
        if let Some(cd) = &rows.coefs[Coef::Cd as usize] {
            if let Some(i) = cd.iter().position(|v| *v < 0.0) {
                let col = if paired && !roles.iter().any(|r| matches!(r, Role::Coef(Coef::Cd))) {
                    if i % 2 == 0 {
                        "cd_power_off"
                    } else {
                        "cd_power_on"
                    }
                } else {
                    "cd"
                };
                return Err(SdpsError::file(
                    path,
                    Some(rows.lines[i]),
                    format!("column '{col}': {} is negative", cd[i]),
                ));
            }
        }
        Self::from_rows(path, rows, Vec::new())
    }

    /// Builds a table from rows in any order; checks that they form a complete grid.
    pub fn from_rows(path: &Path, rows: Rows, notes: Vec<String>) -> SdpsResult<Self> {
        let n = rows.lines.len();
        let mut axes = Vec::new();
        for (k, col) in rows.axes.iter().enumerate() {
            let Some(col) = col else { continue };
            let mut nodes = col.clone();
            nodes.sort_by(f64::total_cmp);
            nodes.dedup();
            if nodes.len() >= 2 {
                axes.push(GridAxis {
                    kind: k,
                    nodes,
                    flag_outside: k != THRUST,
                });
            }
        }
        let mut slot = [None; COEFS];
        let present: Vec<Coef> = ALL
            .iter()
            .copied()
            .filter(|c| rows.coefs[*c as usize].is_some())
            .collect();
        for (i, c) in present.iter().enumerate() {
            slot[*c as usize] = Some(i);
        }
        let width = present.len();
        if width > MAX_VALUES {
            return Err(header_error(path, "too many coefficient columns"));
        }
        let force_set = force_set(path, &axes, &slot)?;
        let node_count: usize = axes.iter().map(|a| a.nodes.len()).product();
        let mut data = vec![f64::NAN; node_count * width];
        let mut node_lines = vec![0usize; node_count];
        let mut filled = vec![false; node_count];
        let mut strides = vec![1usize; axes.len()];
        for a in (0..axes.len().saturating_sub(1)).rev() {
            strides[a] = strides[a + 1] * axes[a + 1].nodes.len();
        }
        for r in 0..n {
            let mut node = 0;
            for (a, axis) in axes.iter().enumerate() {
                let v = rows.axes[axis.kind].as_ref().expect("axis column")[r];
                let i = axis.nodes.partition_point(|x| *x < v);
                node += i * strides[a];
            }
            if filled[node] {
                let point = point_of(&rows, r);
                return Err(SdpsError::file(
                    path,
                    Some(rows.lines[r]),
                    format!(
                        "grid point ({}) is given twice (also on line {})",
                        fmt_point(&point),
                        node_lines[node]
                    ),
                ));
            }
            filled[node] = true;
            node_lines[node] = rows.lines[r];
            for (i, c) in present.iter().enumerate() {
                data[node * width + i] = rows.coefs[*c as usize].as_ref().expect("coefficient column")[r];
            }
        }
        if let Some(missing) = filled.iter().position(|f| !f) {
            let mut rest = missing;
            let mut parts = Vec::new();
            for (a, axis) in axes.iter().enumerate() {
                let i = rest / strides[a];
                rest %= strides[a];
                parts.push(format!("{} = {}", AXIS_NAMES[axis.kind], axis.nodes[i]));
            }
            return Err(SdpsError::file(
                path,
                None,
                format!(
                    "the rows do not form a complete grid: no row for {} ({} rows for {} grid points)",
                    parts.join(", "),
                    n,
                    node_count
                ),
            ));
        }
        Ok(AeroTable {
            grid: Grid::new(axes, width, data),
            slot,
            node_lines,
            source: path.to_path_buf(),
            force_set,
            notes,
        })
    }

    /// Whether the table carries a coefficient.
    #[inline]
    pub fn has(&self, c: Coef) -> bool {
        self.slot[c as usize].is_some()
    }

    /// A coefficient from the values of [`AeroTable::eval`].
    #[inline]
    pub fn get(&self, values: &[f64; MAX_VALUES], c: Coef) -> Option<f64> {
        self.slot[c as usize].map(|i| values[i])
    }

    /// Interpolated values at (mach, alpha_deg, beta_deg, thrust_fraction); true when clamped.
    #[inline]
    pub fn eval(&self, x: &[f64; AXES], values: &mut [f64; MAX_VALUES]) -> bool {
        self.grid.eval(x, values)
    }

    /// One coefficient at a point (convenience, not for the hot path).
    pub fn value(&self, c: Coef, mach: f64, alpha_deg: f64, beta_deg: f64, thrust_fraction: f64) -> Option<f64> {
        let mut v = [0.0; MAX_VALUES];
        self.eval(&[mach, alpha_deg, beta_deg, thrust_fraction], &mut v);
        self.get(&v, c)
    }

    /// Mach range covered by the table.
    pub fn mach_range(&self) -> (f64, f64) {
        match self.grid.axis(MACH) {
            Some(a) => (a.nodes[0], a.nodes[a.nodes.len() - 1]),
            None => (0.0, f64::INFINITY),
        }
    }

    /// Nodes of an axis (empty when the table does not vary along it).
    pub fn axis_nodes(&self, kind: usize) -> &[f64] {
        self.grid.axis(kind).map(|a| a.nodes.as_slice()).unwrap_or(&[])
    }

    /// The query point (mach, alpha_deg, beta_deg, thrust_fraction) of a node
    /// (0 along the axes the table does not vary on).
    pub fn node_point(&self, node: usize) -> [f64; AXES] {
        let g = &self.grid;
        let mut point = [0.0; AXES];
        let mut rest = node;
        for (a, axis) in g.axes.iter().enumerate() {
            let stride: usize = g.axes[a + 1..].iter().map(|x| x.nodes.len()).product();
            point[axis.kind] = axis.nodes[rest / stride];
            rest %= stride;
        }
        point
    }

    /// The table with one more value per node that is not a coefficient (no
    /// column, not written out): a quantity derived from the table that the
    /// model interpolates in the same pass as the coefficients. Returns the
    /// new table and the index of the value among those of [`AeroTable::eval`].
    pub fn with_derived_value(&self, per_node: &[f64]) -> SdpsResult<(AeroTable, usize)> {
        let g = &self.grid;
        let (w, nodes) = (g.width, g.node_count());
        if w + 1 > MAX_VALUES || per_node.len() != nodes {
            return Err(header_error(&self.source, "too many coefficient columns"));
        }
        let mut data = Vec::with_capacity(nodes * (w + 1));
        for (n, extra) in per_node.iter().enumerate() {
            data.extend_from_slice(&g.data[n * w..(n + 1) * w]);
            data.push(*extra);
        }
        let mut table = self.clone();
        table.grid = Grid::new(g.axes.clone(), w + 1, data);
        Ok((table, w))
    }

    /// Largest magnitude of a coefficient over the nodes (`None`: not in the table).
    pub fn max_abs(&self, c: Coef) -> Option<f64> {
        let i = self.slot[c as usize]?;
        let w = self.grid.width;
        Some((0..self.grid.node_count()).fold(0.0, |m: f64, n| m.max(self.grid.data[n * w + i].abs())))
    }

    /// Whether the table gives a centre of pressure.
    pub fn has_cp(&self) -> bool {
        self.has(Coef::Cp)
    }

    /// Checks the centre of pressure lies on the body (0 .. length), naming the row.
    pub fn check_cp_within(&self, path: &Path, length_m: f64) -> SdpsResult<()> {
        let Some(i) = self.slot[Coef::Cp as usize] else {
            return Ok(());
        };
        let w = self.grid.width;
        for node in 0..self.grid.node_count() {
            let v = self.grid.data[node * w + i];
            if v < 0.0 || v > length_m {
                let line = self.node_lines[node];
                return Err(SdpsError::file(
                    path,
                    (line > 0).then_some(line),
                    format!("column 'cp_station_m': {v} m lies outside the body (0 to {length_m} m)"),
                ));
            }
        }
        Ok(())
    }

    /// The table in the sdps CSV format (power-off/on pairs where the motor
    /// state is a 0/1 axis); values written exactly (shortest round-trip form).
    pub fn to_csv_string(&self, comments: &[String]) -> String {
        let mut out = String::new();
        for c in comments {
            out.push_str(&format!("# {c}\n"));
        }
        let g = &self.grid;
        let thrust_axis = g.axes.iter().position(|a| a.kind == THRUST);
        let paired = thrust_axis.is_some_and(|a| g.axes[a].nodes == [0.0, 1.0]);
        let present: Vec<Coef> = ALL.iter().copied().filter(|c| self.has(*c)).collect();
        let stride_t = if paired { 1 } else { 0 };
        // With the thrust axis last, the on-node follows the off-node.
        let thrust_last = thrust_axis.is_none_or(|a| a == g.axes.len() - 1);
        let differs = |c: Coef| -> bool {
            let i = self.slot[c as usize].expect("present");
            (0..g.node_count())
                .step_by(2)
                .any(|n| g.data[n * g.width + i] != g.data[(n + stride_t) * g.width + i])
        };
        let split: Vec<bool> = present.iter().map(|c| paired && thrust_last && differs(*c)).collect();
        let mut header: Vec<String> = g
            .axes
            .iter()
            .filter(|a| !(paired && thrust_last && a.kind == THRUST))
            .map(|a| AXIS_NAMES[a.kind].to_string())
            .collect();
        for (c, s) in present.iter().zip(&split) {
            if *s {
                header.push(format!("{}_power_off", c.name()));
                header.push(format!("{}_power_on", c.name()));
            } else {
                header.push(c.name().to_string());
            }
        }
        out.push_str(&header.join(","));
        out.push('\n');
        let pair = paired && thrust_last;
        let step = if pair { 2 } else { 1 };
        let mut strides = vec![1usize; g.axes.len()];
        for a in (0..g.axes.len().saturating_sub(1)).rev() {
            strides[a] = strides[a + 1] * g.axes[a + 1].nodes.len();
        }
        for node in (0..g.node_count()).step_by(step) {
            let mut cells = Vec::new();
            let mut rest = node;
            for (a, axis) in g.axes.iter().enumerate() {
                let i = rest / strides[a];
                rest %= strides[a];
                if !(pair && axis.kind == THRUST) {
                    cells.push(format!("{}", axis.nodes[i]));
                }
            }
            for (c, s) in present.iter().zip(&split) {
                let i = self.slot[*c as usize].expect("present");
                cells.push(format!("{}", g.data[node * g.width + i]));
                if *s {
                    cells.push(format!("{}", g.data[(node + 1) * g.width + i]));
                }
            }
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }
}

fn push(col: &mut Option<Vec<f64>>, v: f64) {
    col.get_or_insert_with(Vec::new).push(v);
}

fn point_of(rows: &Rows, r: usize) -> [f64; AXES] {
    let mut p = [0.0; AXES];
    for (k, col) in rows.axes.iter().enumerate() {
        if let Some(c) = col {
            p[k] = c[r];
        }
    }
    p
}

fn fmt_point(p: &[f64; AXES]) -> String {
    (0..AXES)
        .map(|k| format!("{} = {}", AXIS_NAMES[k], p[k]))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Decides how the forces are read, or explains which columns are missing or clash.
fn force_set(path: &Path, axes: &[GridAxis], slot: &[Option<usize>; COEFS]) -> SdpsResult<ForceSet> {
    let has = |c: Coef| slot[c as usize].is_some();
    let six = axes.iter().any(|a| a.kind == BETA)
        || has(Coef::Cy)
        || has(Coef::ClRoll)
        || has(Coef::CmPitch)
        || has(Coef::CnYaw);
    if six {
        // `cn_alpha_per_rad` may come along: there it is only the slope the rate terms use.
        if !has(Coef::Cd) || has(Coef::Ca) || has(Coef::Cn) {
            return Err(header_error(
                path,
                "a table with a 'beta_deg' axis or cy/cl_roll/cm_pitch/cn_yaw columns gives the wind-axis forces \
                 'cd' (required), 'cl', 'cy' (not ca or cn)",
            ));
        }
        if has(Coef::Cp) && (has(Coef::ClRoll) || has(Coef::CmPitch) || has(Coef::CnYaw)) {
            return Err(header_error(
                path,
                "give the static moments either as 'cp_station_m' or as the columns cl_roll, cm_pitch, cn_yaw, \
                 not both",
            ));
        }
        return Ok(ForceSet::WindAxes);
    }
    match (has(Coef::Cd), has(Coef::Ca)) {
        (true, true) => return Err(header_error(path, "give the axial force as 'cd' or as 'ca', not both")),
        (false, false) => {
            return Err(header_error(
                path,
                "missing column 'cd' (or 'ca', or the pair cd_power_off and cd_power_on)",
            ))
        }
        _ => {}
    }
    // Next to 'cn' or 'cl', a 'cn_alpha_per_rad' column is not a second normal
    // force but the linear slope the rate terms use (see TableAero).
    if has(Coef::Cn) && has(Coef::Cl) {
        return Err(header_error(
            path,
            "give the normal force one way: 'cn' (with 'ca'), 'cl' (with 'cd'), or 'cn_alpha_per_rad' alone",
        ));
    }
    if has(Coef::Cl) {
        if has(Coef::Ca) {
            return Err(header_error(
                path,
                "'cl' goes with 'cd' (wind axes); with 'ca' give 'cn'",
            ));
        }
        return Ok(ForceSet::DragLift);
    }
    if has(Coef::Cn) && has(Coef::Cd) {
        return Err(header_error(
            path,
            "'cn' goes with 'ca' (body axes); with 'cd' give 'cl' or 'cn_alpha_per_rad'",
        ));
    }
    Ok(ForceSet::AxialNormal)
}
