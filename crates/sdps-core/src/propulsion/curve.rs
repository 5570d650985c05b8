//! Thrust-curve motors: RASP `.eng`, RockSim `.rse`, two-column CSV and
//! constant thrust, with `.eng` and `.rse` writers.
//!
//! A [`ThrustCurve`] is a list of (time, thrust) points, linearly interpolated and
//! zero outside its first and last time. The propellant drains in proportion to
//! the impulse delivered: `m_prop(t) = m0 (1 - I(t)/I_total)`, so the mass flow is
//! `m0 F(t)/I_total`.
//!
//! Formats:
//! - **RASP `.eng`** (the format of thrustcurve.org and OpenRocket): lines after
//!   ';' are comments. A header line `name diameter_mm length_mm delays
//!   propellant_kg total_kg manufacturer` is followed by `time_s thrust_n` lines;
//!   the next header line starts another motor, so a file may hold several
//!   motors ([`parse_eng`] returns all; [`select`] picks one by name). As in
//!   RASP and OpenRocket, a point (0, 0) is added when the first time is > 0.
//! - **RockSim `.rse`** (XML): only the `<engine ...>` attributes (`code`, `mfg`,
//!   `dia` and `len` in mm, `initWt` and `propWt` in g, `delays`) and the
//!   `<eng-data t=".." f=".." m=".."/>` points (s, N, g) are read; comments and
//!   other elements are skipped. This is a minimal tag scanner, not an XML parser
//!   (no entities other than the five predefined ones, no CDATA).
//! - **CSV**: `time_s,thrust_n[,...]`, an optional header line, '#' comment lines
//!   (whose `key=value` words are kept as metadata, e.g. OpenRocket's exports).
//!   A `mass_kg` column, if present, gives the loaded and propellant masses.
//!   Rows that repeat the previous row exactly are dropped. Points are taken as
//!   they are (no (0, 0) is added).
//!
//! Malformed input is rejected with the line number.

use std::path::Path;

use crate::error::{require_non_negative, require_positive, SdpsError, SdpsResult};

/// One instant of a thrust-curve motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSample {
    pub thrust_n: f64,
    /// Propellant mass flow, kg/s (>= 0).
    pub mass_flow_kg_s: f64,
    /// Propellant left, kg.
    pub propellant_mass_kg: f64,
    /// Impulse delivered since ignition, N s.
    pub impulse_ns: f64,
    /// True between the first and last point of the curve.
    pub burning: bool,
}

/// A tabulated thrust curve and its motor data.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustCurve {
    pub name: String,
    pub manufacturer: String,
    /// Motor diameter, m (0 when unknown).
    pub diameter_m: f64,
    /// Motor length, m (0 when unknown).
    pub length_m: f64,
    /// Ejection delays as written in the file ("6-10-14", "0", "P", ...).
    pub delays: String,
    pub propellant_mass_kg: f64,
    /// Loaded (launch) mass of the motor, kg.
    pub total_mass_kg: f64,
    /// `key=value` words of CSV comment lines.
    pub metadata: Vec<(String, String)>,
    time_s: Vec<f64>,
    thrust_n: Vec<f64>,
    cumulative_impulse_ns: Vec<f64>,
}

impl ThrustCurve {
    /// A curve from points with strictly increasing times >= 0 and thrust >= 0.
    pub fn new(
        name: impl Into<String>,
        points: &[(f64, f64)],
        propellant_mass_kg: f64,
        total_mass_kg: f64,
    ) -> SdpsResult<Self> {
        require_non_negative("motor.propellant_mass_kg", propellant_mass_kg)?;
        require_non_negative("motor.total_mass_kg", total_mass_kg)?;
        if points.len() < 2 {
            return Err(SdpsError::invalid(
                "motor.points",
                points.len(),
                "at least 2 thrust points",
            ));
        }
        let mut time_s = Vec::with_capacity(points.len());
        let mut thrust_n = Vec::with_capacity(points.len());
        for (i, &(t, f)) in points.iter().enumerate() {
            require_non_negative(&format!("motor.points[{i}].time_s"), t)?;
            require_non_negative(&format!("motor.points[{i}].thrust_n"), f)?;
            if let Some(&prev) = time_s.last() {
                if t <= prev {
                    return Err(SdpsError::invalid(
                        format!("motor.points[{i}].time_s"),
                        t,
                        format!("a time > {prev} s (increasing)"),
                    ));
                }
            }
            time_s.push(t);
            thrust_n.push(f);
        }
        let mut cum = vec![0.0; time_s.len()];
        for i in 1..time_s.len() {
            cum[i] = cum[i - 1] + 0.5 * (thrust_n[i] + thrust_n[i - 1]) * (time_s[i] - time_s[i - 1]);
        }
        if cum[cum.len() - 1] <= 0.0 {
            return Err(SdpsError::invalid(
                "motor.points",
                "all zero",
                "a curve with positive total impulse",
            ));
        }
        Ok(ThrustCurve {
            name: name.into(),
            manufacturer: String::new(),
            diameter_m: 0.0,
            length_m: 0.0,
            delays: String::new(),
            propellant_mass_kg,
            total_mass_kg,
            metadata: Vec::new(),
            time_s,
            thrust_n,
            cumulative_impulse_ns: cum,
        })
    }

    /// Constant thrust `thrust_n` from t = 0 to `burn_time_s`.
    pub fn constant(thrust_n: f64, burn_time_s: f64, propellant_mass_kg: f64) -> SdpsResult<Self> {
        require_positive("motor.thrust_n", thrust_n)?;
        require_positive("motor.burn_time_s", burn_time_s)?;
        Self::new(
            "constant",
            &[(0.0, thrust_n), (burn_time_s, thrust_n)],
            propellant_mass_kg,
            propellant_mass_kg,
        )
    }

    /// Times of the points, s (the curve's kinks, which the flight steps to exactly).
    pub fn times_s(&self) -> &[f64] {
        &self.time_s
    }

    /// The (time s, thrust N) points.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.time_s.iter().copied().zip(self.thrust_n.iter().copied()).collect()
    }

    /// Linearly interpolated thrust, N; zero outside the curve.
    pub fn thrust_at(&self, t_s: f64) -> f64 {
        let n = self.time_s.len();
        if !(t_s >= self.time_s[0] && t_s <= self.time_s[n - 1]) {
            return 0.0;
        }
        let i = (self.time_s.partition_point(|&x| x <= t_s).max(1) - 1).min(n - 2);
        let (t0, t1) = (self.time_s[i], self.time_s[i + 1]);
        let f = (t_s - t0) / (t1 - t0);
        self.thrust_n[i] + f * (self.thrust_n[i + 1] - self.thrust_n[i])
    }

    /// Impulse delivered from the start to `t_s`, N s (exact integral of the interpolant).
    pub fn impulse_to(&self, t_s: f64) -> f64 {
        let n = self.time_s.len();
        if t_s.is_nan() || t_s <= self.time_s[0] {
            return 0.0;
        }
        if t_s >= self.time_s[n - 1] {
            return self.cumulative_impulse_ns[n - 1];
        }
        let i = (self.time_s.partition_point(|&x| x <= t_s).max(1) - 1).min(n - 2);
        let f0 = self.thrust_n[i];
        self.cumulative_impulse_ns[i] + 0.5 * (f0 + self.thrust_at(t_s)) * (t_s - self.time_s[i])
    }

    /// Thrust and impulse delivered at `t_s` (inside the curve) from a single
    /// search of the points: the flight's hot path asks for both at once.
    #[inline]
    pub fn thrust_and_impulse(&self, t_s: f64) -> (f64, f64) {
        let n = self.time_s.len();
        if t_s.is_nan() || t_s <= self.time_s[0] {
            return (if t_s == self.time_s[0] { self.thrust_n[0] } else { 0.0 }, 0.0);
        }
        if t_s >= self.time_s[n - 1] {
            let f = if t_s == self.time_s[n - 1] {
                self.thrust_n[n - 1]
            } else {
                0.0
            };
            return (f, self.cumulative_impulse_ns[n - 1]);
        }
        let i = (self.time_s.partition_point(|&x| x <= t_s).max(1) - 1).min(n - 2);
        let (t0, t1) = (self.time_s[i], self.time_s[i + 1]);
        let f0 = self.thrust_n[i];
        let f = f0 + (t_s - t0) / (t1 - t0) * (self.thrust_n[i + 1] - f0);
        (f, self.cumulative_impulse_ns[i] + 0.5 * (f0 + f) * (t_s - t0))
    }

    /// Total impulse (trapezoid rule on the points), N s.
    pub fn total_impulse_ns(&self) -> f64 {
        *self.cumulative_impulse_ns.last().unwrap()
    }

    /// Time of the last point minus time of the first, s.
    pub fn burn_time_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1] - self.time_s[0]
    }

    /// Time of the last point, s.
    pub fn end_time_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1]
    }

    /// Total impulse / burn time, N.
    pub fn average_thrust_n(&self) -> f64 {
        self.total_impulse_ns() / self.burn_time_s()
    }

    pub fn peak_thrust_n(&self) -> f64 {
        self.thrust_n.iter().copied().fold(0.0, f64::max)
    }

    /// Thrust, mass flow and propellant left at `t_s`.
    pub fn sample(&self, t_s: f64) -> CurveSample {
        let total = self.total_impulse_ns();
        let impulse = self.impulse_to(t_s);
        let thrust = self.thrust_at(t_s);
        CurveSample {
            thrust_n: thrust,
            mass_flow_kg_s: self.propellant_mass_kg * thrust / total,
            propellant_mass_kg: (self.propellant_mass_kg * (1.0 - impulse / total)).max(0.0),
            impulse_ns: impulse,
            burning: t_s >= self.time_s[0] && t_s < self.end_time_s(),
        }
    }

    /// RASP `.eng` text of this motor (all points, header from the motor data).
    pub fn to_eng(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!("; {} written by sdps\n", self.name));
        let name = token(&self.name, "motor");
        let delays = token(&self.delays, "0");
        let mfg = token(&self.manufacturer, "sdps");
        s.push_str(&format!(
            "{name} {} {} {delays} {} {} {mfg}\n",
            short(self.diameter_m * 1000.0),
            short(self.length_m * 1000.0),
            short(self.propellant_mass_kg),
            short(self.total_mass_kg),
        ));
        for (t, f) in self.points() {
            s.push_str(&format!("   {t} {f}\n"));
        }
        s.push_str(";\n");
        s
    }

    /// RockSim `.rse` XML text of this motor (masses in g, lengths in mm; the
    /// `m` of each point is the propellant left, drained in proportion to impulse).
    pub fn to_rse(&self) -> String {
        let total = self.total_impulse_ns();
        let mut s = String::new();
        s.push_str("<engine-database>\n  <engine-list>\n");
        s.push_str(&format!(
            "    <engine code=\"{}\" mfg=\"{}\" dia=\"{}\" len=\"{}\" initWt=\"{}\" propWt=\"{}\" delays=\"{}\" \
             Itot=\"{}\" avgThrust=\"{}\" peakThrust=\"{}\" burn-time=\"{}\" Type=\"single-use\" auto-calc-mass=\"0\" \
             auto-calc-cg=\"1\">\n",
            xml_escape(&self.name),
            xml_escape(&self.manufacturer),
            short(self.diameter_m * 1000.0),
            short(self.length_m * 1000.0),
            short(self.total_mass_kg * 1000.0),
            short(self.propellant_mass_kg * 1000.0),
            xml_escape(if self.delays.is_empty() { "0" } else { &self.delays }),
            short(total),
            short(self.average_thrust_n()),
            short(self.peak_thrust_n()),
            short(self.burn_time_s()),
        ));
        s.push_str("      <comments>written by sdps</comments>\n      <data>\n");
        let cg = short(self.length_m * 500.0);
        for (i, (t, f)) in self.points().into_iter().enumerate() {
            let m = self.propellant_mass_kg * 1000.0 * (1.0 - self.cumulative_impulse_ns[i] / total);
            s.push_str(&format!(
                "        <eng-data t=\"{t}\" f=\"{f}\" m=\"{}\" cg=\"{cg}\"/>\n",
                short(m.max(0.0))
            ));
        }
        s.push_str("      </data>\n    </engine>\n  </engine-list>\n</engine-database>\n");
        s
    }
}

fn token(s: &str, default: &str) -> String {
    let t: String = s.split_whitespace().collect::<Vec<_>>().join("-");
    if t.is_empty() {
        default.to_string()
    } else {
        t
    }
}

/// Decimal with at most 6 decimals, trailing zeros removed.
fn short(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.to_string()
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

fn xml_unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

fn num(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

/// Picks the motor called `name` (case-insensitive) from `curves`.
pub fn select<'a>(curves: &'a [ThrustCurve], name: &str) -> SdpsResult<&'a ThrustCurve> {
    curves
        .iter()
        .find(|c| c.name.eq_ignore_ascii_case(name.trim()))
        .ok_or_else(|| {
            let names: Vec<&str> = curves.iter().map(|c| c.name.as_str()).collect();
            SdpsError::invalid(
                "motor.name",
                name,
                format!("one of the motors in the file: {}", names.join(", ")),
            )
        })
}

/// Reads a motor file by extension: `.eng`, `.rse` or `.csv`.
pub fn load_file(path: &Path) -> SdpsResult<Vec<ThrustCurve>> {
    let text = std::fs::read_to_string(path).map_err(|e| SdpsError::file(path, None, format!("cannot read: {e}")))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let src = path.display().to_string();
    match ext.as_str() {
        "eng" => parse_eng(&text, &src),
        "rse" => parse_rse(&text, &src),
        "csv" | "txt" => {
            let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("csv");
            Ok(vec![parse_csv(&text, &src, stem)?])
        }
        _ => Err(SdpsError::file(
            path,
            None,
            "unknown motor file type: expected .eng, .rse or .csv",
        )),
    }
}

struct Pending {
    line: usize,
    curve_meta: (String, f64, f64, String, f64, f64, String),
    points: Vec<(f64, f64)>,
    point_lines: Vec<usize>,
}

fn finish(source: &str, p: Pending, add_origin: bool) -> SdpsResult<ThrustCurve> {
    let (name, dia_mm, len_mm, delays, prop_kg, total_kg, mfg) = p.curve_meta;
    if p.points.is_empty() {
        return Err(SdpsError::file(
            source,
            Some(p.line),
            format!("motor '{name}' has no thrust points"),
        ));
    }
    for w in 1..p.points.len() {
        if p.points[w].0 <= p.points[w - 1].0 {
            return Err(SdpsError::file(
                source,
                Some(p.point_lines[w]),
                format!(
                    "time {} s does not increase (previous {} s)",
                    p.points[w].0,
                    p.points[w - 1].0
                ),
            ));
        }
    }
    let mut pts = p.points;
    if add_origin && pts[0].0 > 0.0 {
        pts.insert(0, (0.0, 0.0));
    }
    let mut c = ThrustCurve::new(name, &pts, prop_kg, total_kg)
        .map_err(|e| SdpsError::file(source, Some(p.line), e.to_string()))?;
    c.manufacturer = mfg;
    c.diameter_m = dia_mm / 1000.0;
    c.length_m = len_mm / 1000.0;
    c.delays = delays;
    Ok(c)
}

/// Parses a RASP `.eng` file; returns every motor in it.
pub fn parse_eng(text: &str, source: &str) -> SdpsResult<Vec<ThrustCurve>> {
    let mut out = Vec::new();
    let mut cur: Option<Pending> = None;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let content = raw.split(';').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let tok: Vec<&str> = content.split_whitespace().collect();
        let is_header = tok.len() >= 7 && num(tok[0]).is_none();
        if is_header {
            if let Some(p) = cur.take() {
                out.push(finish(source, p, true)?);
            }
            let field = |k: usize, what: &str| -> SdpsResult<f64> {
                num(tok[k]).filter(|v| *v >= 0.0).ok_or_else(|| {
                    SdpsError::file(
                        source,
                        Some(line_no),
                        format!("header field {} ({what}) '{}' is not a number >= 0", k + 1, tok[k]),
                    )
                })
            };
            let meta = (
                tok[0].to_string(),
                field(1, "diameter_mm")?,
                field(2, "length_mm")?,
                tok[3].to_string(),
                field(4, "propellant_kg")?,
                field(5, "total_kg")?,
                tok[6..].join(" "),
            );
            cur = Some(Pending {
                line: line_no,
                curve_meta: meta,
                points: Vec::new(),
                point_lines: Vec::new(),
            });
            continue;
        }
        let Some(p) = cur.as_mut() else {
            return Err(SdpsError::file(
                source,
                Some(line_no),
                "expected a motor header: name diameter_mm length_mm delays propellant_kg total_kg manufacturer",
            ));
        };
        let (t, f) = match (
            tok.len(),
            tok.first().and_then(|s| num(s)),
            tok.get(1).and_then(|s| num(s)),
        ) {
            (2, Some(t), Some(f)) => (t, f),
            _ => {
                return Err(SdpsError::file(
                    source,
                    Some(line_no),
                    format!("expected 'time_s thrust_n', found '{content}'"),
                ));
            }
        };
        if t < 0.0 || f < 0.0 {
            return Err(SdpsError::file(source, Some(line_no), "time and thrust must be >= 0"));
        }
        p.points.push((t, f));
        p.point_lines.push(line_no);
    }
    if let Some(p) = cur.take() {
        out.push(finish(source, p, true)?);
    }
    if out.is_empty() {
        return Err(SdpsError::file(source, None, "no motor found"));
    }
    Ok(out)
}

/// Attributes of one tag, or an error message.
fn parse_attributes(s: &str) -> Result<Vec<(String, String)>, String> {
    let mut out = Vec::new();
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if i >= b.len() {
            break;
        }
        let start = i;
        while i < b.len() && b[i] != b'=' && !b[i].is_ascii_whitespace() {
            i += 1;
        }
        let key = &s[start..i];
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if i >= b.len() || b[i] != b'=' {
            return Err(format!("attribute '{key}' has no value"));
        }
        i += 1;
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if i >= b.len() || (b[i] != b'"' && b[i] != b'\'') {
            return Err(format!("attribute '{key}': value must be quoted"));
        }
        let q = b[i];
        i += 1;
        let vstart = i;
        while i < b.len() && b[i] != q {
            i += 1;
        }
        if i >= b.len() {
            return Err(format!("attribute '{key}': unterminated quote"));
        }
        out.push((key.to_string(), xml_unescape(&s[vstart..i])));
        i += 1;
    }
    Ok(out)
}

/// Parses a RockSim `.rse` file; returns every `<engine>` in it.
pub fn parse_rse(text: &str, source: &str) -> SdpsResult<Vec<ThrustCurve>> {
    let mut out = Vec::new();
    let mut cur: Option<Pending> = None;
    let mut pos = 0;
    // Line numbers counted incrementally (tags come in order): counting from
    // the file's start at every tag made a 60,000-point file quadratic.
    let (mut counted_to, mut line) = (0usize, 1usize);
    while let Some(off) = text[pos..].find('<') {
        let start = pos + off;
        let rest = &text[start..];
        line += text.as_bytes()[counted_to..start]
            .iter()
            .filter(|&&c| c == b'\n')
            .count();
        counted_to = start;
        let skip_to = |end_pat: &str| -> SdpsResult<usize> {
            rest.find(end_pat).map(|e| start + e + end_pat.len()).ok_or_else(|| {
                SdpsError::file(
                    source,
                    Some(line),
                    format!("unterminated construct: missing '{end_pat}'"),
                )
            })
        };
        if rest.starts_with("<!--") {
            pos = skip_to("-->")?;
            continue;
        }
        if rest.starts_with("<?") {
            pos = skip_to("?>")?;
            continue;
        }
        if rest.starts_with("<![CDATA[") || rest.starts_with("<!") {
            pos = skip_to(">")?;
            continue;
        }
        let end = rest
            .find('>')
            .ok_or_else(|| SdpsError::file(source, Some(line), "unterminated tag: missing '>'"))?;
        let inner = &rest[1..end];
        pos = start + end + 1;
        if let Some(close) = inner.strip_prefix('/') {
            if close.trim().eq_ignore_ascii_case("engine") {
                let p = cur
                    .take()
                    .ok_or_else(|| SdpsError::file(source, Some(line), "</engine> without <engine>"))?;
                out.push(finish(source, p, true)?);
            }
            continue;
        }
        let self_closing = inner.ends_with('/');
        let inner = inner.trim_end_matches('/');
        let name_end = inner.find(|c: char| c.is_ascii_whitespace()).unwrap_or(inner.len());
        let tag = &inner[..name_end];
        let attrs = || parse_attributes(&inner[name_end..]).map_err(|m| SdpsError::file(source, Some(line), m));
        let get = |a: &[(String, String)], k: &str| {
            a.iter()
                .find(|(n, _)| n.eq_ignore_ascii_case(k))
                .map(|(_, v)| v.clone())
        };
        match tag.to_ascii_lowercase().as_str() {
            "comments" if !self_closing => {
                pos = skip_to("</comments>")?;
            }
            "engine" => {
                if cur.is_some() {
                    return Err(SdpsError::file(source, Some(line), "<engine> inside another <engine>"));
                }
                let a = attrs()?;
                let need = |k: &str, unit_div: f64| -> SdpsResult<f64> {
                    let v = get(&a, k).ok_or_else(|| {
                        SdpsError::file(source, Some(line), format!("<engine> has no '{k}' attribute"))
                    })?;
                    num(&v).filter(|x| *x >= 0.0).map(|x| x / unit_div).ok_or_else(|| {
                        SdpsError::file(
                            source,
                            Some(line),
                            format!("<engine> attribute {k}=\"{v}\" is not a number >= 0"),
                        )
                    })
                };
                let code = get(&a, "code")
                    .ok_or_else(|| SdpsError::file(source, Some(line), "<engine> has no 'code' attribute"))?;
                let meta = (
                    code,
                    need("dia", 1.0)?,
                    need("len", 1.0)?,
                    get(&a, "delays").unwrap_or_default(),
                    need("propWt", 1000.0)?,
                    need("initWt", 1000.0)?,
                    get(&a, "mfg").unwrap_or_default(),
                );
                cur = Some(Pending {
                    line,
                    curve_meta: meta,
                    points: Vec::new(),
                    point_lines: Vec::new(),
                });
                if self_closing {
                    return Err(SdpsError::file(source, Some(line), "<engine/> has no data"));
                }
            }
            "eng-data" => {
                let p = cur
                    .as_mut()
                    .ok_or_else(|| SdpsError::file(source, Some(line), "<eng-data> outside <engine>"))?;
                let a = attrs()?;
                let val = |k: &str| -> SdpsResult<f64> {
                    let v = get(&a, k).ok_or_else(|| {
                        SdpsError::file(source, Some(line), format!("<eng-data> has no '{k}' attribute"))
                    })?;
                    num(&v).filter(|x| *x >= 0.0).ok_or_else(|| {
                        SdpsError::file(
                            source,
                            Some(line),
                            format!("<eng-data> {k}=\"{v}\" is not a number >= 0"),
                        )
                    })
                };
                let (t, f) = (val("t")?, val("f")?);
                p.points.push((t, f));
                p.point_lines.push(line);
            }
            _ => {}
        }
    }
    if let Some(p) = cur {
        return Err(SdpsError::file(source, Some(p.line), "<engine> is not closed"));
    }
    if out.is_empty() {
        return Err(SdpsError::file(source, None, "no <engine> found"));
    }
    Ok(out)
}

/// Parses a CSV thrust curve `time_s,thrust_n[,...]` (see the module notes).
pub fn parse_csv(text: &str, source: &str, name: &str) -> SdpsResult<ThrustCurve> {
    let mut metadata = Vec::new();
    let mut header: Option<Vec<String>> = None;
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let mut masses: Vec<f64> = Vec::new();
    let mut mass_col: Option<usize> = None;
    let mut first_data_line = None;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim().trim_start_matches('\u{feff}');
        if line.is_empty() {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            for w in c.split_whitespace() {
                if let Some((k, v)) = w.split_once('=') {
                    metadata.push((k.to_string(), v.trim_end_matches(',').to_string()));
                }
            }
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if header.is_none() && pts.is_empty() && num(fields[0]).is_none() {
            let h: Vec<String> = fields.iter().map(|s| s.to_ascii_lowercase()).collect();
            mass_col = h.iter().position(|s| s == "mass_kg");
            header = Some(h);
            continue;
        }
        if fields.len() < 2 {
            return Err(SdpsError::file(
                source,
                Some(line_no),
                format!("expected 'time_s,thrust_n', found '{line}'"),
            ));
        }
        let (t, f) = match (num(fields[0]), num(fields[1])) {
            (Some(t), Some(f)) if t >= 0.0 && f >= 0.0 => (t, f),
            _ => {
                return Err(SdpsError::file(
                    source,
                    Some(line_no),
                    format!("expected two numbers >= 0 (time_s, thrust_n), found '{line}'"),
                ))
            }
        };
        if let Some(&(pt, pf)) = pts.last() {
            if t == pt && f == pf {
                continue; // exact repeat of the previous row
            }
            if t <= pt {
                return Err(SdpsError::file(
                    source,
                    Some(line_no),
                    format!("time {t} s does not increase (previous {pt} s)"),
                ));
            }
        }
        if let Some(mc) = mass_col {
            let m = fields.get(mc).and_then(|s| num(s)).ok_or_else(|| {
                SdpsError::file(
                    source,
                    Some(line_no),
                    format!("column {} (mass_kg) is not a number", mc + 1),
                )
            })?;
            masses.push(m);
        }
        first_data_line.get_or_insert(line_no);
        pts.push((t, f));
    }
    if pts.len() < 2 {
        return Err(SdpsError::file(source, first_data_line, "fewer than 2 thrust points"));
    }
    let (prop, total) = match (masses.first(), masses.last()) {
        (Some(&m0), Some(&m1)) if m0 >= m1 => (m0 - m1, m0),
        _ => (0.0, 0.0),
    };
    let mut c = ThrustCurve::new(name, &pts, prop, total)
        .map_err(|e| SdpsError::file(source, first_data_line, e.to_string()))?;
    let meta = |k: &str| metadata.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone());
    if let Some(d) = meta("designation") {
        c.name = d;
    }
    if let Some(m) = meta("manufacturer") {
        c.manufacturer = m;
    }
    if let Some(d) = meta("diameter_m").and_then(|v| num(&v)) {
        c.diameter_m = d;
    }
    if let Some(l) = meta("length_m").and_then(|v| num(&v)) {
        c.length_m = l;
    }
    c.metadata = metadata;
    Ok(c)
}
