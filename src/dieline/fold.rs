//! FOLD v1.2 (the origami community's JSON format): crease patterns in, a carton's blank and a fold
//! sequence out.

use serde_json::{json, Map, Value};

use super::arrangement::{arrange, Tolerances};
use super::lines::{of_carton, unit_factor, Dieline, FaceLabel, FileUnit, Role, Segment, MAX_SEGMENTS};
use crate::error::{Error, ErrorCode as E};
use crate::kinematics::poses;
use crate::model::Carton;
use crate::order::parse_order;

/// The FOLD spec version written.
pub const FOLD_SPEC: f64 = 1.2;

fn syntax(at: impl Into<String>, message: impl Into<String>) -> Error {
    Error::new(E::Syntax, at, message)
}

fn number(v: &Value, at: &str) -> Result<f64, Error> {
    let x = v.as_f64().ok_or_else(|| syntax(at, format!("expected a number, found {v}")))?;
    if !x.is_finite() || x.abs() > 1e9 {
        return Err(Error::new(E::OutOfRange, at, format!("{x} is out of range")));
    }
    Ok(x)
}

fn array<'a>(frame: &'a Map<String, Value>, key: &str) -> Result<Option<&'a Vec<Value>>, Error> {
    match frame.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Array(a)) => Ok(Some(a)),
        Some(v) => Err(syntax(key, format!("expected an array, found {v}"))),
    }
}

/// Reads a FOLD text into a dieline.
///
/// # Errors
/// Names the field (`edges_assignment[4]`) at fault.
pub fn read(text: &str) -> Result<Dieline, Error> {
    let root: Value = serde_json::from_str(text).map_err(|e| syntax("", format!("not FOLD JSON: {e}")))?;
    let Value::Object(root) = root else {
        return Err(syntax("", "a FOLD file is a JSON object"));
    };
    let mut frame = &root;
    let mut prefix = String::new();
    if !root.contains_key("vertices_coords") {
        if let Some(frames) = array(&root, "file_frames")? {
            if let Some((k, Value::Object(f))) =
                frames.iter().enumerate().find(|(_, f)| f.get("vertices_coords").is_some())
            {
                frame = f;
                prefix = format!("file_frames[{k}].");
            }
        }
    }
    let at = |key: &str| format!("{prefix}{key}");
    let mut d = Dieline::default();
    let scale = match frame.get("frame_unit").or(root.get("frame_unit")) {
        // FOLD's default unit is "unit": unitless, usually a unit square.
        None | Some(Value::Null) => {
            d.unit = FileUnit::Missing;
            1.0
        }
        Some(Value::String(u)) if u == "unit" => {
            d.unit = FileUnit::Missing;
            1.0
        }
        Some(Value::String(u)) => {
            let f = unit_factor(u).ok_or_else(|| {
                Error::new(E::Unit, at("frame_unit"), format!("\"{u}\" is not a FOLD length unit"))
            })?;
            d.unit = FileUnit::Named(f);
            f
        }
        Some(v) => return Err(syntax(at("frame_unit"), format!("expected a string, found {v}"))),
    };
    let classes = |f: &Map<String, Value>| match f.get("frame_classes") {
        Some(Value::Array(a)) => a.iter().any(|c| c.as_str() == Some("foldedForm")),
        _ => false,
    };
    if classes(frame) {
        d.folded_form = Some(at("frame_classes"));
    }
    for key in ["file_title", "frame_title"] {
        if let Some(Value::String(s)) = frame.get(key).or(root.get(key)) {
            if d.name.is_empty() {
                d.name.clone_from(s);
            }
        }
    }
    if let Some(v) = root.get("cartonfold:thickness") {
        d.thickness = Some(number(v, "cartonfold:thickness")?);
    }
    if let Some(Value::String(b)) = root.get("cartonfold:base") {
        d.base = Some(b.clone());
    }

    let coords = array(frame, "vertices_coords")?.ok_or_else(|| syntax(at("vertices_coords"), "missing"))?;
    let mut vertices = Vec::with_capacity(coords.len());
    for (k, c) in coords.iter().enumerate() {
        let here = at(&format!("vertices_coords[{k}]"));
        let Value::Array(xy) = c else { return Err(syntax(here, "expected [x, y]")) };
        if xy.len() < 2 || xy.len() > 3 {
            return Err(syntax(here, format!("expected 2 or 3 coordinates, found {}", xy.len())));
        }
        let x = number(&xy[0], &here)?;
        let y = number(&xy[1], &here)?;
        if xy.len() == 3 && number(&xy[2], &here)?.abs() > 1e-9 {
            return Err(Error::new(
                E::Unsupported,
                here,
                "the vertex is off the plane (z ≠ 0): import the flat crease pattern, not a folded form",
            ));
        }
        vertices.push(glam::DVec2::new(x, y) * scale);
    }
    let vertex = |v: &Value, here: &str| -> Result<usize, Error> {
        let i = v.as_u64().ok_or_else(|| syntax(here, format!("expected a vertex index, found {v}")))?;
        usize::try_from(i)
            .ok()
            .filter(|&i| i < vertices.len())
            .ok_or_else(|| syntax(here, format!("vertex {i} does not exist ({} vertices)", vertices.len())))
    };
    let edges = array(frame, "edges_vertices")?.ok_or_else(|| syntax(at("edges_vertices"), "missing"))?;
    let assignment = array(frame, "edges_assignment")?.ok_or_else(|| {
        syntax(at("edges_assignment"), "missing: without it cuts and creases cannot be told apart")
    })?;
    if assignment.len() != edges.len() {
        return Err(syntax(
            at("edges_assignment"),
            format!("{} entries for {} edges", assignment.len(), edges.len()),
        ));
    }
    let angles = array(frame, "edges_foldAngle")?;
    let ids = array(frame, "edges_cartonfold:id")?;
    for (k, e) in edges.iter().enumerate() {
        let here = at(&format!("edges_vertices[{k}]"));
        let Value::Array(uv) = e else { return Err(syntax(here, "expected [u, v]")) };
        if uv.len() != 2 {
            return Err(syntax(here, format!("expected 2 vertices, found {}", uv.len())));
        }
        let (u, v) = (vertex(&uv[0], &here)?, vertex(&uv[1], &here)?);
        let which = at(&format!("edges_assignment[{k}]"));
        let letter = assignment[k].as_str().ok_or_else(|| syntax(&which, "expected a letter"))?;
        let id =
            ids.and_then(|i| i.get(k)).and_then(Value::as_str).filter(|s| !s.is_empty()).map(str::to_owned);
        let (role, default) = match letter {
            "B" | "b" | "C" | "c" => (Role::Cut, None),
            "V" | "v" | "U" | "u" => (Role::Crease, Some(90.0)),
            "M" | "m" => (Role::Crease, Some(-90.0)),
            // A flat fold is a crease only where the file names it one of ours (a crease left
            // at 0°, as cartonfold writes it); elsewhere F lines are drawing aids.
            "F" | "f" if id.is_some() => (Role::Crease, Some(0.0)),
            "F" | "f" | "J" | "j" => (Role::Ignore, None),
            _ => {
                return Err(Error::new(
                    E::UnknownRecord,
                    which,
                    format!("unknown assignment \"{letter}\" (FOLD 1.2 has B, M, V, F, U, C, J)"),
                ))
            }
        };
        if role == Role::Ignore {
            continue;
        }
        let mut angle = default;
        if let Some(a) = angles.and_then(|a| a.get(k)).filter(|v| !v.is_null()) {
            let here = at(&format!("edges_foldAngle[{k}]"));
            let a = number(a, &here)?;
            if a.abs() > 180.0 {
                return Err(Error::new(E::OutOfRange, here, format!("{a}° is beyond ±180°")));
            }
            if a != 0.0 && role == Role::Crease {
                angle = Some(a);
            }
        }
        if d.segments.len() >= MAX_SEGMENTS {
            return Err(Error::new(E::TooMany, here, "too many edges"));
        }
        d.segments.push(Segment {
            a: vertices[u],
            b: vertices[v],
            role,
            source: format!("{prefix}edges[{k}]"),
            angle,
            id: if role == Role::Crease { id } else { None },
        });
    }
    if let Some(faces) = array(frame, "faces_vertices")? {
        let names = array(frame, "faces_cartonfold:id")?;
        for (k, f) in faces.iter().enumerate() {
            let here = at(&format!("faces_vertices[{k}]"));
            let Value::Array(vs) = f else { return Err(syntax(here, "expected a vertex list")) };
            let mut pts = Vec::with_capacity(vs.len());
            for v in vs {
                pts.push(vertices[vertex(v, &here)?]);
            }
            if pts.len() < 3 {
                continue;
            }
            let id = names
                .and_then(|n| n.get(k))
                .and_then(Value::as_str)
                .filter(|s| !s.is_empty())
                .map_or_else(|| format!("f{k}"), str::to_owned);
            let point = crate::geometry::interior_point(&pts);
            d.faces.push(FaceLabel { point, id });
        }
    }
    Ok(d)
}

/// The crease pattern of `carton` as a FOLD object, and the vertex each panel corner became.
struct Pattern {
    root: Map<String, Value>,
    /// Vertex positions in the flat layout (mm).
    vertices: Vec<glam::DVec2>,
    /// For each vertex, the panel whose pose places it.
    owner: Vec<usize>,
    /// For each edge, the crease it belongs to.
    edge_crease: Vec<Option<usize>>,
}

fn pattern(carton: &Carton) -> Pattern {
    let spec = &carton.spec;
    let dieline = of_carton(spec);
    let mut root = Map::new();
    root.insert("file_spec".into(), json!(FOLD_SPEC));
    root.insert("file_creator".into(), json!(format!("cartonfold {}", env!("CARGO_PKG_VERSION"))));
    root.insert("file_title".into(), json!(spec.name));
    root.insert("frame_title".into(), json!(format!("{}: crease pattern", spec.name)));
    root.insert("frame_classes".into(), json!(["creasePattern"]));
    root.insert("frame_attributes".into(), json!(["2D"]));
    root.insert("frame_unit".into(), json!("mm"));
    root.insert("cartonfold:thickness".into(), json!(spec.thickness));
    root.insert("cartonfold:base".into(), json!(spec.base));
    // A validated carton's panels are convex and meet exactly, so a tiny snap suffices; should a
    // blank still defeat the arrangement, the panels are written as they are, unshared.
    let Ok(arr) = arrange(&dieline, Tolerances { snap: 1e-4, crease_offset: 0.0 }) else {
        return unshared(carton, root);
    };
    let panel_of_face: Vec<Option<usize>> = arr
        .faces
        .iter()
        .map(|f| {
            let pts: Vec<glam::DVec2> = f.vertices.iter().map(|&v| arr.vertices[v]).collect();
            let c = crate::geometry::interior_point(&pts);
            carton.panels.iter().position(|p| crate::geometry::inside(c, &p.outline))
        })
        .collect();
    let rank: Vec<usize> = {
        let mut r = vec![usize::MAX; carton.panels.len()];
        for (k, p) in carton.order.iter().enumerate() {
            r[p.index()] = k;
        }
        r
    };
    let mut owner = vec![usize::MAX; arr.vertices.len()];
    for (f, face) in arr.faces.iter().enumerate() {
        let Some(p) = panel_of_face[f] else { continue };
        for &v in &face.vertices {
            if owner[v] == usize::MAX || rank[p] < rank[owner[v]] {
                owner[v] = p;
            }
        }
    }
    let base = carton.base.index();
    for o in &mut owner {
        if *o == usize::MAX {
            *o = base;
        }
    }
    let mut edges_vertices = Vec::new();
    let mut assignment = Vec::new();
    let mut angle = Vec::new();
    let mut ids = Vec::new();
    let mut edge_crease = Vec::new();
    for e in &arr.edges {
        edges_vertices.push(json!(e.ends));
        let crease = dieline.segments[e.segment].id.as_deref().and_then(|id| carton.crease_by_id(id));
        let on_panels = e.faces.iter().all(|f| f.is_some_and(|f| panel_of_face[f].is_some()));
        match crease {
            Some(c) => {
                let a = carton.creases[c.index()].final_angle;
                assignment.push(json!(if a > 0.0 {
                    "V"
                } else if a < 0.0 {
                    "M"
                } else {
                    "F"
                }));
                angle.push(json!(a));
                ids.push(json!(carton.creases[c.index()].id));
                edge_crease.push(Some(c.index()));
            }
            None => {
                assignment.push(json!(if on_panels { "C" } else { "B" }));
                angle.push(json!(0.0));
                ids.push(json!(""));
                edge_crease.push(None);
            }
        }
    }
    let mut faces_vertices = Vec::new();
    let mut face_ids = Vec::new();
    for (f, face) in arr.faces.iter().enumerate() {
        if let Some(p) = panel_of_face[f] {
            faces_vertices.push(json!(face.vertices));
            face_ids.push(json!(carton.panels[p].id));
        }
    }
    root.insert("vertices_coords".into(), json!(arr.vertices.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>()));
    root.insert("edges_vertices".into(), Value::Array(edges_vertices));
    root.insert("edges_assignment".into(), Value::Array(assignment));
    root.insert("edges_foldAngle".into(), Value::Array(angle));
    root.insert("edges_cartonfold:id".into(), Value::Array(ids));
    root.insert("faces_vertices".into(), Value::Array(faces_vertices));
    root.insert("faces_cartonfold:id".into(), Value::Array(face_ids));
    Pattern { root, vertices: arr.vertices, owner, edge_crease }
}

/// Each panel its own face with its own vertices (no shared edges): the fallback pattern.
fn unshared(carton: &Carton, mut root: Map<String, Value>) -> Pattern {
    let (mut vertices, mut owner, mut ev, mut asg, mut fv, mut fid) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (p, panel) in carton.panels.iter().enumerate() {
        let first = vertices.len();
        let n = panel.outline.len();
        for (k, v) in panel.outline.iter().enumerate() {
            vertices.push(*v);
            owner.push(p);
            ev.push(json!([first + k, first + (k + 1) % n]));
            asg.push(json!("B"));
        }
        fv.push(json!((first..first + n).collect::<Vec<_>>()));
        fid.push(json!(panel.id));
    }
    let edge_crease = vec![None; ev.len()];
    root.insert("vertices_coords".into(), json!(vertices.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>()));
    root.insert("edges_vertices".into(), Value::Array(ev));
    root.insert("edges_assignment".into(), Value::Array(asg));
    root.insert("faces_vertices".into(), Value::Array(fv));
    root.insert("faces_cartonfold:id".into(), Value::Array(fid));
    Pattern { root, vertices, owner, edge_crease }
}

/// The carton's blank as a FOLD crease pattern (one frame).
#[must_use]
pub fn write(carton: &Carton) -> String {
    let mut p = pattern(carton);
    p.root.insert("file_classes".into(), json!(["singleModel"]));
    serde_json::to_string_pretty(&Value::Object(p.root)).unwrap_or_default()
}

/// The carton folded in `order` (crease ids, every folded crease once) as a multi-frame FOLD
/// animation: the crease pattern, then one frame per state S0 … Sk.
///
/// # Errors
/// Names the entry of `order` that is not a valid folding order.
pub fn frames(carton: &Carton, order: &[String]) -> Result<String, Error> {
    let sequence = parse_order(carton, order)?;
    let mut p = pattern(carton);
    p.root.insert("file_classes".into(), json!(["animation"]));
    p.root.insert("cartonfold:order".into(), json!(order));
    let half = carton.thickness * 0.5;
    let mut frames = Vec::with_capacity(sequence.len() + 1);
    let mut folded = 0u64;
    for step in 0..=sequence.len() {
        if step > 0 {
            folded |= sequence[step - 1].bit();
        }
        let angles = carton.angles(folded);
        let frames_of = poses(carton, &angles);
        let coords: Vec<[f64; 3]> = p
            .vertices
            .iter()
            .zip(&p.owner)
            .map(|(v, &o)| {
                let q = frames_of[o].point(v.extend(half));
                [clean(q.x), clean(q.y), clean(q.z)]
            })
            .collect();
        let fold_angle: Vec<f64> = p.edge_crease.iter().map(|c| c.map_or(0.0, |c| angles[c])).collect();
        let title = if step == 0 {
            "S0: flat".to_owned()
        } else {
            format!("S{step}: after folding {}", order[..step].join(", "))
        };
        frames.push(json!({
            "frame_title": title,
            "frame_classes": ["foldedForm"],
            "frame_attributes": ["3D"],
            "frame_unit": "mm",
            "frame_parent": 0,
            "frame_inherit": true,
            "vertices_coords": coords,
            "edges_foldAngle": fold_angle,
            "cartonfold:folded": order[..step],
        }));
    }
    p.root.insert("file_frames".into(), Value::Array(frames));
    Ok(serde_json::to_string_pretty(&Value::Object(p.root)).unwrap_or_default())
}

/// Rounds away the last bits of trigonometry noise (1e-9 mm) so files compare across platforms.
fn clean(v: f64) -> f64 {
    crate::geometry::round(v, 9)
}
