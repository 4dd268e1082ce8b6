//! Independent groups of creases: parts of a carton that can never touch each other, whatever the
//! state of either.

use glam::{DVec2, DVec3};

use crate::model::{Carton, PanelId};

/// An axis-aligned box.
#[derive(Clone, Copy, Debug)]
struct Region {
    min: DVec3,
    max: DVec3,
}

impl Region {
    fn empty() -> Self {
        Region { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) }
    }

    fn add(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    fn union(&mut self, o: &Region) {
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
    }

    fn corners(&self) -> [DVec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            DVec3::new(a.x, a.y, a.z),
            DVec3::new(b.x, a.y, a.z),
            DVec3::new(a.x, b.y, a.z),
            DVec3::new(b.x, b.y, a.z),
            DVec3::new(a.x, a.y, b.z),
            DVec3::new(b.x, a.y, b.z),
            DVec3::new(a.x, b.y, b.z),
            DVec3::new(b.x, b.y, b.z),
        ]
    }

    /// Whether the boxes are closer than `gap` in every axis.
    fn meets(&self, o: &Region, gap: f64) -> bool {
        (self.min - gap).cmple(o.max).all() && (o.min - gap).cmple(self.max).all()
    }
}

/// The box of the cylinder that `r` sweeps turning about the line through `a`, `b` (flat
/// layout, z = 0): its extent along the line and its farthest corner's distance from it.
fn swept(r: &Region, a: DVec2, b: DVec2) -> Region {
    let origin = a.extend(0.0);
    let d = (b - a).normalize_or_zero().extend(0.0);
    let (mut lo, mut hi, mut radius) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for c in r.corners() {
        let v = c - origin;
        let s = v.dot(d);
        lo = lo.min(s);
        hi = hi.max(s);
        radius = radius.max((v - d * s).length());
    }
    // A circle of radius r about d spans r·√(1 − d_i²) along axis i.
    let spread = (DVec3::ONE - d * d).max(DVec3::ZERO);
    let spread = DVec3::new(spread.x.sqrt(), spread.y.sqrt(), spread.z.sqrt()) * radius;
    let (e0, e1) = (origin + d * lo, origin + d * hi);
    Region { min: e0.min(e1) - spread, max: e0.max(e1) + spread }
}

/// The region of `panel` and everything hanging from it, in its body frame (the flat layout).
fn region(carton: &Carton, panel: PanelId, children: &[Vec<usize>]) -> Region {
    let t = carton.thickness;
    let mut r = Region::empty();
    for v in &carton.panels[panel.index()].outline {
        r.add(v.extend(-t));
        r.add(v.extend(t));
    }
    for &c in &children[panel.index()] {
        let crease = &carton.creases[c];
        let child = region(carton, crease.child, children);
        // A crease that never moves from flat holds its child where the layout has it.
        if crease.is_folded() || crease.initial != 0.0 {
            r.union(&swept(&child, crease.start, crease.end));
        } else {
            r.union(&child);
        }
    }
    r
}

/// The carton's folded creases (`active`, a mask) split into independent groups, each a mask in
/// the order of the base's creases; one group when nothing splits (see `meetings`).
#[must_use]
pub fn groups(carton: &Carton, active: u64) -> Vec<u64> {
    let (roots, meets) = meetings(carton);
    let masks: Vec<u64> = roots.iter().map(|&c| subtree_creases(carton, c)).collect();
    // Union-find over the subtrees whose regions meet.
    let mut parent: Vec<usize> = (0..roots.len()).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for (i, j) in meets {
        let (a, b) = (find(&mut parent, i), find(&mut parent, j));
        parent[a.max(b)] = a.min(b);
    }
    let mut out: Vec<u64> = Vec::new();
    let mut slot = vec![usize::MAX; roots.len()];
    for (i, mask) in masks.iter().enumerate() {
        let r = find(&mut parent, i);
        let m = mask & active;
        if slot[r] == usize::MAX {
            slot[r] = out.len();
            out.push(0);
        }
        out[slot[r]] |= m;
    }
    out.retain(|&m| m != 0);
    if out.is_empty() {
        out.push(active);
    }
    out
}

/// The base's creases (crease indices, in crease order) and the pairs of them (positions in
/// that list, the first before the second) whose subtrees' regions meet: the subtrees that can
/// touch each other. Regions that touch (within a nanometre) meet: contact is a collision for
/// the check.
#[must_use]
pub fn meetings(carton: &Carton) -> (Vec<usize>, Vec<(usize, usize)>) {
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); carton.panels.len()];
    for (c, crease) in carton.creases.iter().enumerate() {
        children[crease.parent.index()].push(c);
    }
    let roots = children[carton.base.index()].clone();
    let regions: Vec<Region> = roots
        .iter()
        .map(|&c| {
            let crease = &carton.creases[c];
            swept(&region(carton, crease.child, &children), crease.start, crease.end)
        })
        .collect();
    let mut meets = Vec::new();
    for i in 0..roots.len() {
        for j in i + 1..roots.len() {
            if regions[i].meets(&regions[j], 1e-9) {
                meets.push((i, j));
            }
        }
    }
    (roots, meets)
}

/// The creases in the subtree below crease `c` (a mask): `c` and every crease whose child it
/// moves.
#[must_use]
pub fn subtree_creases(carton: &Carton, c: usize) -> u64 {
    let moved = carton.moved[c];
    (0..carton.creases.len())
        .filter(|&k| moved & (1u128 << carton.creases[k].child.index()) != 0)
        .fold(0, |m, k| m | 1 << k)
}
