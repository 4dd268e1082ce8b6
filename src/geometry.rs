//! Geometry helpers used everywhere: polygons, boxes, rigid frames, rounding.

use glam::{DQuat, DVec2, DVec3};

/// Twice the signed area of a polygon (positive when counter-clockwise).
#[must_use]
pub(crate) fn area2(pts: &[DVec2]) -> f64 {
    let n = pts.len();
    (0..n).map(|i| pts[i].perp_dot(pts[(i + 1) % n])).sum()
}

/// The area centroid of a simple polygon.
#[must_use]
pub(crate) fn centroid(outline: &[DVec2]) -> DVec2 {
    let n = outline.len();
    let (mut c, mut a) = (DVec2::ZERO, 0.0);
    for k in 0..n {
        let (p, q) = (outline[k], outline[(k + 1) % n]);
        let w = p.perp_dot(q);
        a += w;
        c += (p + q) * w;
    }
    c / (3.0 * a)
}

/// Whether `point` is inside the simple polygon `loop_` (even-odd rule).
#[must_use]
pub(crate) fn inside(point: DVec2, loop_: &[DVec2]) -> bool {
    let n = loop_.len();
    let mut odd = false;
    for k in 0..n {
        let (p, q) = (loop_[k], loop_[(k + 1) % n]);
        if (p.y > point.y) != (q.y > point.y) {
            let x = p.x + (point.y - p.y) * (q.x - p.x) / (q.y - p.y);
            if x > point.x {
                odd = !odd;
            }
        }
    }
    odd
}

/// A point strictly inside a simple counter-clockwise polygon: the centroid when it is inside
/// (always, for a convex one), else the centroid of the largest convex piece.
#[must_use]
pub(crate) fn interior_point(pts: &[DVec2]) -> DVec2 {
    if pts.len() < 3 || area2(pts).abs() <= 1e-12 {
        return pts.first().copied().unwrap_or(DVec2::ZERO);
    }
    let c = centroid(pts);
    if c.is_finite() && inside(c, pts) {
        return c;
    }
    let ccw: Vec<DVec2> = if area2(pts) < 0.0 { pts.iter().rev().copied().collect() } else { pts.to_vec() };
    convex_pieces(&ccw)
        .into_iter()
        .max_by(|a, b| area2(a).total_cmp(&area2(b)))
        .map_or(pts[0], |p| centroid(&p))
}

/// Whether the closed polygon has two edges that cross or touch other than at their shared
/// vertex (O(n²): outlines are short).
#[must_use]
pub(crate) fn crosses_itself(pts: &[DVec2]) -> bool {
    let n = pts.len();
    let seg = |k: usize| (pts[k], pts[(k + 1) % n]);
    for i in 0..n {
        for j in i + 1..n {
            // Neighbours share a vertex; they cross only by folding back onto each other.
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let ((a, b), (c, d)) = (seg(i), seg(j));
            if adjacent {
                let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                let (u, v) = (p - shared, q - shared);
                if u.perp_dot(v).abs() <= 1e-9 * u.length() * v.length() && u.dot(v) > 0.0 {
                    return true;
                }
                continue;
            }
            if segments_meet(a, b, c, d) {
                return true;
            }
        }
    }
    false
}

fn segments_meet(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let orient = |p: DVec2, q: DVec2, r: DVec2| (q - p).perp_dot(r - p);
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: DVec2, q: DVec2, r: DVec2, o: f64| {
        o == 0.0 && r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

/// The index of a reflex (clockwise-turning) vertex of a counter-clockwise outline, if any.
#[must_use]
pub(crate) fn reflex(pts: &[DVec2]) -> Option<usize> {
    let n = pts.len();
    (0..n).find(|&k| (pts[k] - pts[(k + n - 1) % n]).perp_dot(pts[(k + 1) % n] - pts[k]) < 0.0)
}

/// Where the line `from + t·dir` meets the line through `a`–`b`: `(t, u)` with the point at
/// `a + u·(b − a)`; `None` when they are parallel.
#[must_use]
pub(crate) fn ray_meets(from: DVec2, dir: DVec2, a: DVec2, b: DVec2) -> Option<(f64, f64)> {
    let e = b - a;
    let denom = dir.perp_dot(e);
    if denom.abs() < 1e-12 {
        return None;
    }
    Some(((a - from).perp_dot(e) / denom, (a - from).perp_dot(dir) / denom))
}

/// Where the ray from vertex `k` along `dir` first meets the polygon's boundary: the edge index
/// (edge j runs from vertex j to j + 1) and the point. Edges at `k` itself are not counted.
fn ray_hit(pts: &[DVec2], k: usize, dir: DVec2) -> Option<(usize, DVec2)> {
    let n = pts.len();
    let from = pts[k];
    let mut best: Option<(f64, usize, DVec2)> = None;
    for j in 0..n {
        if j == k || (j + 1) % n == k {
            continue;
        }
        let Some((t, u)) = ray_meets(from, dir, pts[j], pts[(j + 1) % n]) else { continue };
        if t > 1e-9 && (-1e-9..=1.0 + 1e-9).contains(&u) && best.is_none_or(|(bt, _, _)| t < bt) {
            best = Some((t, j, from + dir * t));
        }
    }
    best.map(|(_, j, p)| (j, p))
}

/// Drops repeated and collinear vertices (within `tol` mm of the chord of their neighbours).
fn tidy(mut pts: Vec<DVec2>, tol: f64) -> Vec<DVec2> {
    let mut k = 0;
    while pts.len() > 3 && k < pts.len() {
        let n = pts.len();
        let (a, b, c) = (pts[(k + n - 1) % n], pts[k], pts[(k + 1) % n]);
        let chord = c - a;
        let off = if chord.length() > 0.0 { chord.perp_dot(b - a).abs() / chord.length() } else { 0.0 };
        if b.distance(a) <= tol || (off <= tol && (b - a).dot(c - b) >= 0.0) {
            pts.remove(k);
            k = k.saturating_sub(1);
        } else {
            k += 1;
        }
    }
    pts
}

/// A simple counter-clockwise outline as convex counter-clockwise pieces whose union it is: each
/// reflex vertex is cut off along the continuation of its incoming edge to the far boundary, so
/// every cut removes at least one reflex vertex and a convex outline stays one piece.
#[must_use]
pub(crate) fn convex_pieces(outline: &[DVec2]) -> Vec<Vec<DVec2>> {
    let mut done = Vec::new();
    let mut todo = vec![outline.to_vec()];
    // Each cut removes a reflex vertex and adds none: n cuts at most.
    let mut budget = 4 * outline.len() + 4;
    while let Some(pts) = todo.pop() {
        let Some(k) = reflex(&pts).filter(|_| budget > 0) else {
            done.push(pts);
            continue;
        };
        budget -= 1;
        let n = pts.len();
        let dir = (pts[k] - pts[(k + n - 1) % n]).normalize();
        let Some((j, hit)) = ray_hit(&pts, k, dir) else {
            done.push(pts);
            continue;
        };
        // Piece one: k, k+1, …, j, hit. Piece two: hit, j+1, …, k.
        let mut one = Vec::new();
        let mut i = k;
        loop {
            one.push(pts[i]);
            if i == j {
                break;
            }
            i = (i + 1) % n;
        }
        one.push(hit);
        let mut two = vec![hit];
        let mut i = (j + 1) % n;
        loop {
            two.push(pts[i]);
            if i == k {
                break;
            }
            i = (i + 1) % n;
        }
        for piece in [one, two] {
            let piece = tidy(piece, 1e-9);
            if piece.len() >= 3 && area2(&piece) > 1e-9 {
                todo.push(piece);
            }
        }
    }
    done
}

/// An axis-aligned box (mm).
#[derive(Clone, Copy, Debug)]
pub struct Aabb {
    pub(crate) min: DVec3,
    pub(crate) max: DVec3,
}

impl Aabb {
    /// The box holding nothing: its union with any box is that box.
    pub(crate) const EMPTY: Aabb =
        Aabb { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) };

    /// The box of `points`.
    pub(crate) fn of(points: impl Iterator<Item = DVec3>) -> Self {
        let mut a = Self::EMPTY;
        for p in points {
            a.min = DVec3::select(p.cmplt(a.min), p, a.min);
            a.max = DVec3::select(p.cmpgt(a.max), p, a.max);
        }
        a
    }

    /// The union of the boxes `include` takes (by index), componentwise `b < a ? b : a` for the
    /// low corner and `a < b ? b : a` for the high one.
    #[cfg(not(target_arch = "wasm32"))]
    pub(crate) fn hull(boxes: &[Aabb], include: impl Fn(usize) -> bool) -> Aabb {
        let mut h = Self::EMPTY;
        for (i, b) in boxes.iter().enumerate() {
            if include(i) {
                h.min = DVec3::select(b.min.cmplt(h.min), b.min, h.min);
                h.max = DVec3::select(h.max.cmplt(b.max), b.max, h.max);
            }
        }
        h
    }

    /// [`Self::hull`] on wasm32, in SIMD lanes: the same comparisons as SIMD's `pmin`
    /// (`b < a ? b : a`) and `pmax` (`a < b ? b : a`), one instruction each, so the boxes are
    /// bit for bit the native ones. (With `f64::min`, a libm call on wasm32, the state figures
    /// of fefco-0427's search took four times their native time in V8.)
    #[cfg(target_arch = "wasm32")]
    #[target_feature(enable = "simd128")]
    pub(crate) fn hull(boxes: &[Aabb], include: impl Fn(usize) -> bool) -> Aabb {
        use core::arch::wasm32::{f64x2, f64x2_extract_lane, f64x2_pmax, f64x2_pmin, f64x2_splat};
        let (mut lo_xy, mut lo_z) = (f64x2_splat(f64::INFINITY), f64x2_splat(f64::INFINITY));
        let (mut hi_xy, mut hi_z) = (f64x2_splat(f64::NEG_INFINITY), f64x2_splat(f64::NEG_INFINITY));
        for (i, b) in boxes.iter().enumerate() {
            if include(i) {
                lo_xy = f64x2_pmin(lo_xy, f64x2(b.min.x, b.min.y));
                lo_z = f64x2_pmin(lo_z, f64x2_splat(b.min.z));
                hi_xy = f64x2_pmax(hi_xy, f64x2(b.max.x, b.max.y));
                hi_z = f64x2_pmax(hi_z, f64x2_splat(b.max.z));
            }
        }
        let lane = |xy, z| {
            DVec3::new(f64x2_extract_lane::<0>(xy), f64x2_extract_lane::<1>(xy), f64x2_extract_lane::<0>(z))
        };
        Aabb { min: lane(lo_xy, lo_z), max: lane(hi_xy, hi_z) }
    }

    /// Whether the boxes come within `margin` of each other.
    #[cfg(not(target_arch = "wasm32"))]
    pub(crate) fn overlaps(&self, o: &Aabb, margin: f64) -> bool {
        (self.min - margin).cmple(o.max).all() && (o.min - margin).cmple(self.max).all()
    }

    /// [`Self::overlaps`] on wasm32: the same six subtractions and comparisons in three SIMD
    /// ones (x and y of either box, then both z), and no branch between them. The broad phase
    /// runs it for every candidate pair of every fold check (a quarter of fefco-0427's plan).
    #[cfg(target_arch = "wasm32")]
    #[target_feature(enable = "simd128")]
    #[inline]
    pub(crate) fn overlaps(&self, o: &Aabb, margin: f64) -> bool {
        use core::arch::wasm32::{f64x2, f64x2_le, f64x2_splat, f64x2_sub, i64x2_all_true, v128_and};
        let m = f64x2_splat(margin);
        let xy = f64x2_le(f64x2_sub(f64x2(self.min.x, self.min.y), m), f64x2(o.max.x, o.max.y));
        let yx = f64x2_le(f64x2_sub(f64x2(o.min.x, o.min.y), m), f64x2(self.max.x, self.max.y));
        let z = f64x2_le(f64x2_sub(f64x2(self.min.z, o.min.z), m), f64x2(o.max.z, self.max.z));
        i64x2_all_true(v128_and(v128_and(xy, yx), z))
    }
}

/// A rigid transform: rotate, then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The rotation.
    pub rotation: DQuat,
    /// The translation (mm).
    pub translation: DVec3,
}

impl Frame {
    /// The identity transform.
    pub const IDENTITY: Self = Self { rotation: DQuat::IDENTITY, translation: DVec3::ZERO };

    /// The rotation by `angle` radians about the line through `point` along unit `axis`.
    #[must_use]
    pub fn about_axis(point: DVec3, axis: DVec3, angle: f64) -> Self {
        let rotation = turn(axis, angle);
        Self { rotation, translation: point - rotation * point }
    }

    /// Applies the transform to a point.
    #[must_use]
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.rotation * p + self.translation
    }

    /// Applies the rotation to a direction.
    #[must_use]
    pub fn vector(&self, v: DVec3) -> DVec3 {
        self.rotation * v
    }

    /// `self ∘ other`: applies `other` first.
    #[must_use]
    pub fn then_local(&self, other: &Frame) -> Frame {
        Frame { rotation: self.rotation * other.rotation, translation: self.point(other.translation) }
    }

    /// The inverse transform.
    #[must_use]
    pub fn inverse(&self) -> Frame {
        let rotation = self.rotation.inverse();
        Frame { rotation, translation: -(rotation * self.translation) }
    }

    /// The 4×4 matrix, column-major (three.js `Matrix4.fromArray` order).
    #[must_use]
    pub fn to_cols_array(&self) -> [f64; 16] {
        glam::DMat4::from_rotation_translation(self.rotation, self.translation).to_cols_array()
    }
}

/// `v` rounded to `digits` decimals (half away from zero), without a negative zero: what every
/// written figure is rounded with.
#[must_use]
pub(crate) fn round(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    let r = libm::round(v * k) / k;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// The rotation by `angle` radians about the unit `axis` (libm's sine and cosine of the half
/// angle, so native and wasm32 agree bit for bit).
#[must_use]
pub(crate) fn turn(axis: DVec3, angle: f64) -> DQuat {
    let (s, c) = (libm::sin(angle * 0.5), libm::cos(angle * 0.5));
    DQuat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(pts: &[[f64; 2]]) -> Vec<DVec2> {
        pts.iter().map(|p| DVec2::from(*p)).collect()
    }

    #[test]
    fn an_l_shape_is_two_convex_pieces_of_the_same_area() {
        let l = poly(&[[0.0, 0.0], [20.0, 0.0], [20.0, 10.0], [10.0, 10.0], [10.0, 30.0], [0.0, 30.0]]);
        let pieces = convex_pieces(&l);
        assert_eq!(pieces.len(), 2);
        assert!(pieces.iter().all(|p| reflex(p).is_none()));
        let total: f64 = pieces.iter().map(|p| area2(p)).sum();
        assert!((total - area2(&l)).abs() < 1e-9);
        assert!(!inside(centroid(&l), &l) || inside(interior_point(&l), &l));
    }

    #[test]
    fn a_comb_splits_at_every_reflex_vertex() {
        // Three teeth: four reflex vertices.
        let comb = poly(&[
            [0.0, 0.0],
            [50.0, 0.0],
            [50.0, 20.0],
            [40.0, 20.0],
            [40.0, 5.0],
            [30.0, 5.0],
            [30.0, 20.0],
            [20.0, 20.0],
            [20.0, 5.0],
            [10.0, 5.0],
            [10.0, 20.0],
            [0.0, 20.0],
        ]);
        let pieces = convex_pieces(&comb);
        assert!(pieces.iter().all(|p| reflex(p).is_none()));
        let total: f64 = pieces.iter().map(|p| area2(p)).sum();
        assert!((total - area2(&comb)).abs() < 1e-6);
        assert!(inside(interior_point(&comb), &comb));
    }

    #[test]
    fn a_bow_tie_crosses_itself() {
        assert!(crosses_itself(&poly(&[[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]])));
        assert!(!crosses_itself(&poly(&[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])));
    }
}
