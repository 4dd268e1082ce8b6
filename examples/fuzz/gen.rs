//! The fuzzer's structure-aware generator, shared with the round-trip property test: a seeded
//! random source, valid random cartons, and mutations of JSON values and of dieline texts that
//! keep most of an input's structure (so it reaches deep into the readers) while breaking a part.

#![allow(dead_code)]

use std::collections::BTreeMap;

use cartonfold::Carton;
use cartonfold::{CartonSpec, CreaseSpec, PanelSpec, CARTON_FORMAT};
use cartonfold::{Format, ImportOptions};
use glam::DVec2;
use serde_json::{json, Value};

/// xorshift64*: small, fast, and the same sequence on every platform for a seed.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in `0..n` (`n` > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.range(0.0, 1.0) < p
    }
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// A valid random carton: a rectangular base with tapered flaps on some of its edges, and flaps
/// on some flaps' far edges, up to `max_creases` creases. Flaps taper inwards (chamfered), so no
/// two panels overlap in the flat blank; angles are ±90° or ±180°, some creases left flat.
pub fn random_carton(rng: &mut Rng, max_creases: usize) -> CartonSpec {
    let w = rng.range(40.0, 400.0).round();
    let h = rng.range(40.0, 400.0).round();
    let base = vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
    let mut panels = vec![PanelSpec { id: "base".to_owned(), outline: base.clone() }];
    let mut creases = Vec::new();
    // Free edges that may take a flap: (parent id, a, b), the outline running a → b with the
    // parent on the left (counter-clockwise).
    let mut free: Vec<(String, DVec2, DVec2)> =
        (0..4).map(|k| ("base".to_owned(), DVec2::from(base[k]), DVec2::from(base[(k + 1) % 4]))).collect();
    while creases.len() < max_creases && !free.is_empty() {
        let (parent, a, b) = free.remove(rng.below(free.len()));
        if rng.chance(0.25) {
            continue;
        }
        let len = a.distance(b);
        if len < 10.0 {
            continue;
        }
        let along = (b - a) / len;
        // Outwards: the parent is on the left of a → b, so the flap lies on the right.
        let out = DVec2::new(along.y, -along.x);
        let depth = rng.range(10.0, 200.0).round();
        let chamfer = (rng.range(0.0, 0.45) * len).min(depth).round();
        let (c, d) = (b + out * depth - along * chamfer, a + out * depth + along * chamfer);
        let id = format!("f{}", creases.len() + 1);
        // The flap's own counter-clockwise outline runs b → a along the crease.
        let outline = [b, a, d, c].map(|p| [p.x, p.y]).to_vec();
        panels.push(PanelSpec { id: id.clone(), outline });
        let angle = *rng.pick(&[90.0, -90.0, 180.0, -180.0, 90.0, 0.0]);
        creases.push(CreaseSpec {
            id: format!("c{}", creases.len() + 1),
            parent: parent.clone(),
            child: id.clone(),
            line: [[a.x, a.y], [b.x, b.y]],
            initial: 0.0,
            final_angle: angle,
        });
        // The far edge, running c → d with the new flap on its left... the flap's outline is
        // b, a, d, c counter-clockwise, so its far edge d → c has the flap on the left.
        free.push((id, d, c));
    }
    CartonSpec {
        format: CARTON_FORMAT.to_owned(),
        name: format!("random {}", rng.below(1 << 20)),
        thickness: *rng.pick(&[0.5, 1.0, 2.0, 3.0]),
        base: "base".to_owned(),
        panels,
        creases,
        cell: None,
    }
}

/// A number a mutation puts in place of another: edge cases first.
fn wild_number(rng: &mut Rng, was: f64) -> Value {
    match rng.below(12) {
        0 => json!(0),
        1 => json!(-was),
        2 => json!(1e300),
        3 => json!(-1e300),
        4 => json!(1e-300),
        5 => json!(was * 1e6),
        6 => json!(was + 1e-9),
        7 => json!(u64::MAX),
        8 => json!(-1),
        9 => json!(rng.range(-1000.0, 1000.0)),
        10 => json!(was.round()),
        _ => json!(was * rng.range(0.5, 2.0)),
    }
}

/// A value of a different type.
fn wild_value(rng: &mut Rng) -> Value {
    match rng.below(8) {
        0 => Value::Null,
        1 => json!(true),
        2 => json!("x"),
        3 => json!([]),
        4 => json!({}),
        5 => json!([1, 2, 3]),
        6 => json!("c1"),
        _ => json!(rng.range(-10.0, 10.0)),
    }
}

/// Mutates one place of `v` (chosen uniformly among its nodes, roughly): a number changed, a
/// key deleted or added, a list item duplicated, dropped or swapped, a string replaced by a
/// sibling's, a value swapped for another type.
pub fn mutate_json(rng: &mut Rng, v: &mut Value) {
    let nodes = count_nodes(v);
    let target = rng.below(nodes);
    let mut seen = 0;
    mutate_at(rng, v, target, &mut seen);
}

fn count_nodes(v: &Value) -> usize {
    1 + match v {
        Value::Array(a) => a.iter().map(count_nodes).sum(),
        Value::Object(o) => o.values().map(count_nodes).sum(),
        _ => 0,
    }
}

fn mutate_at(rng: &mut Rng, v: &mut Value, target: usize, seen: &mut usize) -> bool {
    if *seen == target {
        mutate_here(rng, v);
        return true;
    }
    *seen += 1;
    match v {
        Value::Array(a) => {
            for item in a.iter_mut() {
                if mutate_at(rng, item, target, seen) {
                    return true;
                }
            }
        }
        Value::Object(o) => {
            for item in o.values_mut() {
                if mutate_at(rng, item, target, seen) {
                    return true;
                }
            }
        }
        _ => {}
    }
    false
}

fn mutate_here(rng: &mut Rng, v: &mut Value) {
    match v {
        Value::Number(n) => {
            let was = n.as_f64().unwrap_or(0.0);
            *v = if rng.chance(0.9) { wild_number(rng, was) } else { wild_value(rng) };
        }
        Value::String(s) => {
            *v = match rng.below(6) {
                0 => json!(""),
                1 => json!(format!("{s}{s}")),
                2 => json!("base"),
                3 => json!("c1"),
                4 => json!(s.chars().rev().collect::<String>()),
                _ => wild_value(rng),
            }
        }
        Value::Array(a) if !a.is_empty() => match rng.below(6) {
            0 => {
                let k = rng.below(a.len());
                let item = a[k].clone();
                a.insert(k, item);
            }
            1 => {
                a.remove(rng.below(a.len()));
            }
            2 => {
                let (i, j) = (rng.below(a.len()), rng.below(a.len()));
                a.swap(i, j);
            }
            3 => {
                // Many copies: the work bounds must hold before the work.
                let item = a[rng.below(a.len())].clone();
                let n = *rng.pick(&[10, 100, 1000]);
                a.extend(std::iter::repeat_n(item, n));
            }
            4 => a.truncate(rng.below(a.len())),
            _ => a.push(wild_value(rng)),
        },
        Value::Object(o) if !o.is_empty() => {
            let keys: Vec<String> = o.keys().cloned().collect();
            match rng.below(3) {
                0 => {
                    o.remove(rng.pick(&keys));
                }
                1 => {
                    o.insert(format!("{}x", rng.pick(&keys)), wild_value(rng));
                }
                _ => {
                    let k = rng.pick(&keys).clone();
                    o.insert(k, wild_value(rng));
                }
            }
        }
        _ => *v = wild_value(rng),
    }
}

/// Mutates a dieline text line by line: lines dropped, repeated (up to thousands of times),
/// swapped or truncated, numbers changed, garbage inserted, the text cut short.
pub fn mutate_text(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    if lines.is_empty() {
        return "\u{0}".to_owned();
    }
    for _ in 0..1 + rng.below(3) {
        let k = rng.below(lines.len());
        match rng.below(9) {
            0 => {
                lines.remove(k);
                if lines.is_empty() {
                    lines.push(String::new());
                }
            }
            1 => {
                let line = lines[k].clone();
                // Up to 20,000 copies, and up to 20 MB: past the readers' 16 MiB bound, no further.
                let n = (*rng.pick(&[1, 2, 10, 1000, 20_000])).min(20_000_000 / (line.len() + 1));
                lines.splice(k..k, std::iter::repeat_n(line, n));
            }
            2 => {
                let j = rng.below(lines.len());
                lines.swap(k, j);
            }
            3 => {
                let cut = rng.below(lines[k].len() + 1);
                let cut = (0..=cut).rev().find(|&c| lines[k].is_char_boundary(c)).unwrap_or(0);
                lines[k].truncate(cut);
            }
            4 => lines[k] = change_numbers(rng, &lines[k]),
            5 => lines.insert(
                k,
                (*rng.pick(&["END", "SUB,x", "0", "ENDSEC", "{", "C,x,0,0", "L,1,1", "nan", ""])).to_owned(),
            ),
            6 => lines.truncate(k.max(1)),
            7 => {
                let line = lines[k].clone();
                lines.push(line);
            }
            _ => {
                let j = rng.below(lines.len());
                lines[k] = lines[j].clone();
            }
        }
    }
    let mut out = lines.join("\n");
    if rng.chance(0.5) {
        out.push('\n');
    }
    out
}

/// What a mutated number field of a dieline may read.
const WILD_NUMBERS: [&str; 9] = ["0", "-1", "1e308", "NaN", "inf", "1e-300", "360", "99999999", "-0"];

fn change_numbers(rng: &mut Rng, line: &str) -> String {
    let mut out = String::new();
    for (i, field) in line.split(',').enumerate() {
        if i > 0 {
            out.push(',');
        }
        if field.trim().parse::<f64>().is_ok() && rng.chance(0.5) {
            out.push_str(WILD_NUMBERS[rng.below(WILD_NUMBERS.len())]);
        } else {
            out.push_str(field);
        }
    }
    out
}

/// Two points within 10⁻⁶ mm.
fn close(a: DVec2, b: DVec2) -> bool {
    a.distance(b) < 1e-6
}

/// Original id → imported id.
pub type IdMap = BTreeMap<String, String>;

/// The imported panel and crease ids of each original one, matched by geometry (a panel by its
/// vertex centroid, a crease by its line, either direction).
pub fn match_ids(original: &Carton, imported: &Carton) -> Result<(IdMap, IdMap), String> {
    let centre = |c: &Carton, i: usize| {
        let o = &c.panels()[i].outline;
        o.iter().copied().sum::<DVec2>() / o.len() as f64
    };
    let mut panels = BTreeMap::new();
    for (i, p) in original.panels().iter().enumerate() {
        let j = (0..imported.panels().len())
            .find(|&j| close(centre(original, i), centre(imported, j)))
            .ok_or_else(|| format!("no imported panel at panel {}'s place", p.id))?;
        panels.insert(p.id.clone(), imported.panels()[j].id.clone());
    }
    let mut creases = BTreeMap::new();
    for c in original.creases() {
        let d =
            crease_on(imported, c).ok_or_else(|| format!("no imported crease on crease {}'s line", c.id))?;
        creases.insert(c.id.clone(), d.id.clone());
    }
    Ok((panels, creases))
}

/// A panel's outline vertices, rounded to 10⁻⁶ mm and sorted (equal for the same polygon
/// whatever vertex it starts at).
pub fn vertices(c: &Carton, panel: usize) -> Vec<[i64; 2]> {
    let mut v: Vec<[i64; 2]> = c.panels()[panel]
        .outline
        .iter()
        .map(|p| [(p.x * 1e6).round() as i64, (p.y * 1e6).round() as i64])
        .collect();
    v.sort_unstable();
    v
}

/// Writes `spec` as a `format` dieline and reads it back (first as a user would, then with the
/// base and angles named by the imported ids): `Err` says what did not come back the same —
/// the panels' outlines, the creases' lines, panels and angles; `Ok` holds the carton read back.
pub fn round_trip(spec: &CartonSpec, format: Format) -> Result<Carton, String> {
    let original = Carton::from_spec(spec.clone()).map_err(|e| format!("not valid: {e}"))?;
    let text = cartonfold::write_dieline(&original, format);
    let first = cartonfold::import_dieline(
        &text,
        format,
        &ImportOptions { thickness: Some(spec.thickness), ..ImportOptions::default() },
    )
    .map_err(|e| format!("{format:?}: import: {e}"))?
    .carton;
    if first.panels().len() != original.panels().len() || first.creases().len() != original.creases().len() {
        return Err(format!(
            "{format:?}: {} panels and {} creases came back as {} and {}",
            original.panels().len(),
            original.creases().len(),
            first.panels().len(),
            first.creases().len()
        ));
    }
    let (panels, creases) = match_ids(&original, &first).map_err(|e| format!("{format:?}: {e}"))?;
    for (i, p) in original.panels().iter().enumerate() {
        let j = first.panel_by_id(&panels[&p.id]).map_or(usize::MAX, |j| j.index());
        if vertices(&original, i) != vertices(&first, j) {
            return Err(format!("{format:?}: panel {} has other vertices", p.id));
        }
    }
    let angles = original.creases().iter().map(|c| (creases[&c.id].clone(), c.final_angle)).collect();
    let options = ImportOptions {
        base: Some(panels[&spec.base].clone()),
        angles,
        thickness: Some(spec.thickness),
        ..ImportOptions::default()
    };
    let back = cartonfold::import_dieline(&text, format, &options)
        .map_err(|e| format!("{format:?}: second import: {e}"))?
        .carton;
    for c in original.creases() {
        let k =
            crease_on(&back, c).ok_or_else(|| format!("{format:?}: no crease on crease {}'s line", c.id))?;
        let (p, q) = (&original.panels()[c.parent.index()].id, &original.panels()[c.child.index()].id);
        if back.panels()[k.parent.index()].id != panels[p] || back.panels()[k.child.index()].id != panels[q] {
            return Err(format!("{format:?}: crease {} joins other panels", c.id));
        }
        if k.final_angle != c.final_angle {
            return Err(format!(
                "{format:?}: crease {} folds to {}° instead of {}°",
                c.id, k.final_angle, c.final_angle
            ));
        }
    }
    Ok(back)
}

/// The crease of `carton` on the line of crease `c` (either direction, within 10⁻⁶ mm).
fn crease_on<'c>(carton: &'c Carton, c: &cartonfold::Crease) -> Option<&'c cartonfold::Crease> {
    carton.creases().iter().find(|d| {
        (close(c.start, d.start) && close(c.end, d.end)) || (close(c.start, d.end) && close(c.end, d.start))
    })
}
