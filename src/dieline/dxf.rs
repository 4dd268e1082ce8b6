//! AutoCAD DXF (ASCII): read lines, arcs, polylines and block inserts; write a blank on layers CUT
//! and CREASE.

use std::collections::{BTreeMap, HashMap};
use std::rc::Rc;

use glam::{DAffine2, DVec2};

use super::lines::{
    arc_points, num, of_carton, placement, Dieline, FileUnit, ImportOptions, Role, MAX_CALLS,
};
use crate::error::{Error, ErrorCode as E};
use crate::model::CartonSpec;

const MAX_DEPTH: usize = 16;

struct Pair {
    code: i32,
    value: String,
    line: usize,
}

struct Record {
    kind: String,
    groups: Vec<Pair>,
    line: usize,
    /// An old-style POLYLINE's VERTEX records.
    vertices: Vec<Record>,
}

impl Record {
    fn text(&self, code: i32) -> Option<&str> {
        self.groups.iter().find(|p| p.code == code).map(|p| p.value.as_str())
    }

    fn number(&self, code: i32, label: &str) -> Result<Option<f64>, Error> {
        let Some(p) = self.groups.iter().find(|p| p.code == code) else { return Ok(None) };
        number(p, label).map(Some)
    }

    fn need(&self, code: i32, label: &str) -> Result<f64, Error> {
        self.number(code, label)?
            .ok_or_else(|| Error::new(E::Syntax, label, format!("group code {code} is missing")))
    }
}

fn number(p: &Pair, label: &str) -> Result<f64, Error> {
    let v: f64 = p.value.trim().parse().map_err(|_| {
        Error::new(E::Syntax, label, format!("line {}: \"{}\" is not a number", p.line, p.value.trim()))
    })?;
    if !v.is_finite() || v.abs() > 1e9 {
        return Err(Error::new(E::OutOfRange, label, format!("line {}: {v} is out of range", p.line)));
    }
    Ok(v)
}

fn pairs(text: &str) -> Result<Vec<Pair>, Error> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::with_capacity(lines.len() / 2);
    let mut k = 0;
    while k < lines.len() {
        let code_text = lines[k].trim();
        if code_text.is_empty() && k + 1 == lines.len() {
            break;
        }
        let code: i32 = code_text.parse().map_err(|_| {
            Error::new(
                E::Syntax,
                format!("line {}", k + 1),
                format!("\"{code_text}\" is not a DXF group code"),
            )
        })?;
        let value = lines.get(k + 1).ok_or_else(|| {
            Error::new(E::Syntax, format!("line {}", k + 1), "group code without a value (truncated file?)")
        })?;
        out.push(Pair { code, value: value.trim().to_owned(), line: k + 1 });
        k += 2;
    }
    Ok(out)
}

/// Splits pairs into records, each starting at a group code 0; an old-style POLYLINE takes the
/// VERTEX records that follow it, up to its SEQEND.
fn records(pairs: Vec<Pair>) -> Vec<Record> {
    let mut out: Vec<Record> = Vec::new();
    let mut open_polyline = false;
    for p in pairs {
        if p.code == 0 {
            let kind = p.value.to_ascii_uppercase();
            let r = Record { kind, groups: Vec::new(), line: p.line, vertices: Vec::new() };
            match r.kind.as_str() {
                "VERTEX" if open_polyline => {
                    if let Some(poly) = out.last_mut() {
                        poly.vertices.push(r);
                    }
                    continue;
                }
                "SEQEND" if open_polyline => {
                    open_polyline = false;
                    continue;
                }
                "POLYLINE" => open_polyline = true,
                _ => open_polyline = false,
            }
            out.push(r);
        } else if let Some(r) = out.last_mut() {
            match r.vertices.last_mut() {
                Some(v) => v.groups.push(p),
                None => r.groups.push(p),
            }
        }
    }
    out
}

struct Reader<'a> {
    options: &'a ImportOptions,
    layer_colours: HashMap<String, i64>,
    blocks: HashMap<String, Rc<Vec<Record>>>,
    block_bases: HashMap<String, DVec2>,
    ignored: BTreeMap<String, usize>,
    dieline: Dieline,
    inserts: usize,
}

/// Reads a DXF text into a dieline.
///
/// # Errors
/// Names the entity (`LINE #4 (line 120)`) at fault.
pub fn read(text: &str, options: &ImportOptions) -> Result<Dieline, Error> {
    let all = records(pairs(text)?);
    let mut unit = None;
    let mut section: Option<String> = None;
    let mut entities: Vec<Record> = Vec::new();
    let mut reader = Reader {
        options,
        layer_colours: HashMap::new(),
        blocks: HashMap::new(),
        block_bases: HashMap::new(),
        ignored: BTreeMap::new(),
        dieline: Dieline::default(),
        inserts: 0,
    };
    let mut block: Option<String> = None;
    let mut block_lists: HashMap<String, Vec<Record>> = HashMap::new();
    let mut saw_eof = false;
    for r in all {
        match r.kind.as_str() {
            "SECTION" => {
                section = r.text(2).map(str::to_ascii_uppercase);
                if section.as_deref() == Some("HEADER") {
                    // Header variables are groups of the SECTION record itself: 9 names a
                    // variable, the next pair is its value.
                    header_unit(&r.groups, &mut unit);
                }
            }
            "ENDSEC" => section = None,
            "EOF" => {
                saw_eof = true;
                break;
            }
            _ => match section.as_deref() {
                Some("HEADER") => header_unit(&r.groups, &mut unit),
                Some("TABLES") if r.kind == "LAYER" => {
                    if let Some(name) = r.text(2) {
                        let colour = r.number(62, "LAYER")?.unwrap_or(7.0).abs() as i64;
                        reader.layer_colours.insert(name.to_ascii_uppercase(), colour);
                    }
                }
                Some("BLOCKS") => match r.kind.as_str() {
                    "BLOCK" => {
                        let name = r.text(2).unwrap_or("").to_owned();
                        let base = DVec2::new(
                            r.number(10, "BLOCK")?.unwrap_or(0.0),
                            r.number(20, "BLOCK")?.unwrap_or(0.0),
                        );
                        reader.block_bases.insert(name.clone(), base);
                        block_lists.insert(name.clone(), Vec::new());
                        block = Some(name);
                    }
                    "ENDBLK" => block = None,
                    _ => {
                        if let Some(b) = &block {
                            block_lists.entry(b.clone()).or_default().push(r);
                        }
                    }
                },
                Some("ENTITIES") => entities.push(r),
                _ => {}
            },
        }
    }
    reader.blocks = block_lists.into_iter().map(|(name, items)| (name, Rc::new(items))).collect();
    if !saw_eof {
        reader.dieline.warnings.push("the file has no EOF record (truncated?)".to_owned());
    }
    let scale = match unit {
        None => {
            reader.dieline.warnings.push(
                "the file gives no $INSUNITS (R12 files have none): read as mm (set unit if not)".to_owned(),
            );
            1.0
        }
        Some((u, line)) => match insunits(&u) {
            Some(0.0) => {
                reader
                    .dieline
                    .warnings
                    .push("$INSUNITS is 0 (unitless): read as mm (set unit if not)".to_owned());
                1.0
            }
            Some(f) => {
                reader.dieline.unit = FileUnit::Named(f);
                f
            }
            None => {
                return Err(Error::new(
                    E::Unit,
                    format!("line {line}"),
                    format!(
                        "$INSUNITS {u} is not a length unit this reader knows (0 unitless, 1 in, 2 ft, 4 mm, \
                         5 cm, 6 m, 8 µin, 9 mil, 10 yd, 13 µm, 14 dm); give unit to read it"
                    ),
                ))
            }
        },
    };
    let top = DAffine2::from_scale(DVec2::splat(scale));
    for (k, r) in entities.iter().enumerate() {
        let label = label(r, &format!("#{}", k + 1), "");
        reader.entity(r, &top, &label, None, 0)?;
    }
    let ignored = std::mem::take(&mut reader.ignored);
    let mut d = reader.dieline;
    for (layer, n) in &ignored {
        d.left_out.push(format!(
            "layer {layer} ({n} entities) has no cut or crease role: ignored (map it in layers or colors)"
        ));
    }
    if d.segments.is_empty() {
        let layers: Vec<&str> = ignored.keys().map(String::as_str).collect();
        return Err(Error::new(
            E::Empty,
            "",
            if layers.is_empty() {
                "the file has no lines".to_owned()
            } else {
                format!(
                    "no cut or crease lines: layers {} were not recognised (map them in layers)",
                    layers.join(", ")
                )
            },
        ));
    }
    Ok(d)
}

/// Picks `$INSUNITS` out of header groups.
fn header_unit(groups: &[Pair], unit: &mut Option<(String, usize)>) {
    let mut it = groups.iter().peekable();
    while let Some(p) = it.next() {
        if p.code == 9 && p.value.eq_ignore_ascii_case("$INSUNITS") {
            if let Some(v) = it.peek() {
                *unit = Some((v.value.trim().to_owned(), v.line));
            }
        }
    }
}

/// Millimetres per unit of a `$INSUNITS` code (0 for unitless), for the length codes.
fn insunits(code: &str) -> Option<f64> {
    Some(match code.trim() {
        "0" => 0.0,
        "1" => 25.4,
        "2" => 304.8,
        "4" => 1.0,
        "5" => 10.0,
        "6" => 1000.0,
        "8" => 25.4e-6,
        "9" => 0.0254,
        "10" => 914.4,
        "13" => 0.001,
        "14" => 100.0,
        _ => return None,
    })
}

/// A layer's role from its name's words (split at anything not a letter or digit), in this order:
/// annotation words are ignored; half-cuts (`HALFCUT`, `HALF CUT`, `PARTIAL`) and bends fold like
/// creases; then creases; then cuts. Words match whole, or by the listed stems.
#[must_use]
pub fn layer_role(name: &str) -> Option<Role> {
    let upper = name.to_ascii_uppercase();
    let words: Vec<&str> =
        upper.split(|c: char| !c.is_ascii_alphanumeric()).filter(|w| !w.is_empty()).collect();
    let any = |set: &[&str]| words.iter().any(|w| set.contains(w));
    let stem = |stems: &[&str]| words.iter().any(|w| stems.iter().any(|s| w.starts_with(s)));
    let half_cut = any(&["HALFCUT", "HALFCUTS", "PARTIAL", "PARTIALCUT"])
        || words.windows(2).any(|w| w[0] == "HALF" && w[1].starts_with("CUT"));
    if any(&[
        "DIM",
        "DIMS",
        "DIMENSION",
        "DIMENSIONS",
        "INFO",
        "TEXT",
        "ANNO",
        "NOTE",
        "NOTES",
        "DEFPOINTS",
        "BLEED",
    ]) || stem(&["ANNOT", "PERF", "GUIDE", "COTA", "SANGR", "AUX"])
    {
        return Some(Role::Ignore);
    }
    if half_cut
        || any(&[
            "FOLD", "FOLDS", "FOLDING", "BEND", "BENDS", "BENDING", "SCORE", "SCORES", "SCORING", "RILL",
        ])
        || stem(&["CREAS", "RILL", "HEND", "DOBL", "PLEG"])
    {
        return Some(Role::Crease);
    }
    if any(&["CUT", "CUTS", "CUTTING", "KNIFE", "DIE", "CUTLINE", "CUTLINES"])
        || stem(&["CORT", "SCHNITT", "STANZ"])
    {
        return Some(Role::Cut);
    }
    None
}

fn label(r: &Record, index: &str, context: &str) -> String {
    match r.text(5) {
        Some(h) => format!("{} {index} (handle {h}, line {}){context}", r.kind, r.line),
        None => format!("{} {index} (line {}){context}", r.kind, r.line),
    }
}

impl Reader<'_> {
    fn role(&mut self, layer: &str, colour: Option<i64>) -> Role {
        let upper = layer.to_ascii_uppercase();
        if let Some((_, r)) = self.options.layers.iter().find(|(k, _)| k.eq_ignore_ascii_case(layer)) {
            return *r;
        }
        if let Some(r) = layer_role(layer) {
            return r;
        }
        let colour = colour.or_else(|| self.layer_colours.get(&upper).copied());
        if let Some(r) = colour.and_then(|c| self.options.colors.get(&c.to_string())) {
            return *r;
        }
        *self.ignored.entry(layer.to_owned()).or_default() += 1;
        Role::Ignore
    }

    /// Adds one entity's lines, mapped by `transform`; `inherit` is the INSERT's layer and colour.
    fn entity(
        &mut self,
        r: &Record,
        transform: &DAffine2,
        label: &str,
        inherit: Option<(&str, Option<i64>)>,
        depth: usize,
    ) -> Result<(), Error> {
        self.dieline.walk(|| label.to_owned())?;
        let mut layer = r.text(8).unwrap_or("0").to_owned();
        let mut colour = match r.number(62, label)? {
            None => None,
            Some(256.0) => None,
            Some(c) => Some(c.abs() as i64),
        };
        if let Some((l, c)) = inherit {
            if layer == "0" {
                layer = l.to_owned();
            }
            if colour == Some(0) || (colour.is_none() && layer == l) {
                colour = colour.filter(|&c| c != 0).or(c);
            }
        }
        let kind = r.kind.as_str();
        let geometric =
            matches!(kind, "LINE" | "ARC" | "CIRCLE" | "LWPOLYLINE" | "SPLINE" | "ELLIPSE" | "POLYLINE");
        if kind == "INSERT" {
            return self.insert(r, transform, label, (&layer, colour), depth);
        }
        if !geometric {
            return Ok(());
        }
        let role = self.role(&layer, colour);
        if role == Role::Ignore {
            return Ok(());
        }
        if matches!(kind, "SPLINE" | "ELLIPSE") {
            return Err(Error::new(
                E::Unsupported,
                label,
                format!("{kind} on layer {layer} is not read; explode it to lines and arcs"),
            ));
        }
        let flags = r.number(70, label)?.unwrap_or(0.0) as i64;
        if kind == "POLYLINE" && flags & (16 | 64) != 0 {
            return Err(Error::new(
                E::Unsupported,
                label,
                format!("POLYLINE on layer {layer} is a 3D mesh, not a dieline line; explode it"),
            ));
        }
        let t = *transform * ocs(r, label)?;
        let d = &mut self.dieline;
        match kind {
            "LINE" => {
                let a = DVec2::new(r.need(10, label)?, r.need(20, label)?);
                let b = DVec2::new(r.need(11, label)?, r.need(21, label)?);
                // LINE coordinates are world coordinates: no OCS.
                d.push(transform.transform_point2(a), transform.transform_point2(b), role, label)?;
            }
            "ARC" | "CIRCLE" => {
                let c = DVec2::new(r.need(10, label)?, r.need(20, label)?);
                let radius = r.need(40, label)?;
                if radius <= 0.0 {
                    return Err(Error::new(E::OutOfRange, label, format!("radius {radius}")));
                }
                let (a0, a1) = if kind == "ARC" {
                    (r.need(50, label)?.to_radians(), r.need(51, label)?.to_radians())
                } else {
                    (0.0, 0.0)
                };
                let p = |a: f64| c + DVec2::new(libm::cos(a), libm::sin(a)) * radius;
                if role == Role::Crease {
                    return Err(Error::new(
                        E::Unsupported,
                        label,
                        "a curved crease cannot fold a rigid panel",
                    ));
                }
                let pts = arc_points(c, p(a0), p(a1), true);
                for w in pts.windows(2) {
                    d.push(t.transform_point2(w[0]), t.transform_point2(w[1]), role, label)?;
                }
            }
            "POLYLINE" => {
                let mut verts: Vec<(DVec2, f64)> = Vec::new();
                for v in &r.vertices {
                    let p = DVec2::new(v.need(10, label)?, v.need(20, label)?);
                    verts.push((p, v.number(42, label)?.unwrap_or(0.0)));
                }
                self.polyline(&verts, flags & 1 == 1, role, &t, label)?;
            }
            _ => {
                // LWPOLYLINE: each 10 starts a vertex; 20 and 42 belong to the last one.
                let mut verts: Vec<(DVec2, f64)> = Vec::new();
                for p in &r.groups {
                    match p.code {
                        10 => verts.push((DVec2::new(number(p, label)?, 0.0), 0.0)),
                        20 => {
                            if let Some(v) = verts.last_mut() {
                                v.0.y = number(p, label)?;
                            }
                        }
                        42 => {
                            if let Some(v) = verts.last_mut() {
                                v.1 = number(p, label)?;
                            }
                        }
                        _ => {}
                    }
                }
                self.polyline(&verts, flags & 1 == 1, role, &t, label)?;
            }
        }
        Ok(())
    }

    /// Adds a polyline's pieces (straight, or arcs where a vertex has a bulge), mapped by `t`.
    fn polyline(
        &mut self,
        verts: &[(DVec2, f64)],
        closed: bool,
        role: Role,
        t: &DAffine2,
        label: &str,
    ) -> Result<(), Error> {
        let d = &mut self.dieline;
        let n = verts.len();
        let count = if closed { n } else { n.saturating_sub(1) };
        for k in 0..count {
            let ((a, bulge), (b, _)) = (verts[k], verts[(k + 1) % n]);
            if bulge.abs() < 1e-12 {
                d.push(t.transform_point2(a), t.transform_point2(b), role, label)?;
                continue;
            }
            if role == Role::Crease {
                return Err(Error::new(E::Unsupported, label, "a curved crease cannot fold a rigid panel"));
            }
            // Bulge = tan(θ/4), θ the arc's signed angle; the centre sits off the chord's middle
            // by (chord/2)·cot(θ/2), to the left for a counter-clockwise arc.
            let theta = 4.0 * libm::atan(bulge);
            let chord = b - a;
            let half = chord.length() * 0.5;
            if half <= 0.0 {
                continue;
            }
            let centre = (a + b) * 0.5 + chord.perp().normalize() * (half / libm::tan(theta * 0.5));
            let pts = arc_points(centre, a, b, bulge > 0.0);
            for w in pts.windows(2) {
                d.push(t.transform_point2(w[0]), t.transform_point2(w[1]), role, label)?;
            }
        }
        Ok(())
    }

    fn insert(
        &mut self,
        r: &Record,
        transform: &DAffine2,
        label: &str,
        inherit: (&str, Option<i64>),
        depth: usize,
    ) -> Result<(), Error> {
        let name = r.text(2).unwrap_or("").to_owned();
        // The block is shared, not copied, by each INSERT of it.
        let Some(items) = self.blocks.get(&name).map(Rc::clone) else {
            return Err(Error::new(
                E::Syntax,
                label,
                format!("inserts block \"{name}\", which is not defined"),
            ));
        };
        self.inserts += 1;
        if self.inserts > MAX_CALLS {
            return Err(Error::new(
                E::TooMany,
                label,
                format!("more than {MAX_CALLS} block inserts in all; this is not a single carton blank"),
            ));
        }
        if depth >= MAX_DEPTH {
            return Err(Error::new(
                E::Syntax,
                label,
                format!("blocks nest deeper than {MAX_DEPTH} (does block \"{name}\" insert itself?)"),
            ));
        }
        let cols = r.number(70, label)?.unwrap_or(1.0);
        let rows = r.number(71, label)?.unwrap_or(1.0);
        if cols > 1.0 || rows > 1.0 {
            return Err(Error::new(
                E::Unsupported,
                label,
                "an INSERT array (rows × columns) is not read; explode it",
            ));
        }
        let at = DVec2::new(r.number(10, label)?.unwrap_or(0.0), r.number(20, label)?.unwrap_or(0.0));
        let scale = DVec2::new(r.number(41, label)?.unwrap_or(1.0), r.number(42, label)?.unwrap_or(1.0));
        let angle = r.number(50, label)?.unwrap_or(0.0);
        let base = self.block_bases.get(&name).copied().unwrap_or(DVec2::ZERO);
        let local = placement(base, scale, angle, at);
        let t = *transform * ocs(r, label)? * local;
        for (k, item) in items.iter().enumerate() {
            let inner = label_in(item, k + 1, &name, label);
            self.entity(item, &t, &inner, Some(inherit), depth + 1)?;
        }
        Ok(())
    }
}

fn label_in(r: &Record, k: usize, block: &str, insert: &str) -> String {
    label(r, &format!("#{k} of block {block}"), &format!(", inserted by {insert}"))
}

/// The entity's object coordinate system in the plane: identity, or a mirror for extrusion −Z.
fn ocs(r: &Record, label: &str) -> Result<DAffine2, Error> {
    let (x, y) = (r.number(210, label)?.unwrap_or(0.0), r.number(220, label)?.unwrap_or(0.0));
    let z = r.number(230, label)?.unwrap_or(1.0);
    if x.abs() > 1e-9 || y.abs() > 1e-9 {
        return Err(Error::new(
            E::Unsupported,
            label,
            "the entity is not in the drawing plane (tilted extrusion)",
        ));
    }
    Ok(if z < 0.0 { DAffine2::from_scale(DVec2::new(-1.0, 1.0)) } else { DAffine2::IDENTITY })
}

/// The blank of `spec` as DXF (R12 LINEs, mm): cuts on layer CUT (white), creases on CREASE (blue).
#[must_use]
pub fn write(spec: &CartonSpec) -> String {
    let d = of_carton(spec);
    let mut out = String::new();
    let mut put = |code: i32, value: &str| {
        out.push_str(&format!("{code:>3}\n{value}\n"));
    };
    put(999, &format!("cartonfold {}: {}", env!("CARGO_PKG_VERSION"), spec.name.replace(['\n', '\r'], " ")));
    for (c, v) in [(0, "SECTION"), (2, "HEADER"), (9, "$ACADVER"), (1, "AC1009"), (9, "$INSUNITS"), (70, "4")]
    {
        put(c, v);
    }
    put(0, "ENDSEC");
    for (c, v) in [(0, "SECTION"), (2, "TABLES"), (0, "TABLE"), (2, "LAYER"), (70, "2")] {
        put(c, v);
    }
    for (name, colour) in [("CUT", "7"), ("CREASE", "5")] {
        for (c, v) in [(0, "LAYER"), (2, name), (70, "0"), (62, colour), (6, "CONTINUOUS")] {
            put(c, v);
        }
    }
    for (c, v) in [(0, "ENDTAB"), (0, "ENDSEC"), (0, "SECTION"), (2, "ENTITIES")] {
        put(c, v);
    }
    for s in &d.segments {
        put(0, "LINE");
        put(8, if s.role == Role::Crease { "CREASE" } else { "CUT" });
        for (c, v) in [(10, s.a.x), (20, s.a.y), (30, 0.0), (11, s.b.x), (21, s.b.y), (31, 0.0)] {
            put(c, &num(v));
        }
    }
    put(0, "ENDSEC");
    put(0, "EOF");
    out
}
