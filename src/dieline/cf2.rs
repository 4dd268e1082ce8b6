//! CF2, the die-makers' ASCII exchange format (ArtiosCAD, EngView): read and write.

use std::collections::{BTreeMap, HashMap};

use glam::{DAffine2, DVec2};

use super::lines::{
    arc_points, num, of_carton, placement, Dieline, FileUnit, ImportOptions, Role, MAX_CALLS,
};
use crate::error::{Error, ErrorCode as E};
use crate::model::CartonSpec;

const MAX_DEPTH: usize = 16;

enum Item {
    Line { line_type: String, a: DVec2, b: DVec2, line: usize },
    Arc { line_type: String, a: DVec2, b: DVec2, centre: DVec2, ccw: bool, line: usize },
    Call { name: String, at: DVec2, angle: f64, scale: DVec2, line: usize },
}

fn field(fields: &[&str], k: usize, line: usize) -> Result<f64, Error> {
    let s = fields.get(k).map(|s| s.trim()).ok_or_else(|| {
        Error::new(E::Syntax, format!("line {line}"), format!("the record has no field {}", k + 1))
    })?;
    let v: f64 = s.parse().map_err(|_| {
        Error::new(E::Syntax, format!("line {line}"), format!("field {} \"{s}\" is not a number", k + 1))
    })?;
    if !v.is_finite() || v.abs() > 1e9 {
        return Err(Error::new(E::OutOfRange, format!("line {line}"), format!("field {} is {v}", k + 1)));
    }
    Ok(v)
}

fn point(fields: &[&str], k: usize, line: usize) -> Result<DVec2, Error> {
    Ok(DVec2::new(field(fields, k, line)?, field(fields, k + 1, line)?))
}

/// Reads a CF2 text into a dieline.
///
/// # Errors
/// Names the line at fault.
pub fn read(text: &str, options: &ImportOptions) -> Result<Dieline, Error> {
    let mut blocks: HashMap<String, Vec<Item>> = HashMap::new();
    let mut main: Option<(String, usize)> = None;
    let mut current: Option<String> = None;
    let mut unit = None;
    let mut scale = DVec2::ONE;
    // The first few records skipped, named, and how many there were in all.
    let mut skipped: Vec<String> = Vec::new();
    let mut skipped_count = 0usize;
    let lines: Vec<&str> = text.lines().collect();
    let record_of = |raw: &str| raw.split(',').next().unwrap_or("").trim().to_ascii_uppercase();
    let mut k = 0;
    while k < lines.len() {
        let line = k + 1;
        let raw = lines[k].trim();
        k += 1;
        if raw.is_empty() {
            continue;
        }
        let fields: Vec<&str> = raw.split(',').collect();
        let record = fields[0].trim().to_ascii_uppercase();
        // ORDER is a block closed by END in every writer seen (empty, or listing MAIN/SUB names
        // or free text); older files give it as one line, followed by MAIN.
        if record == "ORDER" {
            let end = (k..lines.len()).find(|&j| {
                let r = record_of(lines[j]);
                // Stopping at the next ORDER too keeps the scans linear in the file's length.
                matches!(r.as_str(), "END" | "ORDER" | "L" | "A" | "C" | "UM" | "UI" | "LL" | "UR" | "SCALE")
            });
            if let Some(j) = end.filter(|&j| record_of(lines[j]) == "END") {
                k = j + 1;
            }
            continue;
        }
        let here = || format!("line {line}");
        let inside = |current: &Option<String>| {
            current.clone().ok_or_else(|| {
                Error::new(E::Syntax, here(), format!("\"{record}\" outside a MAIN or SUB block"))
            })
        };
        match record.as_str() {
            "$BOF" | "$EOF" | "V2" | "LL" | "UR" => {}
            "UM" => unit = Some(1.0),
            "UI" => unit = Some(25.4),
            "SCALE" => scale = point(&fields, 1, line)?,
            "MAIN" | "SUB" => {
                if let Some(open) = &current {
                    return Err(Error::new(E::Syntax, here(), format!("block \"{open}\" has no END")));
                }
                let name = fields.get(1).map_or("", |s| s.trim()).to_owned();
                let key = if record == "MAIN" {
                    if main.is_some() {
                        return Err(Error::new(E::Syntax, here(), "a second MAIN block"));
                    }
                    main = Some((name, line));
                    "\u{0}main".to_owned()
                } else {
                    if name.is_empty() {
                        return Err(Error::new(E::Syntax, here(), "SUB needs a name"));
                    }
                    if blocks.contains_key(&name) {
                        return Err(Error::new(
                            E::Syntax,
                            here(),
                            format!("SUB \"{name}\" is defined twice"),
                        ));
                    }
                    name
                };
                blocks.insert(key.clone(), Vec::new());
                current = Some(key);
            }
            "END" => {
                inside(&current)?;
                current = None;
            }
            "L" => {
                let block = inside(&current)?;
                let line_type = fields.get(2).map_or("", |s| s.trim()).to_owned();
                let item =
                    Item::Line { line_type, a: point(&fields, 4, line)?, b: point(&fields, 6, line)?, line };
                blocks.entry(block).or_default().push(item);
            }
            "A" => {
                let block = inside(&current)?;
                let line_type = fields.get(2).map_or("", |s| s.trim()).to_owned();
                let item = Item::Arc {
                    line_type,
                    a: point(&fields, 4, line)?,
                    b: point(&fields, 6, line)?,
                    centre: point(&fields, 8, line)?,
                    ccw: field(&fields, 10, line)? > 0.0,
                    line,
                };
                blocks.entry(block).or_default().push(item);
            }
            "C" => {
                let block = inside(&current)?;
                let name = fields.get(1).map_or("", |s| s.trim()).to_owned();
                let opt = |k: usize, default: f64| {
                    if fields.get(k).is_some_and(|s| !s.trim().is_empty()) {
                        field(&fields, k, line)
                    } else {
                        Ok(default)
                    }
                };
                let item = Item::Call {
                    name,
                    at: point(&fields, 2, line)?,
                    angle: opt(4, 0.0)?,
                    scale: DVec2::new(opt(5, 1.0)?, opt(6, 1.0)?),
                    line,
                };
                blocks.entry(block).or_default().push(item);
            }
            // Text (its string on the next line) and anything else that draws no board.
            "T" => {
                skipped_count += 1;
                if skipped.len() < 5 {
                    skipped.push(format!("line {line} (text)"));
                }
                let next = lines.get(k).map_or(String::new(), |l| record_of(l));
                if !matches!(next.as_str(), "L" | "A" | "C" | "T" | "END" | "SUB" | "MAIN" | "$EOF") {
                    k += 1;
                }
            }
            _ => {
                skipped_count += 1;
                if skipped.len() < 5 {
                    skipped.push(format!("line {line} (\"{}\")", fields[0].trim()));
                }
            }
        }
    }
    if let Some(open) = current {
        let name = if open.starts_with('\u{0}') { "MAIN".to_owned() } else { format!("SUB \"{open}\"") };
        return Err(Error::new(E::Syntax, "end of file", format!("{name} has no END")));
    }
    let Some((name, _)) = main else {
        return Err(Error::new(E::Empty, "", "the file has no MAIN block"));
    };
    let mut roles: BTreeMap<String, Role> =
        [("1".to_owned(), Role::Cut), ("2".to_owned(), Role::Crease)].into_iter().collect();
    for (k, r) in &options.line_types {
        roles.insert(k.trim().to_owned(), *r);
    }
    let mut d = Dieline { name, ..Dieline::default() };
    if skipped_count > 0 {
        let more = if skipped_count > skipped.len() {
            format!(" and {} more", skipped_count - skipped.len())
        } else {
            String::new()
        };
        d.left_out.push(format!(
            "{skipped_count} records that draw no board skipped: {}{more}",
            skipped.join(", ")
        ));
    }
    match unit {
        Some(u) => d.unit = FileUnit::Named(u),
        None => d.warnings.push("the file gives no unit (UM or UI): read as mm".to_owned()),
    }
    let unit = unit.unwrap_or(1.0);
    let top = DAffine2::from_scale(scale * unit);
    let mut ignored: BTreeMap<String, usize> = BTreeMap::new();
    let mut stack = Vec::new();
    let mut calls = 0;
    expand(&blocks, "\u{0}main", &top, "", &roles, &mut d, &mut ignored, &mut stack, &mut calls)?;
    for (t, n) in ignored {
        d.left_out.push(format!("line type {t} ({n} lines) ignored: map it in lineTypes to use it"));
    }
    Ok(d)
}

#[allow(clippy::too_many_arguments)]
fn expand(
    blocks: &HashMap<String, Vec<Item>>,
    block: &str,
    transform: &DAffine2,
    context: &str,
    roles: &BTreeMap<String, Role>,
    d: &mut Dieline,
    ignored: &mut BTreeMap<String, usize>,
    stack: &mut Vec<String>,
    calls: &mut usize,
) -> Result<(), Error> {
    let Some(items) = blocks.get(block) else { return Ok(()) };
    for item in items {
        match item {
            Item::Line { line_type, a, b, line } => {
                d.walk(|| format!("line {line}{context}"))?;
                let role = role_of(roles, line_type, ignored);
                if role == Role::Ignore {
                    continue;
                }
                d.push(
                    transform.transform_point2(*a),
                    transform.transform_point2(*b),
                    role,
                    &format!("line {line}{context}"),
                )?;
            }
            Item::Arc { line_type, a, b, centre, ccw, line } => {
                d.walk(|| format!("line {line}{context}"))?;
                let role = role_of(roles, line_type, ignored);
                let source = format!("line {line}{context}");
                if role == Role::Crease {
                    return Err(Error::new(
                        E::Unsupported,
                        source,
                        "a curved crease cannot fold a rigid panel",
                    ));
                }
                if role == Role::Ignore {
                    continue;
                }
                // Split in the block's own frame, then map: a scaled or mirrored SUB stays right.
                let pts = arc_points(*centre, *a, *b, *ccw);
                for w in pts.windows(2) {
                    d.push(
                        transform.transform_point2(w[0]),
                        transform.transform_point2(w[1]),
                        role,
                        &source,
                    )?;
                }
            }
            Item::Call { name, at, angle, scale, line } => {
                d.walk(|| format!("line {line}{context}"))?;
                if !blocks.contains_key(name) {
                    return Err(Error::new(
                        E::Syntax,
                        format!("line {line}{context}"),
                        format!("calls SUB \"{name}\", which is not defined"),
                    ));
                }
                if stack.iter().any(|s| s == name) || stack.len() >= MAX_DEPTH {
                    return Err(Error::new(
                        E::Syntax,
                        format!("line {line}{context}"),
                        format!("SUB \"{name}\" calls itself (or SUBs nest deeper than {MAX_DEPTH})"),
                    ));
                }
                *calls += 1;
                if *calls > MAX_CALLS {
                    return Err(Error::new(
                        E::TooMany,
                        format!("line {line}{context}"),
                        format!("more than {MAX_CALLS} SUB calls in all; this is not a single carton blank"),
                    ));
                }
                let call = placement(DVec2::ZERO, *scale, *angle, *at);
                stack.push(name.clone());
                let inner = format!(" in SUB {name} called at line {line}{context}");
                expand(blocks, name, &(*transform * call), &inner, roles, d, ignored, stack, calls)?;
                stack.pop();
            }
        }
    }
    Ok(())
}

fn role_of(roles: &BTreeMap<String, Role>, line_type: &str, ignored: &mut BTreeMap<String, usize>) -> Role {
    match roles.get(line_type) {
        Some(r) => *r,
        None => {
            *ignored.entry(line_type.to_owned()).or_default() += 1;
            Role::Ignore
        }
    }
}

/// The blank of `spec` as CF2 (mm; line type 1 cut, 2 crease).
#[must_use]
pub fn write(spec: &CartonSpec) -> String {
    let d = of_carton(spec);
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for s in &d.segments {
        lo = lo.min(s.a).min(s.b);
        hi = hi.max(s.a).max(s.b);
    }
    let name: String = spec.name.chars().map(|c| if c == ',' || c.is_control() { ' ' } else { c }).collect();
    let mut out = format!(
        "$BOF\nV2\nORDER\nEND\nMAIN,{name}\nUM\nLL,{},{}\nUR,{},{}\nSCALE,1,1\n",
        num(lo.x),
        num(lo.y),
        num(hi.x),
        num(hi.y)
    );
    for s in &d.segments {
        let t = if s.role == Role::Crease { 2 } else { 1 };
        out.push_str(&format!("L,2,{t},0,{},{},{},{},0,0\n", num(s.a.x), num(s.a.y), num(s.b.x), num(s.b.y)));
    }
    out.push_str("END\n$EOF\n");
    out
}
