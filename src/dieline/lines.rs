//! A dieline as lines: the segments every reader makes of its file, the import options, and the
//! helpers the readers and writers share.

use std::collections::BTreeMap;

use glam::{DAffine2, DMat2, DVec2};
use serde::Serialize;

use crate::error::{Error, ErrorCode};
use crate::json::{At, Fields, Json, JsonError, Read};
use crate::model::CartonSpec;

/// The default thickness (mm) of a board whose file does not say.
pub const DEFAULT_THICKNESS: f64 = 2.0;
/// The default distance (mm) under which line ends are taken to meet; smaller for blanks under
/// 200 mm across (a two-thousandth of their size).
pub const DEFAULT_SNAP: f64 = 0.1;
/// The default crease offset (mm): the corpus's short creases, offset creases and shoulder
/// notches are 0.5–1 mm.
pub const DEFAULT_CREASE_OFFSET: f64 = 1.5;
/// The most straight pieces a dieline may have once its arcs are split (bounds the work).
pub const MAX_SEGMENTS: usize = 20_000;
/// The most SUB calls (CF2) or block INSERTs (DXF) a file may expand, nested ones included.
pub const MAX_CALLS: usize = 100_000;
/// The most points where lines meet or cross (bounds the arrangement's memory).
pub const MAX_SPLITS: usize = 200_000;
/// The most items (lines, arcs, entities: drawn or ignored) a file may expand to through its SUB
/// calls or block INSERTs: ignored items cost work too.
pub const MAX_WALKED: usize = 200_000;
/// The most pairs of lines lying near each other the arrangement examines (bounds its work and
/// memory before any split point is found: a pile of coincident lines makes no split points).
pub const MAX_NEAR_PAIRS: usize = 2_000_000;
/// The largest text accepted as a dieline file (bytes).
pub const MAX_FILE_BYTES: usize = 16 << 20;

/// What a line of a dieline does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    /// The knife cuts the board here.
    Cut,
    /// The board is creased (scored) here and folds.
    Crease,
    /// Not part of the blank (dimensions, text, perforations).
    Ignore,
}

/// Millimetres per one of `unit` (`mm`, `cm`, `m`, `in`, `ft`, `pt`, `um`, `nm`; FOLD and DXF names).
#[must_use]
pub fn unit_factor(unit: &str) -> Option<f64> {
    Some(match unit.to_ascii_lowercase().as_str() {
        "mm" => 1.0,
        "cm" => 10.0,
        "m" => 1000.0,
        "in" | "inch" => 25.4,
        "ft" => 304.8,
        "pt" => 25.4 / 72.0,
        "um" => 0.001,
        "nm" => 1e-6,
        _ => return None,
    })
}

/// The file formats `import` reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// FOLD v1.2 (JSON).
    Fold,
    /// CF2, the die-makers' ASCII format.
    Cf2,
    /// AutoCAD DXF (ASCII).
    Dxf,
}

impl Format {
    /// The format a file name's extension names (`.fold`, `.cf2`, `.dxf`, any case).
    #[must_use]
    pub fn from_path(path: &str) -> Option<Format> {
        let (_, ext) = path.rsplit_once('.')?;
        Format::parse(ext).ok()
    }

    /// Parses `fold`, `cf2` or `dxf`.
    ///
    /// # Errors
    /// Returns an [`Error`] for any other name.
    pub fn parse(name: &str) -> Result<Format, Error> {
        match name.to_ascii_lowercase().as_str() {
            "fold" => Ok(Format::Fold),
            "cf2" => Ok(Format::Cf2),
            "dxf" => Ok(Format::Dxf),
            _ => Err(Error::new(
                ErrorCode::BadOption,
                "format",
                format!("unknown format \"{name}\" (expected fold, cf2 or dxf)"),
            )),
        }
    }
}

/// How to read a dieline (every field optional; JSON camelCase).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct ImportOptions {
    /// The id of the panel that stays on the bench; default the largest panel.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base: Option<String>,
    /// Final fold angles (degrees, inside-up convention) by crease id, over the file's.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub angles: BTreeMap<String, f64>,
    /// The drawing shows the outside face: turn the blank over.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub flip: bool,
    /// Board thickness (mm); default the file's (FOLD `cartonfold:thickness`) or 2 mm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thickness: Option<f64>,
    /// Line ends closer than this (mm) meet; default 0.1 mm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub snap: Option<f64>,
    /// The carton's name; default the file's (CF2's MAIN name, FOLD's title; DXF has none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// CF2 line types: code → role, over the defaults 1 = cut, 2 = crease (others ignored).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub line_types: BTreeMap<String, Role>,
    /// DXF layers: name (any case) → role, over the name heuristics.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub layers: BTreeMap<String, Role>,
    /// DXF colours: AutoCAD colour index → role, for layers the names do not settle.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub colors: BTreeMap<String, Role>,
    /// The length unit of the file's coordinates (`mm`, `cm`, `m`, `in`, `ft`, `pt`), over what
    /// the file says; needed for a FOLD file without `frame_unit`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Millimetres per drawing unit, instead of `unit` (a unit-square crease pattern 300 mm wide:
    /// 300).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    /// How far (mm) a crease may stop short of a line and still be extended to it; with
    /// `snapOffsetCreases`, also how far off a panel edge a crease may sit and be moved onto it.
    /// Default 1.5 mm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crease_offset: Option<f64>,
    /// Move creases drawn up to `creaseOffset` off the panel edge at both ends (below a slot end,
    /// behind shoulder cuts) onto the edge, making those panels convex. Off by default: such
    /// offsets are the designer's allowance for the board's thickness, so that flaps stack (on
    /// the corpus's slotted case, moving them makes 11 pairs of flaps overlap in the folded box
    /// instead of 1), and a panel with a step is planned as one rigid body anyway.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub snap_offset_creases: bool,
}

impl Read for Role {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        match v {
            Json::String(s) if s == "cut" => Ok(Role::Cut),
            Json::String(s) if s == "crease" => Ok(Role::Crease),
            Json::String(s) if s == "ignore" => Ok(Role::Ignore),
            Json::String(s) => {
                Err(at.error(format!("unknown variant `{s}`, expected one of `cut`, `crease`, `ignore`")))
            }
            _ => Err(at.invalid_type(v, "`cut`, `crease` or `ignore`")),
        }
    }
}

impl Read for ImportOptions {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let names = [
            "base",
            "angles",
            "flip",
            "thickness",
            "snap",
            "name",
            "lineTypes",
            "layers",
            "colors",
            "unit",
            "scale",
            "creaseOffset",
            "snapOffsetCreases",
        ];
        let o = Fields::new(v, at, &names)?;
        Ok(ImportOptions {
            base: o.opt("base")?,
            angles: o.or_default("angles")?,
            flip: o.or_default("flip")?,
            thickness: o.opt("thickness")?,
            snap: o.opt("snap")?,
            name: o.opt("name")?,
            line_types: o.or_default("lineTypes")?,
            layers: o.or_default("layers")?,
            colors: o.or_default("colors")?,
            unit: o.opt("unit")?,
            scale: o.opt("scale")?,
            crease_offset: o.opt("creaseOffset")?,
            snap_offset_creases: o.or_default("snapOffsetCreases")?,
        })
    }
}

/// One straight piece of a dieline.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// One end (mm).
    pub a: DVec2,
    /// The other end (mm).
    pub b: DVec2,
    /// Cut or crease (ignored lines are never stored).
    pub role: Role,
    /// Where it comes from in the file: `line 12`, `LINE #5`, `edges[3]`.
    pub source: String,
    /// The fold angle the file gives (FOLD only), in the file's own up convention.
    pub angle: Option<f64>,
    /// The crease id the file gives (FOLD `edges_cartonfold:id`).
    pub id: Option<String>,
}

/// A label the file gives a face: the panel containing `point` is called `id`.
#[derive(Clone, Debug, PartialEq)]
pub struct FaceLabel {
    /// A point inside the face (mm).
    pub point: DVec2,
    /// The panel id.
    pub id: String,
}

/// A dieline read from a file: straight cut and crease segments, and what else the file says.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dieline {
    /// The drawing's name.
    pub name: String,
    /// The board thickness, when the file gives it (mm).
    pub thickness: Option<f64>,
    /// The base panel's id, when the file gives it.
    pub base: Option<String>,
    /// The cut and crease segments (mm).
    pub segments: Vec<Segment>,
    /// Panel names the file gives.
    pub faces: Vec<FaceLabel>,
    /// What the reader skipped or guessed.
    pub warnings: Vec<String>,
    /// How the file's coordinates (already in mm when the file names a unit) relate to mm.
    pub unit: FileUnit,
    /// Where the file labels this frame a folded form (FOLD `frame_classes`), if it does.
    pub folded_form: Option<String>,
    /// What the reader did not read (layers or line types without a role, records that draw no
    /// board): warnings, and named again in a refusal, where they are often the reason.
    pub left_out: Vec<String>,
    /// Items expanded so far (see [`MAX_WALKED`]).
    pub(crate) walked: usize,
}

/// What a file says of its length unit.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum FileUnit {
    /// The file names a unit: coordinates were converted to mm with this factor (mm per unit).
    Named(f64),
    /// The file names none, and its format's custom is mm (CF2 without UM/UI, DXF without
    /// `$INSUNITS` or with 0): read as mm, with a warning saying so.
    #[default]
    AssumedMm,
    /// The file names none and there is no custom (FOLD without `frame_unit`, or "unit"): the
    /// caller must give a unit or a scale.
    Missing,
}

impl Dieline {
    /// Counts one item the reader expands (drawn or not); more than [`MAX_WALKED`] are refused.
    pub(crate) fn walk(&mut self, source: impl FnOnce() -> String) -> Result<(), Error> {
        self.walked += 1;
        if self.walked > MAX_WALKED {
            return Err(Error::new(
                ErrorCode::TooMany,
                source(),
                format!(
                    "the file expands to more than {MAX_WALKED} lines and entities (ignored ones \
                     included) through its calls and inserts; this is not a single carton blank"
                ),
            ));
        }
        Ok(())
    }

    /// Adds segment `a`–`b`; a dieline with more than [`MAX_SEGMENTS`] pieces is refused.
    pub(crate) fn push(&mut self, a: DVec2, b: DVec2, role: Role, source: &str) -> Result<(), Error> {
        if role == Role::Ignore {
            return Ok(());
        }
        if self.segments.len() >= MAX_SEGMENTS {
            return Err(Error::new(
                ErrorCode::TooMany,
                source,
                format!("more than {MAX_SEGMENTS} line pieces; this is not a single carton blank"),
            ));
        }
        self.segments.push(Segment { a, b, role, source: source.to_owned(), angle: None, id: None });
        Ok(())
    }
}

/// The polyline of the arc from `a` to `b` about `centre` (ends exactly `a` and `b`).
pub(crate) fn arc_points(centre: DVec2, a: DVec2, b: DVec2, ccw: bool) -> Vec<DVec2> {
    let r = a.distance(centre);
    let a0 = libm::atan2(a.y - centre.y, a.x - centre.x);
    let a1 = libm::atan2(b.y - centre.y, b.x - centre.x);
    let tau = std::f64::consts::TAU;
    let mut sweep = if ccw { a1 - a0 } else { a0 - a1 };
    while sweep <= 1e-12 {
        sweep += tau;
    }
    // Pieces at most 10° and at most 0.05 mm off the arc.
    let by_sag = if r > 0.05 { 2.0 * libm::acos(1.0 - 0.05 / r) } else { tau };
    let step = by_sag.min(10f64.to_radians());
    let n = ((sweep / step).ceil() as usize).clamp(1, 360);
    let mut out = Vec::with_capacity(n + 1);
    out.push(a);
    for k in 1..n {
        let t = a0 + if ccw { 1.0 } else { -1.0 } * sweep * k as f64 / n as f64;
        out.push(centre + DVec2::new(libm::cos(t), libm::sin(t)) * r);
    }
    out.push(b);
    out
}

/// A carton's blank as a dieline: every outline edge a cut except where a crease lies on it.
#[must_use]
pub fn of_carton(spec: &CartonSpec) -> Dieline {
    let mut d = Dieline {
        name: spec.name.clone(),
        thickness: Some(spec.thickness),
        base: Some(spec.base.clone()),
        ..Dieline::default()
    };
    let creases: Vec<(DVec2, DVec2)> =
        spec.creases.iter().map(|c| (DVec2::from(c.line[0]), DVec2::from(c.line[1]))).collect();
    let mut cuts: Vec<(DVec2, DVec2)> = Vec::new();
    for p in &spec.panels {
        let n = p.outline.len();
        for k in 0..n {
            let (a, b) = (DVec2::from(p.outline[k]), DVec2::from(p.outline[(k + 1) % n]));
            let len = a.distance(b);
            if len <= 1e-9 {
                continue;
            }
            let dir = (b - a) / len;
            // The parts of a→b covered by creases, as parameter intervals.
            let mut covered: Vec<(f64, f64)> = creases
                .iter()
                .filter(|(p, q)| dir.perp_dot(*p - a).abs() < 1e-6 && dir.perp_dot(*q - a).abs() < 1e-6)
                .map(|(p, q)| {
                    let (s, t) = ((*p - a).dot(dir), (*q - a).dot(dir));
                    (s.min(t).max(0.0), s.max(t).min(len))
                })
                .filter(|(s, t)| t > s)
                .collect();
            covered.sort_by(|x, y| x.0.total_cmp(&y.0));
            let mut at = 0.0;
            for (s, t) in covered {
                if s > at + 1e-9 {
                    cuts.push((a + dir * at, a + dir * s));
                }
                at = f64::max(at, t);
            }
            if len > at + 1e-9 {
                cuts.push((a + dir * at, b));
            }
        }
    }
    // Two abutting panels draw their common cut twice; the knife cuts it once.
    let key = |p: DVec2, q: DVec2| {
        let (p, q) = if (p.x, p.y) <= (q.x, q.y) { (p, q) } else { (q, p) };
        [p.x, p.y, q.x, q.y].map(|v| (v * 1e6).round() as i64)
    };
    let mut seen = std::collections::HashSet::new();
    for (a, b) in cuts {
        if seen.insert(key(a, b)) {
            d.segments.push(Segment { a, b, role: Role::Cut, source: String::new(), angle: None, id: None });
        }
    }
    for (c, (a, b)) in spec.creases.iter().zip(creases) {
        d.segments.push(Segment {
            a,
            b,
            role: Role::Crease,
            source: String::new(),
            angle: Some(c.final_angle),
            id: Some(c.id.clone()),
        });
    }
    for p in &spec.panels {
        let pts: Vec<DVec2> = p.outline.iter().map(|v| DVec2::from(*v)).collect();
        d.faces.push(FaceLabel { point: crate::geometry::interior_point(&pts), id: p.id.clone() });
    }
    d
}

/// How a CF2 SUB call or a DXF INSERT places its lines: scales about `origin`, turns by
/// `degrees`, then moves `origin` to `to` (the turn's sine and cosine from libm, the same on
/// every platform).
pub(crate) fn placement(origin: DVec2, scale: DVec2, degrees: f64, to: DVec2) -> DAffine2 {
    let (s, c) = (libm::sin(degrees.to_radians()), libm::cos(degrees.to_radians()));
    let m = DMat2::from_cols(DVec2::new(c, s), DVec2::new(-s, c)) * DMat2::from_diagonal(scale);
    DAffine2 { matrix2: m, translation: to - m * origin }
}

/// Formats a length for a text file: shortest round-trip form, no `-0`.
pub(crate) fn num(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v}")
}
