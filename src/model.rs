//! The carton model: the `cartonfold/carton@1` spec, its validation, and the validated `Carton`.

use glam::DVec2;
use serde::Serialize;

use crate::cell::spec::{Cell, CellSpec};
use crate::decimal::Num;
use crate::error::{Error, ErrorCode};
use crate::geometry;
use crate::json::{At, Fields, Json, JsonError, Read};

/// The format tag every carton spec carries.
pub const CARTON_FORMAT: &str = "cartonfold/carton@1";
/// The largest number of creases a carton may have (folded sets are 64-bit masks).
pub const MAX_CREASES: usize = 64;
/// How far (mm) a crease end may lie from a panel outline and still be on it.
pub const ON_OUTLINE_TOLERANCE: f64 = 0.01;
/// The largest accepted length or thickness (mm): a 100 m blank is a typo, not a carton.
pub const MAX_LENGTH: f64 = 100_000.0;
/// The most vertices a panel outline may have (bounds the work of its checks).
pub const MAX_OUTLINE_VERTICES: usize = 1_024;
/// The most bytes of JSON a carton spec may have.
pub const MAX_JSON_BYTES: usize = 16 << 20;

/// A carton as written in JSON (`cartonfold/carton@1`): lengths in mm, angles in degrees.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct CartonSpec {
    /// Always [`CARTON_FORMAT`].
    pub format: String,
    /// A human name for the carton.
    pub name: String,
    /// Board thickness in mm.
    pub thickness: f64,
    /// The id of the panel that stays on the workbench.
    pub base: String,
    /// The panels in the flat layout.
    pub panels: Vec<PanelSpec>,
    /// The creases joining the panels.
    pub creases: Vec<CreaseSpec>,
    /// The workbench around the carton.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cell: Option<CellSpec>,
}

/// One panel: a simple outline in the flat layout's xy plane (mm); a non-convex one is one rigid
/// body made of convex pieces.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct PanelSpec {
    /// The panel's id, unique among panels and fixtures.
    pub id: String,
    /// Outline vertices, counter-clockwise (clockwise outlines are reoriented).
    pub outline: Vec<[f64; 2]>,
}

/// One crease: a segment on the common boundary of its parent and child panels.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct CreaseSpec {
    /// The crease's id, unique among creases.
    pub id: String,
    /// The panel nearer the base.
    pub parent: String,
    /// The panel the fold turns.
    pub child: String,
    /// The crease segment in the flat layout, either direction.
    pub line: [[f64; 2]; 2],
    /// The angle in the flat blank (degrees, positive = valley).
    pub initial: f64,
    /// The angle in the folded carton (degrees, positive = valley).
    #[serde(rename = "final")]
    pub final_angle: f64,
}

impl Read for CartonSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let names = ["format", "name", "thickness", "base", "panels", "creases", "cell"];
        let o = Fields::new(v, at, &names)?;
        Ok(CartonSpec {
            format: o.req("format")?,
            name: o.or_default("name")?,
            thickness: o.req("thickness")?,
            base: o.req("base")?,
            panels: o.req("panels")?,
            creases: o.req("creases")?,
            cell: o.opt("cell")?,
        })
    }
}

impl Read for PanelSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["id", "outline"])?;
        Ok(PanelSpec { id: o.req("id")?, outline: o.req("outline")? })
    }
}

impl Read for CreaseSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["id", "parent", "child", "line", "initial", "final"])?;
        Ok(CreaseSpec {
            id: o.req("id")?,
            parent: o.req("parent")?,
            child: o.req("child")?,
            line: o.req("line")?,
            initial: o.or_default("initial")?,
            final_angle: o.req("final")?,
        })
    }
}

/// Index of a panel in [`Carton::panels`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PanelId(pub u16);

/// Index of a crease in [`Carton::creases`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CreaseId(pub u8);

impl PanelId {
    /// The index as `usize`.
    #[must_use]
    pub fn index(self) -> usize {
        usize::from(self.0)
    }
}

impl CreaseId {
    /// The index as `usize`.
    #[must_use]
    pub fn index(self) -> usize {
        usize::from(self.0)
    }
    /// The crease's bit in a folded-set mask.
    #[must_use]
    pub fn bit(self) -> u64 {
        1u64 << self.0
    }
}

/// A validated panel.
#[derive(Clone, Debug)]
pub struct Panel {
    /// The user's id.
    pub id: String,
    /// Counter-clockwise simple outline (mm), without repeated or collinear vertices.
    pub outline: Vec<DVec2>,
    /// Convex counter-clockwise pieces whose union is the outline (one piece when it is convex).
    pub pieces: Vec<Vec<DVec2>>,
    /// The crease joining this panel to its parent; `None` for the base.
    pub parent_crease: Option<CreaseId>,
}

/// A validated crease.
#[derive(Clone, Debug)]
pub struct Crease {
    /// The user's id.
    pub id: String,
    /// The panel nearer the base.
    pub parent: PanelId,
    /// The panel this crease turns.
    pub child: PanelId,
    /// Start of the crease segment, oriented so that a positive rotation about `start → end`
    /// lifts the child off the table (valley).
    pub start: DVec2,
    /// End of the oriented crease segment.
    pub end: DVec2,
    /// Angle in the flat blank (degrees).
    pub initial: f64,
    /// Angle in the folded carton (degrees).
    pub final_angle: f64,
}

impl Crease {
    /// Whether the crease takes part in the sequence (it moves: `initial != final`).
    #[must_use]
    pub fn is_folded(&self) -> bool {
        self.initial != self.final_angle
    }
}

/// A validated fixture box.
#[derive(Clone, Debug)]
pub struct Fixture {
    /// The user's id.
    pub id: String,
    /// Lowest corner (mm).
    pub min: glam::DVec3,
    /// Highest corner (mm).
    pub max: glam::DVec3,
}

/// A validated carton: every reference resolved, outlines normalised, the tree ordered.
#[derive(Clone, Debug)]
pub struct Carton {
    /// The carton's name.
    pub(crate) name: String,
    /// Board thickness (mm).
    pub(crate) thickness: f64,
    /// The base panel.
    pub(crate) base: PanelId,
    /// Panels, in spec order.
    pub(crate) panels: Vec<Panel>,
    /// Creases, in spec order.
    pub(crate) creases: Vec<Crease>,
    /// Fixtures from the cell.
    pub(crate) fixtures: Vec<Fixture>,
    /// The robot cell, when the spec has one.
    pub(crate) cell: Option<Cell>,
    /// Panels parent-first (the base first).
    pub(crate) order: Vec<PanelId>,
    /// For each crease, the panels its fold moves (the child's subtree), as a bit mask over panels.
    pub(crate) moved: Vec<u128>,
    /// The spec this carton was built from (outlines as given).
    pub(crate) spec: CartonSpec,
}

impl Carton {
    // The validated carton is read through these; its fields are the crate's.
    /// The carton's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Board thickness (mm).
    #[must_use]
    pub fn thickness(&self) -> f64 {
        self.thickness
    }

    /// The base panel.
    #[must_use]
    pub fn base(&self) -> PanelId {
        self.base
    }

    /// Panels, in spec order.
    #[must_use]
    pub fn panels(&self) -> &[Panel] {
        &self.panels
    }

    /// Creases, in spec order.
    #[must_use]
    pub fn creases(&self) -> &[Crease] {
        &self.creases
    }

    /// Fixtures from the cell.
    #[must_use]
    pub fn fixtures(&self) -> &[Fixture] {
        &self.fixtures
    }

    /// The robot cell, when the spec has one.
    #[must_use]
    pub fn cell(&self) -> Option<&Cell> {
        self.cell.as_ref()
    }

    /// Panels parent-first (the base first).
    #[must_use]
    pub fn order(&self) -> &[PanelId] {
        &self.order
    }

    /// For each crease, the panels its fold moves (the child's subtree), as a bit mask over panels.
    #[must_use]
    pub fn moved(&self) -> &[u128] {
        &self.moved
    }

    /// The spec this carton was built from (outlines as given).
    #[must_use]
    pub fn spec(&self) -> &CartonSpec {
        &self.spec
    }

    /// Parses and validates a `cartonfold/carton@1` JSON text.
    ///
    /// # Errors
    /// Returns a [`Error`] naming the first offending field.
    pub fn from_json(text: &str) -> Result<Self, Error> {
        // 65 panels of 1,024 vertices are about 2 MB of JSON: more is not a carton, and is
        // refused before it is parsed.
        if text.len() > MAX_JSON_BYTES {
            return Err(Error::new(
                ErrorCode::TooMany,
                "",
                format!("{} bytes of JSON; a carton spec has at most {MAX_JSON_BYTES}", text.len()),
            ));
        }
        let spec: CartonSpec = crate::json::from_str(text).map_err(json_error)?;
        Self::from_spec(spec)
    }

    /// Validates a parsed spec.
    ///
    /// # Errors
    /// Returns a [`Error`] naming the first offending field.
    pub fn from_spec(spec: CartonSpec) -> Result<Self, Error> {
        validate(spec)
    }

    /// Looks a panel up by its user id.
    #[must_use]
    pub fn panel_by_id(&self, id: &str) -> Option<PanelId> {
        self.panels.iter().position(|p| p.id == id).map(|i| PanelId(i as u16))
    }

    /// Looks a crease up by its user id.
    #[must_use]
    pub fn crease_by_id(&self, id: &str) -> Option<CreaseId> {
        self.creases.iter().position(|c| c.id == id).map(|i| CreaseId(i as u8))
    }

    /// The creases that take part in the sequence, in spec order.
    pub fn folded_creases(&self) -> impl Iterator<Item = CreaseId> + '_ {
        self.creases.iter().enumerate().filter(|(_, c)| c.is_folded()).map(|(i, _)| CreaseId(i as u8))
    }

    /// This carton under another name (its spec's too).
    #[must_use]
    pub fn renamed(mut self, name: &str) -> Carton {
        name.clone_into(&mut self.name);
        name.clone_into(&mut self.spec.name);
        self
    }

    /// This carton with `cell` in place of its cell (fixtures included).
    ///
    /// # Errors
    /// Returns the cell's first offending field.
    pub fn with_cell(&self, cell: CellSpec) -> Result<Carton, Error> {
        let mut spec = self.spec.clone();
        spec.cell = Some(cell);
        Carton::from_spec(spec)
    }

    /// The blank's outline extents in the flat layout: (lowest corner, highest corner).
    #[must_use]
    pub fn extents(&self) -> (DVec2, DVec2) {
        outline_extents(&self.panels)
    }

    /// The mask of every crease that takes part in the sequence.
    #[must_use]
    pub fn full_mask(&self) -> u64 {
        self.folded_creases().fold(0, |m, c| m | c.bit())
    }

    /// The joint angle vector θ (degrees, per crease) of the state where `folded` are folded.
    #[must_use]
    pub fn angles(&self, folded: u64) -> Vec<f64> {
        self.creases
            .iter()
            .enumerate()
            .map(|(i, c)| if folded & (1 << i) != 0 { c.final_angle } else { c.initial })
            .collect()
    }
}

/// A document that is not a spec, as a spec error at the same path.
pub(crate) fn json_error(e: JsonError) -> Error {
    Error::new(e.code, e.path, e.message)
}

fn outline_extents(panels: &[Panel]) -> (DVec2, DVec2) {
    panels
        .iter()
        .flat_map(|p| p.outline.iter())
        .fold((DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        })
}

fn check_finite(value: f64, path: &str) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::new(ErrorCode::NotFinite, path, format!("{} is not a finite number", Num(value))))
    }
}

fn check_length(value: f64, path: &str) -> Result<(), Error> {
    check_finite(value, path)?;
    if value.abs() > MAX_LENGTH {
        return Err(Error::new(
            ErrorCode::OutOfRange,
            path,
            format!("{} mm is beyond ±{} mm", Num(value), Num(MAX_LENGTH)),
        ));
    }
    Ok(())
}

/// Checks that `id` is not empty and not among the ids `seen` so far (each with its path; at
/// most 65 of them, so a list, not a map), then adds it.
fn check_id(id: &str, path: &str, seen: &mut Vec<(String, String)>) -> Result<(), Error> {
    if id.is_empty() {
        return Err(Error::new(ErrorCode::BadId, path, "an id must not be empty"));
    }
    if let Some((_, first)) = seen.iter().find(|(s, _)| s == id) {
        return Err(Error::new(ErrorCode::BadId, path, format!("id \"{id}\" is already used by {first}")));
    }
    seen.push((id.to_owned(), path.to_owned()));
    Ok(())
}

/// Normalises an outline: finite, counter-clockwise, no repeated or collinear vertices, simple.
fn normalise_outline(points: &[[f64; 2]], path: &str) -> Result<Vec<DVec2>, Error> {
    for (k, p) in points.iter().enumerate() {
        check_length(p[0], &format!("{path}[{k}][0]"))?;
        check_length(p[1], &format!("{path}[{k}][1]"))?;
    }
    if points.len() > MAX_OUTLINE_VERTICES {
        return Err(Error::new(
            ErrorCode::TooMany,
            path,
            format!("{} vertices; an outline has at most {MAX_OUTLINE_VERTICES}", points.len()),
        ));
    }
    let mut pts: Vec<DVec2> = Vec::with_capacity(points.len());
    for p in points {
        let p = DVec2::new(p[0], p[1]);
        if pts.last().is_none_or(|q: &DVec2| q.distance(p) > 1e-9) {
            pts.push(p);
        }
    }
    while pts.len() > 1 && pts[0].distance(pts[pts.len() - 1]) <= 1e-9 {
        pts.pop();
    }
    if pts.len() < 3 {
        return Err(Error::new(ErrorCode::Degenerate, path, "an outline needs at least 3 distinct vertices"));
    }
    let area2 = geometry::area2(&pts);
    let extent = pts.iter().fold(0.0f64, |m, p| m.max(p.distance(pts[0])));
    if area2.abs() <= 1e-6 * extent.max(1.0) {
        return Err(Error::new(ErrorCode::Degenerate, path, "the outline has no area"));
    }
    if area2 < 0.0 {
        pts.reverse();
    }
    // Drop collinear vertices, then require the turns to add up to one revolution (a star
    // polygon winds twice) and no two edges to meet.
    let mut k = 0;
    while k < pts.len() && pts.len() > 3 {
        let n = pts.len();
        let (a, b, c) = (pts[(k + n - 1) % n], pts[k], pts[(k + 1) % n]);
        let turn = (b - a).perp_dot(c - b) / ((b - a).length() * (c - b).length());
        if turn.abs() < 1e-9 && (b - a).dot(c - b) > 0.0 {
            pts.remove(k);
        } else {
            k += 1;
        }
    }
    let n = pts.len();
    let mut total = 0.0;
    for k in 0..n {
        let (a, b, c) = (pts[(k + n - 1) % n], pts[k], pts[(k + 1) % n]);
        let (u, v) = (b - a, c - b);
        total += libm::atan2(u.perp_dot(v), u.dot(v));
    }
    if (total - std::f64::consts::TAU).abs() > 1e-6 || geometry::crosses_itself(&pts) {
        return Err(Error::new(ErrorCode::SelfCrossing, path, "the outline crosses itself"));
    }
    Ok(pts)
}

fn distance_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// Whether segment `a`–`b` lies on one edge of the outline.
fn on_outline(outline: &[DVec2], a: DVec2, b: DVec2) -> bool {
    outline_edge(outline, a, b).is_some()
}

pub(crate) use crate::geometry::centroid;

/// The edge of `outline` that segment `a`–`b` lies on: its start and end vertex.
fn outline_edge(outline: &[DVec2], a: DVec2, b: DVec2) -> Option<(DVec2, DVec2)> {
    let n = outline.len();
    (0..n).map(|k| (outline[k], outline[(k + 1) % n])).find(|&(p, q)| {
        distance_to_segment(a, p, q) <= ON_OUTLINE_TOLERANCE
            && distance_to_segment(b, p, q) <= ON_OUTLINE_TOLERANCE
    })
}

fn validate(spec: CartonSpec) -> Result<Carton, Error> {
    use ErrorCode as C;
    if spec.format != CARTON_FORMAT {
        return Err(Error::new(
            C::Format,
            "format",
            format!("expected \"{CARTON_FORMAT}\", found \"{}\"", spec.format),
        ));
    }
    check_finite(spec.thickness, "thickness")?;
    if spec.thickness <= 0.0 || spec.thickness > 1000.0 {
        return Err(Error::new(
            C::OutOfRange,
            "thickness",
            format!("{} mm must be in (0, 1000]", Num(spec.thickness)),
        ));
    }
    if spec.panels.is_empty() {
        return Err(Error::new(C::Degenerate, "panels", "a carton needs at least one panel"));
    }
    if spec.panels.len() > MAX_CREASES + 1 {
        return Err(Error::new(
            C::TooMany,
            "panels",
            format!("{} panels; at most {} are supported", spec.panels.len(), MAX_CREASES + 1),
        ));
    }
    if spec.creases.len() > MAX_CREASES {
        return Err(Error::new(
            C::TooMany,
            "creases",
            format!("{} creases; at most {MAX_CREASES} are supported", spec.creases.len()),
        ));
    }

    let mut ids = Vec::new();
    let mut panels = Vec::with_capacity(spec.panels.len());
    for (i, p) in spec.panels.iter().enumerate() {
        check_id(&p.id, &format!("panels[{i}].id"), &mut ids)?;
        let outline = normalise_outline(&p.outline, &format!("panels[{i}].outline"))?;
        let pieces = geometry::convex_pieces(&outline);
        panels.push(Panel { id: p.id.clone(), outline, pieces, parent_crease: None });
    }
    // At most 65 panels: a search, not a map.
    let panel_index = |id: &str| spec.panels.iter().position(|p| p.id == id).map(|i| PanelId(i as u16));
    let base = panel_index(&spec.base)
        .ok_or_else(|| Error::new(C::UnknownId, "base", format!("unknown panel \"{}\"", spec.base)))?;

    let mut crease_ids = Vec::new();
    let mut creases = Vec::with_capacity(spec.creases.len());
    for (i, c) in spec.creases.iter().enumerate() {
        let at = |field: &str| format!("creases[{i}].{field}");
        check_id(&c.id, &at("id"), &mut crease_ids)?;
        let parent = panel_index(&c.parent).ok_or_else(|| {
            Error::new(C::UnknownId, at("parent"), format!("unknown panel \"{}\"", c.parent))
        })?;
        let child = panel_index(&c.child)
            .ok_or_else(|| Error::new(C::UnknownId, at("child"), format!("unknown panel \"{}\"", c.child)))?;
        if parent == child {
            return Err(Error::new(
                C::NotATree,
                at("child"),
                format!("panel \"{}\" cannot be its own parent", c.child),
            ));
        }
        for (k, p) in c.line.iter().enumerate() {
            check_length(p[0], &format!("{}[{k}][0]", at("line")))?;
            check_length(p[1], &format!("{}[{k}][1]", at("line")))?;
        }
        let (a, b) = (DVec2::from(c.line[0]), DVec2::from(c.line[1]));
        if a.distance(b) <= ON_OUTLINE_TOLERANCE {
            return Err(Error::new(C::Degenerate, at("line"), "the crease has no length"));
        }
        for (who, panel) in [("parent", parent), ("child", child)] {
            let pp = &panels[panel.index()];
            if !on_outline(&pp.outline, a, b) {
                return Err(Error::new(
                    C::NotOnOutline,
                    at("line"),
                    format!("the crease is not on the outline of its {who} \"{}\"", pp.id),
                ));
            }
        }
        for (field, value) in [("initial", c.initial), ("final", c.final_angle)] {
            check_finite(value, &at(field))?;
            if value.abs() > 180.0 {
                return Err(Error::new(C::OutOfRange, at(field), format!("{}° is beyond ±180°", Num(value))));
            }
        }
        // Orient the axis so that a positive angle lifts the child: direction = n × z, with n the
        // in-plane normal pointing from the crease into the child. The child's outline runs
        // counter-clockwise, so the child lies left of the outline edge the crease is on.
        let dir = b - a;
        let (p, q) = outline_edge(&panels[child.index()].outline, a, b).unwrap_or((a, b));
        let (start, end) = if dir.dot(q - p) > 0.0 { (a, b) } else { (b, a) };
        if child == base {
            return Err(Error::new(
                C::NotATree,
                at("child"),
                format!("the base \"{}\" cannot be a child", spec.base),
            ));
        }
        if let Some(other) = panels[child.index()].parent_crease {
            return Err(Error::new(
                C::NotATree,
                at("child"),
                format!(
                    "panel \"{}\" already hangs from crease \"{}\"",
                    c.child,
                    spec.creases[other.index()].id
                ),
            ));
        }
        panels[child.index()].parent_crease = Some(CreaseId(i as u8));
        creases.push(Crease {
            id: c.id.clone(),
            parent,
            child,
            start,
            end,
            initial: c.initial,
            final_angle: c.final_angle,
        });
    }

    // Every panel but the base has one parent crease; walking up must reach the base.
    for (i, p) in panels.iter().enumerate() {
        if PanelId(i as u16) == base {
            continue;
        }
        let Some(first) = p.parent_crease else {
            return Err(Error::new(
                C::NotATree,
                format!("panels[{i}].id"),
                format!("panel \"{}\" is not joined to the base by any crease", p.id),
            ));
        };
        let mut at = PanelId(i as u16);
        let mut steps = 0;
        while at != base {
            let Some(c) = panels[at.index()].parent_crease else {
                return Err(Error::new(
                    C::NotATree,
                    format!("panels[{i}].id"),
                    format!("panel \"{}\" is not joined to the base by creases", p.id),
                ));
            };
            at = creases[c.index()].parent;
            steps += 1;
            if steps > panels.len() {
                return Err(Error::new(
                    C::NotATree,
                    format!("creases[{}]", first.index()),
                    format!("creases form a cycle through panel \"{}\"", p.id),
                ));
            }
        }
    }

    let mut fixtures = Vec::new();
    if let Some(cell) = &spec.cell {
        for (i, f) in cell.fixtures.iter().enumerate() {
            let at = |field: &str| format!("cell.fixtures[{i}].{field}");
            check_id(&f.id, &at("id"), &mut ids)?;
            for k in 0..3 {
                check_length(f.min[k], &format!("{}[{k}]", at("min")))?;
                check_length(f.max[k], &format!("{}[{k}]", at("max")))?;
                if f.max[k] - f.min[k] <= 0.0 {
                    return Err(Error::new(
                        C::Degenerate,
                        format!("{}[{k}]", at("max")),
                        "max must exceed min on every axis",
                    ));
                }
            }
            fixtures.push(Fixture { id: f.id.clone(), min: f.min.into(), max: f.max.into() });
        }
    }

    // Parent-first order and the subtree each crease moves.
    let mut order = vec![base];
    let mut k = 0;
    while k < order.len() {
        let p = order[k];
        for c in &creases {
            if c.parent == p {
                order.push(c.child);
            }
        }
        k += 1;
    }
    let mut moved = vec![0u128; creases.len()];
    for (ci, c) in creases.iter().enumerate() {
        for (pi, _) in panels.iter().enumerate() {
            let mut at = PanelId(pi as u16);
            loop {
                if at == c.child {
                    moved[ci] |= 1u128 << pi;
                    break;
                }
                match panels[at.index()].parent_crease {
                    Some(pc) => at = creases[pc.index()].parent,
                    None => break,
                }
            }
        }
    }

    let cell = match &spec.cell {
        Some(c) => Some(c.validate("cell", Some(outline_extents(&panels)))?),
        None => None,
    };

    Ok(Carton {
        name: spec.name.clone(),
        thickness: spec.thickness,
        base,
        panels,
        creases,
        fixtures,
        cell,
        order,
        moved,
        spec,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clockwise_outline_is_reoriented_and_collinear_points_dropped() {
        let pts = normalise_outline(&[[0.0, 0.0], [0.0, 10.0], [10.0, 10.0], [10.0, 5.0], [10.0, 0.0]], "o")
            .unwrap();
        assert_eq!(pts.len(), 4);
        let area2: f64 = (0..4).map(|i| pts[i].perp_dot(pts[(i + 1) % 4])).sum();
        assert!(area2 > 0.0);
    }

    #[test]
    fn star_outline_is_refused() {
        // A pentagram turns left at every vertex but winds twice.
        let star: Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                [libm::cos(a), libm::sin(a)]
            })
            .collect();
        let e = normalise_outline(&star, "o").unwrap_err();
        assert_eq!(e.code, ErrorCode::SelfCrossing);
    }
}
