//! The planar arrangement of a dieline's segments: vertices, edges and faces, and from them the
//! carton's panels, creases and tree.

use std::collections::{HashMap, HashSet, VecDeque};

use glam::DVec2;

use super::lines::{Dieline, ImportOptions, Role, MAX_NEAR_PAIRS, MAX_SPLITS};
use crate::error::{Error, ErrorCode as E};
pub(crate) use crate::geometry::inside;
use crate::geometry::round;
use crate::model::{CartonSpec, CreaseSpec, PanelSpec, CARTON_FORMAT, MAX_CREASES};

/// A vertex loop closer than this (mm) to the chord of its neighbours is dropped from an outline.
const COLLINEAR: f64 = 0.005;
/// A straight loose cut longer than this share of the blank's size is an open outline, not a
/// slit (a crooked loose chain, a twentieth).
const MAX_SLIT_SHARE: f64 = 0.5;

/// An edge of the arrangement.
#[derive(Clone, Debug)]
pub struct Edge {
    /// Its end vertices.
    pub ends: [usize; 2],
    /// Cut or crease.
    pub role: Role,
    /// The dieline segment it comes from (the first, where two overlap).
    pub segment: usize,
    /// The face on the left of `ends[0] → ends[1]` and the one on its right; `None` outside.
    pub faces: [Option<usize>; 2],
}

/// A bounded face: a counter-clockwise vertex loop.
#[derive(Clone, Debug)]
pub struct Face {
    /// Vertex indices, counter-clockwise.
    pub vertices: Vec<usize>,
    /// The edges around it, in loop order.
    pub edges: Vec<usize>,
    /// Its area (mm²).
    pub area: f64,
}

/// The faces, edges and vertices a dieline's lines make once they are split where they meet.
#[derive(Clone, Debug)]
pub struct Arrangement {
    /// Vertex positions (mm).
    pub vertices: Vec<DVec2>,
    /// Edges, each a piece of one dieline segment.
    pub edges: Vec<Edge>,
    /// The bounded faces.
    pub faces: Vec<Face>,
    /// What was left out (holes), in words.
    pub warnings: Vec<String>,
}

/// The parameter of `p`'s projection on `a`–`b`, and its distance from the segment.
fn project(p: DVec2, a: DVec2, b: DVec2) -> (f64, f64) {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (t, p.distance(a + ab * t))
}

pub(crate) fn at(p: DVec2) -> String {
    format!("({}, {})", round(p.x, 3), round(p.y, 3))
}

/// Pairs of segment indices whose boxes, grown by `margin`, overlap (a sweep along x).
fn near_pairs(segs: &[(DVec2, DVec2)], margin: f64) -> Result<Vec<(usize, usize)>, usize> {
    let mut order: Vec<usize> = (0..segs.len()).collect();
    let lo = |i: usize| segs[i].0.x.min(segs[i].1.x);
    let hi = |i: usize| segs[i].0.x.max(segs[i].1.x);
    order.sort_by(|&i, &j| lo(i).total_cmp(&lo(j)).then(i.cmp(&j)));
    let mut out = Vec::new();
    // Candidates examined, near or not: a column of lines all spanning one x range costs as much.
    let mut examined = 0usize;
    for (k, &i) in order.iter().enumerate() {
        let (ylo, yhi) = (segs[i].0.y.min(segs[i].1.y), segs[i].0.y.max(segs[i].1.y));
        for &j in &order[k + 1..] {
            if lo(j) > hi(i) + margin {
                break;
            }
            examined += 1;
            let (jlo, jhi) = (segs[j].0.y.min(segs[j].1.y), segs[j].0.y.max(segs[j].1.y));
            if jlo <= yhi + margin && ylo <= jhi + margin {
                out.push((i.min(j), i.max(j)));
            }
            if out.len() > MAX_NEAR_PAIRS || examined > 8 * MAX_NEAR_PAIRS {
                return Err(i);
            }
        }
    }
    out.sort_unstable();
    Ok(out)
}

/// The error for a dieline whose lines lie near each other in more than [`MAX_NEAR_PAIRS`] pairs.
fn too_many_pairs(source: String) -> Error {
    Error::new(
        E::TooMany,
        source,
        format!(
            "more than {MAX_NEAR_PAIRS} pairs of lines lie within the snap distance of each other (lines \
             drawn over each other many times?); this is not a carton blank"
        ),
    )
}

/// Drops exact repeats of a line (same role, same ends within 10⁻⁶ mm, either direction) from
/// `kept`; how many were dropped.
fn drop_repeats(dieline: &Dieline, kept: &mut Vec<usize>) -> usize {
    let q = |p: DVec2| ((p.x * 1e6).round() as i64, (p.y * 1e6).round() as i64);
    let mut seen = HashSet::new();
    let before = kept.len();
    kept.retain(|&i| {
        let s = &dieline.segments[i];
        let (a, b) = (q(s.a), q(s.b));
        seen.insert((s.role == Role::Crease, a.min(b), a.max(b)))
    });
    before - kept.len()
}

/// How close lines must be to meet, and how far a crease may miss the outline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Line ends closer than this (mm) meet.
    pub snap: f64,
    /// A crease that stops this close (mm) to a line is extended to it, and a gap this wide
    /// between two loose cut ends is closed; with `snapOffsetCreases`, a crease this close to a
    /// parallel cut edge at both ends (a slot end, a shoulder notch) is moved onto it.
    pub crease_offset: f64,
}

/// Builds the arrangement of `dieline`'s segments with ends within `tol.snap` (mm) meeting.
///
/// # Errors
/// Returns an [`Error`] for an open cut contour, a dangling line, a second piece or hole,
/// or a dieline with no closed region.
pub fn arrange(dieline: &Dieline, tol: Tolerances) -> Result<Arrangement, Error> {
    arrange_without(dieline, tol, &HashSet::new())
}

/// Moves each crease end that meets no line within `tol.snap` forward along the crease onto the
/// first line within `tol.crease_offset`, and closes gaps that small between two loose cut ends;
/// says so for each.
fn extend_creases(
    dieline: &Dieline,
    kept: &[usize],
    segs: &mut [(DVec2, DVec2)],
    tol: Tolerances,
) -> Result<Vec<String>, Error> {
    let mut warnings = Vec::new();
    if tol.crease_offset <= tol.snap {
        return Ok(warnings);
    }
    let pairs = near_pairs(segs, tol.crease_offset)
        .map_err(|i| too_many_pairs(dieline.segments[kept[i]].source.clone()))?;
    let mut near: Vec<Vec<usize>> = vec![Vec::new(); segs.len()];
    for &(i, j) in &pairs {
        near[i].push(j);
        near[j].push(i);
    }
    for k in 0..segs.len() {
        if dieline.segments[kept[k]].role != Role::Crease {
            continue;
        }
        for end in 0..2 {
            let (p, other) = if end == 0 { (segs[k].0, segs[k].1) } else { (segs[k].1, segs[k].0) };
            let meets = near[k].iter().any(|&j| project(p, segs[j].0, segs[j].1).1 <= tol.snap);
            if meets {
                continue;
            }
            let dir = (p - other).normalize();
            let mut best: Option<f64> = None;
            for &j in &near[k] {
                let Some((t, u)) = crate::geometry::ray_meets(p, dir, segs[j].0, segs[j].1) else { continue };
                if t > 0.0 && t <= tol.crease_offset && (0.0..=1.0).contains(&u) && best.is_none_or(|b| t < b)
                {
                    best = Some(t);
                }
            }
            if let Some(t) = best {
                let q = p + dir * t;
                if end == 0 {
                    segs[k].0 = q;
                } else {
                    segs[k].1 = q;
                }
                warnings.push(format!(
                    "the crease {} stops {:.2} mm short of the line at {}: extended to it",
                    dieline.segments[kept[k]].source,
                    t,
                    at(q)
                ));
            }
        }
    }
    // A gap of at most `crease_offset` between two cut ends that meet nothing else (a knife
    // bridge drawn as a break in the line) is closed: the first end moves onto the second.
    let free = |k: usize, p: DVec2| !near[k].iter().any(|&j| project(p, segs[j].0, segs[j].1).1 <= tol.snap);
    let ends: Vec<(usize, usize, DVec2)> = (0..segs.len())
        .filter(|&k| dieline.segments[kept[k]].role == Role::Cut)
        .flat_map(|k| [(k, 0, segs[k].0), (k, 1, segs[k].1)])
        .filter(|&(k, _, p)| free(k, p))
        .collect();
    let mut ends_of: HashMap<usize, Vec<usize>> = HashMap::new();
    for (i, &(k, _, _)) in ends.iter().enumerate() {
        ends_of.entry(k).or_default().push(i);
    }
    let mut taken = vec![false; ends.len()];
    let mut moves = Vec::new();
    for i in 0..ends.len() {
        if taken[i] {
            continue;
        }
        let (k, end, p) = ends[i];
        let nearest = near[k]
            .iter()
            .flat_map(|j| ends_of.get(j).into_iter().flatten().copied())
            .filter(|&j| j > i && !taken[j])
            .map(|j| (j, ends[j].2.distance(p)))
            .filter(|&(_, d)| d <= tol.crease_offset)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((j, d)) = nearest {
            taken[i] = true;
            taken[j] = true;
            moves.push((k, end, ends[j].2));
            warnings.push(format!(
                "a {d:.2} mm gap in the cut at {} ({} and {}) is closed (a knife bridge drawn as a break)",
                at(p),
                dieline.segments[kept[k]].source,
                dieline.segments[kept[ends[j].0]].source
            ));
        }
    }
    for (k, end, q) in moves {
        if end == 0 {
            segs[k].0 = q;
        } else {
            segs[k].1 = q;
        }
    }
    Ok(warnings)
}

/// [`arrange`] leaving out the segments in `skip` (the holes found on a first pass).
fn arrange_without(dieline: &Dieline, tol: Tolerances, skip: &HashSet<usize>) -> Result<Arrangement, Error> {
    let ((vertices, edges), mut warnings) = snap(dieline, tol, skip)?;
    let ((vertices, edges), loose) = prune_loose(dieline, tol, vertices, edges, &mut warnings)?;
    let (loops, face_of) = face_loops(&vertices, &edges);
    if let Some(without) = without_holes(dieline, tol, skip, &vertices, &edges, &loops)? {
        return Ok(without);
    }
    faces(dieline, vertices, edges, &loops, &face_of, &loose, warnings)
}

/// A planar graph: its vertices (mm) and its edges.
type Graph = (Vec<DVec2>, Vec<Edge>);

/// Step 1, snap: the segments (but `skip`) with their ends moved onto lines they stop short of,
/// split where they meet or cross, and merged into vertices on a grid of the snap size.
fn snap(dieline: &Dieline, tol: Tolerances, skip: &HashSet<usize>) -> Result<(Graph, Vec<String>), Error> {
    let snap = tol.snap;
    let src = |i: usize| dieline.segments[i].source.clone();
    // Segments shorter than the snap distance are kept: their ends merge into one vertex below,
    // so a curve drawn in many tiny pieces stays closed.
    let mut kept: Vec<usize> = (0..dieline.segments.len())
        .filter(|&i| !skip.contains(&i) && dieline.segments[i].a.distance(dieline.segments[i].b) > 1e-9)
        .collect();
    if kept.is_empty() {
        return Err(Error::new(E::Empty, "", "the file has no cut or crease lines"));
    }
    let repeats = drop_repeats(dieline, &mut kept);
    let mut segs: Vec<(DVec2, DVec2)> =
        kept.iter().map(|&i| (dieline.segments[i].a, dieline.segments[i].b)).collect();
    let mut warnings = extend_creases(dieline, &kept, &mut segs, tol)?;
    if repeats > 0 {
        warnings
            .push(format!("{repeats} lines drawn exactly over another line of the same kind were read once"));
    }
    let pairs = near_pairs(&segs, snap).map_err(|i| too_many_pairs(src(kept[i])))?;

    // An end that stops just short of (or just past) another line is moved onto it.
    let mut moves: Vec<[Option<(f64, DVec2)>; 2]> = vec![[None, None]; segs.len()];
    for &(i, j) in &pairs {
        for (me, other) in [(i, j), (j, i)] {
            let (a, b) = segs[other];
            let len = a.distance(b);
            for (end, p) in [segs[me].0, segs[me].1].into_iter().enumerate() {
                let (t, d) = project(p, a, b);
                let interior = t * len > snap && (1.0 - t) * len > snap;
                if interior && d <= snap && moves[me][end].is_none_or(|(best, _)| d < best) {
                    moves[me][end] = Some((d, a + (b - a) * t));
                }
            }
        }
    }
    for (s, m) in segs.iter_mut().zip(&moves) {
        if let Some((_, p)) = m[0] {
            s.0 = p;
        }
        if let Some((_, p)) = m[1] {
            s.1 = p;
        }
    }

    // Split every segment where another ends on it or crosses it.
    let mut cuts: Vec<Vec<f64>> = vec![Vec::new(); segs.len()];
    let mut splits = 0usize;
    for &(i, j) in &pairs {
        if splits > MAX_SPLITS {
            return Err(Error::new(
                E::TooMany,
                src(kept[i]),
                format!(
                    "the lines meet or cross at more than {MAX_SPLITS} points; this is not a carton blank"
                ),
            ));
        }
        let ((p, p2), (q, q2)) = (segs[i], segs[j]);
        let (r, s) = (p2 - p, q2 - q);
        let (li, lj) = (r.length(), s.length());
        for (me, other, len) in [(i, j, li), (j, i, lj)] {
            let (a, b) = segs[me];
            for e in [segs[other].0, segs[other].1] {
                let (t, d) = project(e, a, b);
                if d <= snap && t * len > snap && (1.0 - t) * len > snap {
                    cuts[me].push(t);
                    splits += 1;
                }
            }
        }
        let denom = r.perp_dot(s);
        if denom.abs() > 1e-12 * li * lj {
            let t = (q - p).perp_dot(s) / denom;
            let u = (q - p).perp_dot(r) / denom;
            if t * li > snap && (1.0 - t) * li > snap && u * lj > snap && (1.0 - u) * lj > snap {
                cuts[i].push(t);
                cuts[j].push(u);
                splits += 2;
            }
        }
    }

    // Pieces, with their ends merged into vertices on a grid of the snap size.
    let mut vertices: Vec<DVec2> = Vec::new();
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let mut vertex = |p: DVec2| -> usize {
        let cell = ((p.x / snap).floor() as i64, (p.y / snap).floor() as i64);
        for dx in -1..=1 {
            for dy in -1..=1 {
                // Wrapping: a far-out point (a wild bulge) must not overflow; it fails validation later.
                if let Some(list) = grid.get(&(cell.0.wrapping_add(dx), cell.1.wrapping_add(dy))) {
                    if let Some(&v) = list.iter().find(|&&v| vertices[v].distance(p) <= snap) {
                        return v;
                    }
                }
            }
        }
        vertices.push(p);
        grid.entry(cell).or_default().push(vertices.len() - 1);
        vertices.len() - 1
    };
    let mut edges: Vec<Edge> = Vec::new();
    let mut by_ends: HashMap<(usize, usize), usize> = HashMap::new();
    for (k, &seg) in kept.iter().enumerate() {
        let (a, b) = segs[k];
        let mut ts = std::mem::take(&mut cuts[k]);
        ts.push(0.0);
        ts.push(1.0);
        ts.sort_by(f64::total_cmp);
        let ids: Vec<usize> = ts.iter().map(|&t| vertex(a + (b - a) * t)).collect();
        for w in ids.windows(2) {
            let (u, v) = (w[0], w[1]);
            if u == v {
                continue;
            }
            let role = dieline.segments[seg].role;
            match by_ends.get(&(u.min(v), u.max(v))) {
                // A line drawn twice is one line; where a cut and a crease overlap, it is cut.
                Some(&e) => {
                    if role == Role::Cut {
                        edges[e].role = Role::Cut;
                    }
                }
                None => {
                    by_ends.insert((u.min(v), u.max(v)), edges.len());
                    edges.push(Edge { ends: [u, v], role, segment: seg, faces: [None, None] });
                }
            }
        }
    }
    Ok(((vertices, edges), warnings))
}

/// Step 2, loose cuts: chains of cuts that end free are pruned (slits) or refused (an open
/// outline); a crease that ends free is refused. Returns the vertices and edges left, and each
/// pruned chain's free end with its description.
fn prune_loose(
    dieline: &Dieline,
    tol: Tolerances,
    mut vertices: Vec<DVec2>,
    mut edges: Vec<Edge>,
    warnings: &mut Vec<String>,
) -> Result<(Graph, Vec<(DVec2, String)>), Error> {
    let snap = tol.snap;
    let src = |i: usize| dieline.segments[i].source.clone();
    // A cut that stops without meeting another line is a slit, a lock slit or a relief cut: a
    // manufacturing detail, not structure. Such chains are pruned (the panel is planned solid,
    // conservatively), each named in a warning; a chain too long to be a slit is an open outline.
    let mut star: Vec<Vec<usize>> = vec![Vec::new(); vertices.len()];
    for (e, edge) in edges.iter().enumerate() {
        star[edge.ends[0]].push(e);
        star[edge.ends[1]].push(e);
    }
    let mut removed = vec![false; edges.len()];
    let mut loose: Vec<(DVec2, String)> = Vec::new();
    let mut dangling_crease: Option<(usize, usize)> = None;
    let mut degree: Vec<usize> = star.iter().map(Vec::len).collect();
    let mut free: Vec<(usize, usize)> = Vec::new(); // (free end vertex, first pruned edge)
    let mut stack: Vec<usize> = (0..vertices.len()).filter(|&v| degree[v] == 1).collect();
    let mut chain_of = vec![usize::MAX; edges.len()];
    while let Some(v) = stack.pop() {
        if degree[v] != 1 {
            continue;
        }
        let Some(&e) = star[v].iter().find(|&&e| !removed[e]) else { continue };
        if edges[e].role == Role::Crease {
            dangling_crease.get_or_insert((e, v));
            continue;
        }
        removed[e] = true;
        let w = if edges[e].ends[0] == v { edges[e].ends[1] } else { edges[e].ends[0] };
        // The chain a pruned edge belongs to: the one its free end started, or the one pruned
        // through `v`.
        let chain = star[v].iter().map(|&f| chain_of[f]).find(|&c| c != usize::MAX).unwrap_or_else(|| {
            free.push((v, e));
            free.len() - 1
        });
        chain_of[e] = chain;
        degree[v] -= 1;
        degree[w] -= 1;
        if degree[w] == 1 {
            stack.push(w);
        }
    }
    // Refused after pruning, so that a drawing with no closed cut contour at all says that.
    let cuts_left = edges.iter().enumerate().any(|(e, x)| !removed[e] && x.role == Role::Cut);
    if let Some(&(v, e)) = free.first().filter(|_| !cuts_left) {
        return Err(Error::new(
            E::OpenOutline,
            src(edges[e].segment),
            format!(
                "no closed cut contour: every cut ends free (this one at {}); a carton blank needs a closed outline",
                at(vertices[v])
            ),
        ));
    }
    // A crease that ends inside a panel; reported after an open outline, the likelier cause.
    let dangling = dangling_crease.map(|(e, v)| {
        Error::new(
            E::DanglingCrease,
            src(edges[e].segment),
            format!(
                "the crease ends inside a panel at {} without meeting another line (within {} mm); \
                 extend it to the panel edge, or raise creaseOffset",
                at(vertices[v]),
                tol.crease_offset.max(snap)
            ),
        )
    });
    if removed.iter().any(|&r| r) {
        let (lo, hi) = edges
            .iter()
            .enumerate()
            .filter(|(e, _)| !removed[*e])
            .flat_map(|(_, e)| e.ends)
            .fold((DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)), |(lo, hi), v| {
                (lo.min(vertices[v]), hi.max(vertices[v]))
            });
        let size = if lo.x <= hi.x { (hi - lo).max_element() } else { 0.0 };
        // A chain's length, and its span from the free end (equal when it is straight).
        let mut length = vec![0.0; free.len()];
        let mut span = vec![0.0f64; free.len()];
        for (e, edge) in edges.iter().enumerate() {
            if removed[e] {
                let c = chain_of[e];
                length[c] += vertices[edge.ends[0]].distance(vertices[edge.ends[1]]);
                for w in edge.ends {
                    span[c] = span[c].max(vertices[w].distance(vertices[free[c].0]));
                }
            }
        }
        // A slit or relief cut is short and straight (or very short); a long or crooked loose
        // chain is an outline that fails to close. Every such end is named, the first in file order.
        let is_slit = |c: usize| {
            let straight = length[c] <= 1.02 * span[c] + snap;
            size > 0.0 && if straight { length[c] <= MAX_SLIT_SHARE * size } else { length[c] <= 0.05 * size }
        };
        let mut open: Vec<usize> = (0..free.len()).filter(|&c| !is_slit(c)).collect();
        open.sort_by_key(|&c| edges[free[c].1].segment);
        if let Some(&c) = open.first() {
            let (v, e) = free[c];
            let others: Vec<String> = open[1..].iter().take(5).map(|&o| at(vertices[free[o].0])).collect();
            let also = if others.is_empty() {
                String::new()
            } else {
                format!("; it is open at {} too", others.join(", "))
            };
            return Err(Error::new(
                E::OpenOutline,
                src(edges[e].segment),
                format!(
                    "the cut contour is open: this cut ends at {} without meeting another line (within \
                     {snap} mm), and its loose chain is {:.1} mm long, too long or crooked for a slit{also}; \
                     close the outline",
                    at(vertices[v]),
                    length[c]
                ),
            ));
        }
        for (c, &(v, e)) in free.iter().enumerate() {
            let what = format!(
                "the cut {} ends free at {} ({:.1} mm of cut)",
                src(edges[e].segment),
                at(vertices[v]),
                length[c]
            );
            warnings.push(format!("{what}: a slit, relief cut or notch, left out of the panel model (the panel is planned solid)"));
            loose.push((vertices[v], what));
        }
        if let Some(e) = dangling {
            return Err(e);
        }
        let mut index = vec![usize::MAX; vertices.len()];
        let mut kept_vertices = Vec::new();
        let mut kept_edges = Vec::new();
        for (e, mut edge) in std::mem::take(&mut edges).into_iter().enumerate() {
            if removed[e] {
                continue;
            }
            for end in &mut edge.ends {
                if index[*end] == usize::MAX {
                    index[*end] = kept_vertices.len();
                    kept_vertices.push(vertices[*end]);
                }
                *end = index[*end];
            }
            kept_edges.push(edge);
        }
        vertices = kept_vertices;
        edges = kept_edges;
    } else if let Some(e) = dangling {
        return Err(e);
    }
    Ok(((vertices, edges), loose))
}

/// The vertex half-edge `h` starts at: half-edge 2e runs along edge e, 2e + 1 back.
fn tail(edges: &[Edge], h: usize) -> usize {
    if h % 2 == 0 {
        edges[h / 2].ends[0]
    } else {
        edges[h / 2].ends[1]
    }
}

/// Step 3, face walk: every closed loop of half-edges with its signed area, and the loop each
/// half-edge is on.
fn face_loops(vertices: &[DVec2], edges: &[Edge]) -> (Vec<(Vec<usize>, f64)>, Vec<usize>) {
    let mut star: Vec<Vec<usize>> = vec![Vec::new(); vertices.len()];
    for (e, edge) in edges.iter().enumerate() {
        star[edge.ends[0]].push(2 * e);
        star[edge.ends[1]].push(2 * e + 1);
    }

    // Half-edge h = 2e runs ends[0] → ends[1], 2e + 1 back. Around each vertex the outgoing
    // half-edges are sorted counter-clockwise; the face walk turns to the next one clockwise,
    // which keeps the face on its left.
    let tail = |h: usize| if h % 2 == 0 { edges[h / 2].ends[0] } else { edges[h / 2].ends[1] };
    let head = |h: usize| tail(h ^ 1);
    for (v, hs) in star.iter_mut().enumerate() {
        let angle = |h: &usize| {
            let d = vertices[head(*h)] - vertices[v];
            libm::atan2(d.y, d.x)
        };
        hs.sort_by(|x, y| angle(x).total_cmp(&angle(y)).then(x.cmp(y)));
    }
    let mut slot = vec![0usize; 2 * edges.len()];
    for hs in &star {
        for (k, &h) in hs.iter().enumerate() {
            slot[h] = k;
        }
    }
    let next = |h: usize| {
        let v = head(h);
        let hs = &star[v];
        hs[(slot[h ^ 1] + hs.len() - 1) % hs.len()]
    };
    let mut face_of = vec![usize::MAX; 2 * edges.len()];
    let mut loops: Vec<(Vec<usize>, f64)> = Vec::new();
    for h0 in 0..2 * edges.len() {
        if face_of[h0] != usize::MAX {
            continue;
        }
        let mut hs = Vec::new();
        let mut h = h0;
        loop {
            face_of[h] = loops.len();
            hs.push(h);
            h = next(h);
            if h == h0 || hs.len() > 2 * edges.len() {
                break;
            }
        }
        let area = 0.5 * hs.iter().map(|&h| vertices[tail(h)].perp_dot(vertices[head(h)])).sum::<f64>();
        loops.push((hs, area));
    }
    (loops, face_of)
}

/// Step 4, one piece: with several outer contours, the pieces inside the blank are holes and the
/// arrangement is made again without them (`Some`); a piece outside it, or one holding a crease,
/// is refused.
fn without_holes(
    dieline: &Dieline,
    tol: Tolerances,
    skip: &HashSet<usize>,
    vertices: &[DVec2],
    edges: &[Edge],
    loops: &[(Vec<usize>, f64)],
) -> Result<Option<Arrangement>, Error> {
    let src = |i: usize| dieline.segments[i].source.clone();
    let tail = |h: usize| tail(edges, h);
    // One piece: every other contour must be a hole (cuts only, inside the blank), which is left
    // out, the panel around it planned as solid (conservative: more board, never fewer contacts).
    let mut parent: Vec<usize> = (0..vertices.len()).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for e in edges {
        let (a, b) = (find(&mut parent, e.ends[0]), find(&mut parent, e.ends[1]));
        parent[a] = b;
    }
    let outer: Vec<usize> = (0..loops.len()).filter(|&f| loops[f].1 <= 0.0).collect();
    if outer.len() > 1 {
        let comp: Vec<usize> = (0..vertices.len()).map(|v| find(&mut parent, v)).collect();
        let comp_of_loop = |f: usize| comp[tail(loops[f].0[0])];
        // The blank is the piece with the largest outline (the first of equals).
        let mut main = outer[0];
        for &f in &outer {
            if -loops[f].1 > -loops[main].1 {
                main = f;
            }
        }
        let polygon = |hs: &[usize]| hs.iter().map(|&h| vertices[tail(h)]).collect::<Vec<DVec2>>();
        let blank: Vec<Vec<DVec2>> = (0..loops.len())
            .filter(|&f| loops[f].1 > 0.0 && comp_of_loop(f) == comp_of_loop(main))
            .map(|f| polygon(&loops[f].0))
            .collect();
        let mut holes = skip.clone();
        let mut hole_warnings = Vec::new();
        let outside: Vec<usize> = outer
            .iter()
            .copied()
            .filter(|&f| f != main && !blank.iter().any(|poly| inside(vertices[tail(loops[f].0[0])], poly)))
            .collect();
        for &f in outer.iter().filter(|&&f| f != main) {
            let piece: Vec<usize> =
                (0..edges.len()).filter(|&e| comp[edges[e].ends[0]] == comp_of_loop(f)).collect();
            let first = &edges[piece[0]];
            let p = vertices[first.ends[0]];
            if let Some(&e) = piece.iter().find(|&&e| edges[e].role == Role::Crease) {
                return Err(Error::new(
                    E::Disconnected,
                    src(edges[e].segment),
                    format!(
                        "the file holds {} separate pieces and this crease is in one beside the largest \
                         (a second blank?); a carton blank must be one piece: import each blank alone",
                        outside.len() + 1
                    ),
                ));
            }
            if outside.contains(&f) {
                return Err(Error::new(
                    E::Disconnected,
                    src(first.segment),
                    format!(
                        "the file holds {} separate pieces (this one at {} lies outside the largest); a carton \
                         blank must be one piece: import each piece alone{}",
                        outside.len() + 1,
                        at(p),
                        if edges.iter().all(|e| e.role != Role::Crease) {
                            ", and draw its fold lines as creases"
                        } else {
                            ""
                        }
                    ),
                ));
            }
            hole_warnings.push(format!(
                "the cut contour at {} ({}) is a hole inside the blank: left out, the panel around it is planned as solid",
                at(p),
                src(first.segment)
            ));
            holes.extend(piece.iter().map(|&e| edges[e].segment));
        }
        let mut without = arrange_without(dieline, tol, &holes)?;
        hole_warnings.append(&mut without.warnings);
        without.warnings = hole_warnings;
        return Ok(Some(without));
    }
    Ok(None)
}

/// Step 5, faces: every loop but the outer contour is a face; each edge learns the faces on its
/// two sides, and a crease with the same face, or no face, on both is refused.
fn faces(
    dieline: &Dieline,
    vertices: Vec<DVec2>,
    mut edges: Vec<Edge>,
    loops: &[(Vec<usize>, f64)],
    face_of: &[usize],
    loose: &[(DVec2, String)],
    warnings: Vec<String>,
) -> Result<Arrangement, Error> {
    let src = |i: usize| dieline.segments[i].source.clone();
    let outer = loops.iter().position(|l| l.1 <= 0.0);
    let tail = |h: usize| tail(&edges, h);

    let mut faces = Vec::new();
    let mut index = vec![None; loops.len()];
    for (f, (hs, area)) in loops.iter().enumerate() {
        if Some(f) == outer {
            continue;
        }
        index[f] = Some(faces.len());
        faces.push(Face {
            vertices: hs.iter().map(|&h| tail(h)).collect(),
            edges: hs.iter().map(|&h| h / 2).collect(),
            area: *area,
        });
    }
    for (e, edge) in edges.iter_mut().enumerate() {
        edge.faces = [index[face_of[2 * e]], index[face_of[2 * e + 1]]];
    }
    for edge in &edges {
        if edge.faces[0] == edge.faces[1] {
            let what = match edge.role {
                Role::Crease => "the crease has the same panel on both sides: it ends inside the panel",
                _ => "the cut has the same region on both sides: it is a slit into a panel or a stray line",
            };
            return Err(Error::new(E::DanglingCrease, src(edge.segment), what));
        }
        if edge.role == Role::Crease && edge.faces.contains(&None) {
            // A loose cut taken for a slit may really be where the outline fails to close: the
            // one whose free end is nearest this crease.
            let [u, v] = edge.ends;
            let gap = |p: DVec2| project(p, vertices[u], vertices[v]).1;
            let nearest = loose.iter().min_by(|a, b| gap(a.0).total_cmp(&gap(b.0)));
            let hint =
                nearest.map_or(String::new(), |(_, what)| format!(" (or the outline is open: {what})"));
            return Err(Error::new(
                E::DanglingCrease,
                src(edge.segment),
                format!(
                    "the crease lies on the blank's outer contour: it has a panel on one side only{hint}"
                ),
            ));
        }
    }
    if faces.is_empty() {
        return Err(Error::new(E::Empty, "", "the lines enclose no region"));
    }
    Ok(Arrangement { vertices, edges, faces, warnings })
}

/// The creases between one pair of panels, merged.
struct Link {
    faces: [usize; 2],
    a: DVec2,
    b: DVec2,
    angle: Option<f64>,
    id: Option<String>,
    source: String,
}

impl Arrangement {
    /// Face `f`'s loop without near-collinear vertices (counter-clockwise, mm).
    fn outline(&self, f: usize) -> Vec<DVec2> {
        let mut pts: Vec<DVec2> = self.faces[f].vertices.iter().map(|&v| self.vertices[v]).collect();
        let mut k = 0;
        while pts.len() > 3 && k < pts.len() {
            let n = pts.len();
            let (a, b, c) = (pts[(k + n - 1) % n], pts[k], pts[(k + 1) % n]);
            let chord = c - a;
            if chord.length() > 0.0 && chord.perp_dot(b - a).abs() / chord.length() <= COLLINEAR {
                pts.remove(k);
                k = k.saturating_sub(1);
            } else {
                k += 1;
            }
        }
        pts
    }

    /// The creases that sit off the panel edge by the same small step at both ends — a crease
    /// drawn 0.5 mm below a slot end, or shortened by shoulder cuts — with the move that puts
    /// them on the edge: the dieline segments to move and by how much.
    ///
    /// In a face's loop, a run of crease edges ends at `v`; the next edge `v → w` is a short cut
    /// (at most `tol.crease_offset`) across the crease, and the edge after `w` runs on along the
    /// crease's direction: the crease belongs on the line through `w`.
    pub(crate) fn crease_steps(&self, tol: Tolerances, dieline: &Dieline) -> Vec<(Vec<usize>, DVec2)> {
        let mut out: Vec<(Vec<usize>, DVec2)> = Vec::new();
        let mut done: HashSet<[usize; 2]> = HashSet::new();
        for (f, face) in self.faces.iter().enumerate() {
            let n = face.edges.len();
            let other = |i: usize| {
                let e = &self.edges[face.edges[i % n]];
                match (e.role, e.faces) {
                    (Role::Crease, [Some(a), Some(b)]) => Some(if a == f { b } else { a }),
                    _ => None,
                }
            };
            let vertex = |i: usize| self.vertices[face.vertices[i % n]];
            for i0 in 0..n {
                let Some(g) = other(i0) else { continue };
                if other(i0 + n - 1) == Some(g) {
                    continue; // not the start of a run
                }
                let mut i1 = i0;
                while i1 + 1 < i0 + n && other(i1 + 1) == Some(g) {
                    i1 += 1;
                }
                if i1 + 1 >= i0 + n || n < 4 || !done.insert([f.min(g), f.max(g)]) {
                    continue;
                }
                let (start, end) = (vertex(i0), vertex(i1 + 1));
                let d = (end - start).normalize();
                // The step at one end: `v` the run's end, `w` across the short cut, `x` beyond.
                let step = |v: DVec2, w: DVec2, x: DVec2, cut: usize| -> Option<DVec2> {
                    let e = &self.edges[face.edges[cut % n]];
                    let across = w - v;
                    let len = across.length();
                    let beyond = (x - w).normalize();
                    let ok = e.role == Role::Cut
                        && len > 1e-9
                        && len <= tol.crease_offset
                        && across.dot(d).abs() <= 0.25 * len
                        && beyond.perp_dot(d).abs() <= 0.02
                        && beyond.dot(d) > 0.0;
                    ok.then(|| across - d * across.dot(d))
                };
                // At the end: v = end, w = next vertex, x = the one after (the edge after w runs
                // on along d). At the start: w = the previous vertex, x = the one before it (the
                // edge x → w runs along d into the step), so `beyond` is w − x.
                let at_end = step(end, vertex(i1 + 2), vertex(i1 + 3), i1 + 1);
                let before = |k: usize| vertex(i0 + 2 * n - k);
                let at_start = step(start, before(1), 2.0 * before(1) - before(2), i0 + n - 1);
                let (Some(a), Some(b)) = (at_start, at_end) else { continue };
                if a.distance(b) > tol.snap {
                    continue;
                }
                let delta = (a + b) * 0.5;
                // Move whole dieline segments only when they lie within this run.
                let mut segments: Vec<usize> =
                    (i0..=i1).map(|i| self.edges[face.edges[i % n]].segment).collect();
                segments.sort_unstable();
                segments.dedup();
                let len = start.distance(end);
                let within = segments.iter().all(|&k| {
                    let sg = &dieline.segments[k];
                    [sg.a, sg.b].iter().all(|p| {
                        let t = (*p - start).dot(d);
                        t >= -tol.snap && t <= len + tol.snap && (*p - start).perp_dot(d).abs() <= tol.snap
                    })
                });
                if within {
                    out.push((segments, delta));
                }
            }
        }
        out
    }

    /// For each face, whether a crease joins it to another face.
    fn reached(&self) -> Vec<bool> {
        let mut reached = vec![false; self.faces.len()];
        for e in &self.edges {
            if let (Role::Crease, [Some(f), Some(g)]) = (e.role, e.faces) {
                reached[f] = true;
                reached[g] = true;
            }
        }
        reached
    }

    /// The face containing `point`, if any.
    #[must_use]
    pub fn face_at(&self, point: DVec2) -> Option<usize> {
        self.faces.iter().position(|f| {
            let pts: Vec<DVec2> = f.vertices.iter().map(|&v| self.vertices[v]).collect();
            inside(point, &pts)
        })
    }

    /// The creases: the crease pieces grouped by the pair of faces they join, each group's line
    /// (its longest unbroken run), angle and id.
    fn links(&self, dieline: &Dieline) -> Result<Vec<Link>, Error> {
        let seg = |e: usize| &dieline.segments[self.edges[e].segment];
        // Crease pieces grouped by the pair of faces they join.
        let mut links: Vec<Link> = Vec::new();
        let mut pair: HashMap<[usize; 2], usize> = HashMap::new();
        let mut pieces: Vec<Vec<usize>> = Vec::new();
        for (e, edge) in self.edges.iter().enumerate() {
            let (Role::Crease, [Some(f), Some(g)]) = (edge.role, edge.faces) else { continue };
            let key = [f.min(g), f.max(g)];
            let k = *pair.entry(key).or_insert_with(|| {
                links.push(Link {
                    faces: key,
                    a: DVec2::ZERO,
                    b: DVec2::ZERO,
                    angle: None,
                    id: None,
                    source: seg(e).source.clone(),
                });
                pieces.push(Vec::new());
                links.len() - 1
            });
            pieces[k].push(e);
        }
        for (link, es) in links.iter_mut().zip(&pieces) {
            let [u, v] = self.edges[es[0]].ends;
            let (p0, dir) = (self.vertices[u], (self.vertices[v] - self.vertices[u]).normalize());
            // The pieces as intervals along the line; where a cut-out (a lock tab) interrupts the
            // crease, the longest unbroken run is the crease's line (the axis is the same).
            let mut runs: Vec<(f64, DVec2, f64, DVec2)> = Vec::new();
            for &e in es {
                let s = seg(e);
                let [u, v] = self.edges[e].ends;
                let (pu, pv) = (self.vertices[u], self.vertices[v]);
                let (tu, tv) = ((pu - p0).dot(dir), (pv - p0).dot(dir));
                runs.push(if tu <= tv { (tu, pu, tv, pv) } else { (tv, pv, tu, pu) });
                for w in self.edges[e].ends {
                    let p = self.vertices[w];
                    if dir.perp_dot(p - p0).abs() > 0.01 {
                        return Err(Error::new(
                            E::BadShape,
                            s.source.clone(),
                            format!(
                                "the creases between two panels are not on one line (this one bends at {}); \
                                 a crease must be straight",
                                at(p)
                            ),
                        ));
                    }
                }
                // Readers give an angle only where the file sets one (0° only for a named flat crease).
                if let Some(angle) = s.angle {
                    if link.angle.is_some_and(|b| b != angle) {
                        return Err(Error::new(
                            E::BadOption,
                            s.source.clone(),
                            format!("the pieces of one crease fold to different angles ({angle}° here)"),
                        ));
                    }
                    link.angle = Some(angle);
                }
                if link.id.is_none() {
                    link.id.clone_from(&s.id);
                }
            }
            // Touching pieces merge into runs; the first of the longest runs is the line.
            runs.sort_by(|x, y| x.0.total_cmp(&y.0));
            let mut merged: Vec<(f64, DVec2, f64, DVec2)> = Vec::new();
            for r in runs {
                match merged.last_mut() {
                    Some(c) if r.0 <= c.2 + 1e-6 => {
                        if r.2 > c.2 {
                            (c.2, c.3) = (r.2, r.3);
                        }
                    }
                    _ => merged.push(r),
                }
            }
            let longest = merged.into_iter().reduce(|b, r| if r.2 - r.0 > b.2 - b.0 + 1e-9 { r } else { b });
            if let Some((_, a, _, b)) = longest {
                link.a = a;
                link.b = b;
            }
        }
        Ok(links)
    }

    /// The panels: the faces a crease reaches (all of them, left out faces named as waste).
    fn linked_panels(
        &self,
        dieline: &Dieline,
        links: &[Link],
        warnings: &mut Vec<String>,
    ) -> Result<Vec<usize>, Error> {
        // Faces no crease reaches are waste (when there is anything else).
        let linked = self.reached();
        Ok(if links.is_empty() {
            if self.faces.len() > 1 {
                return Err(Error::new(
                    E::Empty,
                    "",
                    format!("the lines make {} regions but no crease joins any two", self.faces.len()),
                ));
            }
            vec![0]
        } else {
            for (f, face) in self.faces.iter().enumerate() {
                if !linked[f] {
                    let first = self.vertices[face.vertices[0]];
                    warnings.push(format!(
                        "the region at {} ({:.0} mm², bounded by {}) is joined to no panel by a crease: left out as waste",
                        at(first),
                        face.area,
                        dieline.segments[self.edges[face.edges[0]].segment].source
                    ));
                }
            }
            (0..self.faces.len()).filter(|&f| linked[f]).collect()
        })
    }

    /// The strips of a double score interrupted by cut-outs, left out but the longest; each
    /// face's links, and which links are left out with them.
    fn drop_twin_strips(
        &self,
        links: &[Link],
        panels: &mut Vec<usize>,
        warnings: &mut Vec<String>,
    ) -> Result<(Vec<Vec<usize>>, Vec<bool>), Error> {
        // A double score interrupted by cut-outs (lock-tab slots) leaves several narrow strips, each
        // hinged to both the same two panels along the same two lines: parallel copies of one
        // hinge, which close loops a tree cannot take. The longest strip stays as the hinge; the
        // others fold with it and are left out, each named.
        let collinear = |l: &Link, m: &Link| {
            let d = (l.b - l.a).normalize();
            d.perp_dot(m.a - l.a).abs() <= 0.01 && d.perp_dot(m.b - l.a).abs() <= 0.01
        };
        // Each face's links, and the face across a link.
        let mut face_links: Vec<Vec<usize>> = vec![Vec::new(); self.faces.len()];
        for (k, l) in links.iter().enumerate() {
            face_links[l.faces[0]].push(k);
            face_links[l.faces[1]].push(k);
        }
        let other =
            |k: usize, f: usize| if links[k].faces[0] == f { links[k].faces[1] } else { links[k].faces[0] };
        let length = |f: usize| face_links[f].iter().map(|&k| links[k].a.distance(links[k].b)).sum::<f64>();
        let mut skipped_link = vec![false; links.len()];
        let mut dropped: HashSet<usize> = HashSet::new();
        for &s in panels.iter() {
            let [k1, k2] = face_links[s][..] else { continue };
            let (x, y) = (other(k1, s), other(k2, s));
            if x == y || dropped.contains(&s) {
                continue;
            }
            // The strips parallel to s: the same two neighbours along the same two lines.
            let twins: Vec<usize> = panels
                .iter()
                .copied()
                .filter(|&t| t != s && !dropped.contains(&t))
                .filter(|&t| match face_links[t][..] {
                    [m1, m2] => {
                        let (tx, ty) = (other(m1, t), other(m2, t));
                        let (mx, my) = if tx == x { (m1, m2) } else { (m2, m1) };
                        ((tx == x && ty == y) || (tx == y && ty == x))
                            && collinear(&links[k1], &links[mx])
                            && collinear(&links[k2], &links[my])
                    }
                    _ => false,
                })
                .collect();
            if twins.is_empty() {
                continue;
            }
            let keep = std::iter::once(s).chain(twins.iter().copied()).fold(s, |best, f| {
                if length(f) > length(best) * (1.0 + 1e-9) {
                    f
                } else {
                    best
                }
            });
            for f in std::iter::once(s).chain(twins) {
                if f != keep {
                    dropped.insert(f);
                    for &k in &face_links[f] {
                        skipped_link[k] = true;
                    }
                    let first = self.vertices[self.faces[f].vertices[0]];
                    warnings.push(format!(
                        "the strip at {} ({:.0} mm², between {} and another panel) is a piece of a double score \
                         interrupted by a cut-out: it folds with the longest piece and is left out",
                        at(first),
                        self.faces[f].area,
                        links[face_links[f][0]].source
                    ));
                }
            }
        }
        panels.retain(|f| !dropped.contains(f));
        if panels.len() > MAX_CREASES + 1 {
            return Err(Error::new(
                E::TooMany,
                "",
                format!("{} panels; at most {} are supported", panels.len(), MAX_CREASES + 1),
            ));
        }
        Ok((face_links, skipped_link))
    }

    /// The carton these faces and creases make (the module's steps 3 to 5).
    pub(crate) fn carton(
        &self,
        dieline: &Dieline,
        options: &ImportOptions,
        thickness: f64,
        warnings: &mut Vec<String>,
    ) -> Result<CartonSpec, Error> {
        let links = self.links(dieline)?;
        let mut panels = self.linked_panels(dieline, &links, warnings)?;
        let (face_links, skipped_link) = self.drop_twin_strips(&links, &mut panels, warnings)?;
        let other =
            |k: usize, f: usize| if links[k].faces[0] == f { links[k].faces[1] } else { links[k].faces[0] };

        // Names from the file's labels, then generated ones.
        let mut name: Vec<Option<String>> = vec![None; self.faces.len()];
        for label in &dieline.faces {
            if let Some(f) = self.face_at(label.point) {
                if name[f].is_none() {
                    name[f] = Some(label.id.clone());
                }
            }
        }

        // The base, then the breadth-first tree.
        // Unlabelled panels are p1, p2, … from the largest down, so names do not depend on the
        // base chosen (p1 is the default base).
        let mut taken: HashSet<String> = name.iter().flatten().cloned().collect();
        let mut by_size = panels.clone();
        by_size.sort_by(|&f, &g| self.faces[g].area.total_cmp(&self.faces[f].area).then(f.cmp(&g)));
        let mut counter = 0;
        for &f in &by_size {
            if name[f].is_none() {
                let id = loop {
                    counter += 1;
                    let id = format!("p{counter}");
                    if !taken.contains(&id) {
                        break id;
                    }
                };
                taken.insert(id.clone());
                name[f] = Some(id);
            }
        }

        // The file's base (FOLD) is a suggestion; the options' base must exist.
        let find = |id: &str| panels.iter().copied().find(|&f| name[f].as_deref() == Some(id));
        let base = match (&options.base, &dieline.base) {
            (Some(id), _) => find(id).ok_or_else(|| {
                Error::new(
                    E::UnknownId,
                    "options.base",
                    format!("no panel \"{id}\" (import once without it to see the panel ids)"),
                )
            })?,
            (None, Some(id)) => find(id).unwrap_or_else(|| largest(&self.faces, &panels)),
            (None, None) => largest(&self.faces, &panels),
        };
        let adjacent: Vec<Vec<usize>> =
            face_links.iter().map(|ks| ks.iter().copied().filter(|&k| !skipped_link[k]).collect()).collect();
        let mut up: Vec<Option<usize>> = vec![None; self.faces.len()];
        let mut seen = vec![false; self.faces.len()];
        let mut used = vec![false; links.len()];
        let mut order = vec![base];
        let mut tree: Vec<usize> = Vec::new();
        seen[base] = true;
        let mut queue = VecDeque::from([base]);
        while let Some(f) = queue.pop_front() {
            for &k in &adjacent[f] {
                let g = other(k, f);
                if seen[g] {
                    continue;
                }
                seen[g] = true;
                used[k] = true;
                up[g] = Some(k);
                order.push(g);
                tree.push(k);
                queue.push_back(g);
            }
        }
        let pname = |f: usize| name[f].clone().unwrap_or_default();
        if let Some(&f) = panels.iter().find(|&&f| !seen[f]) {
            return Err(Error::new(
                E::Disconnected,
                format!("panel {}", pname(f)),
                "the panel is joined to the base by no crease",
            ));
        }
        if let Some(k) = (0..links.len()).find(|&k| !used[k] && !skipped_link[k]) {
            let [f, g] = links[k].faces;
            let path = |mut x: usize| {
                let mut p = vec![x];
                while let Some(l) = up[x] {
                    x = other(l, x);
                    p.push(x);
                }
                p
            };
            let (pf, pg) = (path(f), path(g));
            // The loop from the panels' nearest common ancestor down to f, across, and up from g.
            let common = pf.iter().copied().find(|x| pg.contains(x)).unwrap_or(base);
            let mut cycle: Vec<String> = vec![pname(common)];
            let down: Vec<String> = pf.iter().take_while(|&&x| x != common).map(|&x| pname(x)).collect();
            cycle.extend(down.into_iter().rev());
            cycle.extend(pg.iter().take_while(|&&x| x != common).map(|&x| pname(x)));
            cycle.push(pname(common));
            let (a, b) = (links[k].a, links[k].b);
            return Err(Error::new(
                E::ClosedLoop,
                links[k].source.clone(),
                format!(
                    "this crease, from {} to {}, closes the loop of panels {}: a glued joint or a tube cannot be \
                     folded as a tree. Leave one crease of the loop out (this one, or the one joining the glue \
                     flap): draw it as a cut, and import again",
                    at(a),
                    at(b),
                    cycle.join(" – ")
                ),
            ));
        }

        // Outlines: the face loops without near-collinear vertices. A non-convex one (an L-shaped
        // flap, a locking tab) is one rigid body; the model splits it into convex pieces.
        let mut panel_specs = Vec::with_capacity(order.len());
        for &f in &order {
            let pts = self.outline(f);
            panel_specs.push(PanelSpec { id: pname(f), outline: pts.iter().map(|p| [p.x, p.y]).collect() });
        }

        // Creases in tree order; unnamed ones are c1, c2, … in the order the file draws them.
        let mut crease_taken: HashSet<String> = links.iter().filter_map(|l| l.id.clone()).collect();
        let mut counter = 0;
        let mut generated: Vec<Option<String>> = vec![None; links.len()];
        for (k, l) in links.iter().enumerate() {
            if l.id.is_none() {
                generated[k] = Some(loop {
                    counter += 1;
                    let id = format!("c{counter}");
                    if !crease_taken.contains(&id) {
                        crease_taken.insert(id.clone());
                        break id;
                    }
                });
            }
        }
        let mut creases = Vec::with_capacity(tree.len());
        let mut known: HashSet<String> = HashSet::new();
        for &k in &tree {
            let l = &links[k];
            let id = l.id.clone().or_else(|| generated[k].clone()).unwrap_or_default();
            let child = if up[l.faces[0]] == Some(k) { l.faces[0] } else { l.faces[1] };
            let parent = if child == l.faces[0] { l.faces[1] } else { l.faces[0] };
            let final_angle = options.angles.get(&id).copied().or(l.angle).unwrap_or(90.0);
            known.insert(id.clone());
            creases.push(CreaseSpec {
                id,
                parent: pname(parent),
                child: pname(child),
                line: [[l.a.x, l.a.y], [l.b.x, l.b.y]],
                initial: 0.0,
                final_angle,
            });
        }
        if let Some(id) = options.angles.keys().find(|id| !known.contains(*id)) {
            let ids: Vec<&str> = creases.iter().map(|c| c.id.as_str()).collect();
            return Err(Error::new(
                E::UnknownId,
                format!("options.angles.{id}"),
                format!("no crease \"{id}\" (the creases are {})", ids.join(", ")),
            ));
        }
        // DXF has no title: its cartons stay unnamed, and the caller shows the file name.
        let spec_name = options.name.clone().unwrap_or_else(|| dieline.name.clone());
        Ok(CartonSpec {
            format: CARTON_FORMAT.to_owned(),
            name: spec_name,
            thickness,
            base: pname(base),
            panels: panel_specs,
            creases,
            cell: None,
        })
    }
}

fn largest(faces: &[Face], panels: &[usize]) -> usize {
    // The first of equal largest panels, so ties are stable.
    let mut best = panels[0];
    for &f in panels {
        if faces[f].area > faces[best].area * (1.0 + 1e-9) {
            best = f;
        }
    }
    best
}
