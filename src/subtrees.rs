//! The relaxation: each subtree of a base crease, and each pair that can meet, planned alone.

use crate::collision::Checker;
use crate::cost::is_aerial_in;
use crate::model::{Carton, CreaseId};
use crate::relevance::WordMap;

/// The most folded creases a subtree, or two meeting subtrees together, may hold to be planned
/// alone.
pub const MAX_SUBTREE_CREASES: u32 = 12;

/// One base crease's subtree, or two whose regions meet ([`crate::groups::meetings`]),
/// planned alone.
#[derive(Debug)]
pub struct Subtree {
    /// The base creases it hangs from: one, or two.
    pub roots: Vec<CreaseId>,
    /// Its folded creases.
    pub creases: u64,
    /// The fewest aerial folds completing each of its reachable sets, by the set's place
    /// ([`Subtree::place`]): `[state, all, first, second]`, the state one of [`UNREACHED`],
    /// [`REACHED`] and [`DEAD`] (a lookup per explored set and per bound, so a table, not a map).
    table: Vec<[u8; 4]>,
    /// How many of its sets its own search reached.
    reached: usize,
    /// `creases` as runs of consecutive bits, for [`Subtree::place`]: each run's first bit, its
    /// bits shifted down to bit 0, and where in the place they go. A subtree's creases are
    /// usually one or two runs (a flap's creases are listed together), so a place takes a step
    /// per run, not per crease.
    runs: Vec<(u32, u64, u32)>,
}

/// A set the subtree's own search never reached.
const UNREACHED: u8 = 0;
/// A reached set that some sequence of the subtree completes.
const REACHED: u8 = 1;
/// A reached set that no sequence of the subtree completes.
const DEAD: u8 = 2;

/// The fewest aerial folds completing a set, over every completion: in all of the subtree (or
/// pair), in its first subtree alone and in its second alone (for a single subtree, all three
/// equal); `None` when no sequence completes it.
pub type ToGo = Option<[u32; 3]>;

impl Subtree {
    /// The fewest aerial folds that complete this subtree's part of `mask`, alone ([`ToGo`]).
    /// A set the subtree's own search never reached (none a valid sequence of the whole carton
    /// reaches) bounds nothing: zeros.
    #[must_use]
    pub fn to_go(&self, mask: u64) -> ToGo {
        match self.table[self.place(mask)] {
            [DEAD, ..] => None,
            [_, all, first, second] => Some([all, first, second].map(u32::from)),
        }
    }

    /// How many of its folded sets the subtree's own search reached.
    #[must_use]
    pub fn sets(&self) -> usize {
        self.reached
    }

    /// The subtree's creases folded in `mask`, packed into the low bits in crease order.
    fn place(&self, mask: u64) -> usize {
        let packed = self.runs.iter().fold(0, |out, &(first, bits, at)| out | (mask >> first & bits) << at);
        // At most MAX_SUBTREE_CREASES bits.
        packed as usize
    }

    /// `creases` as runs of consecutive bits (see [`Subtree::runs`]).
    fn runs(creases: u64) -> Vec<(u32, u64, u32)> {
        let (mut runs, mut rest, mut at) = (Vec::new(), creases, 0);
        while rest != 0 {
            let first = rest.trailing_zeros();
            let len = (!(rest >> first)).trailing_zeros();
            let bits = u64::MAX >> (64 - len);
            runs.push((first, bits, at));
            rest &= !(bits << first);
            at += len;
        }
        runs
    }

    /// The subtree of `creases` whose reachable sets complete as `to_go` says.
    fn new(roots: Vec<CreaseId>, creases: u64, to_go: Vec<(u64, ToGo)>) -> Subtree {
        let n = creases.count_ones();
        let mut out = Subtree {
            roots,
            creases,
            table: vec![[UNREACHED, 0, 0, 0]; 1 << n],
            reached: to_go.len(),
            runs: Self::runs(creases),
        };
        for (mask, v) in to_go {
            // At most MAX_SUBTREE_CREASES folds to go: each figure fits a byte.
            let entry = match v {
                None => [DEAD, 0, 0, 0],
                Some(v) => {
                    let [a, b, c] = v.map(|x| u8::try_from(x).unwrap_or(u8::MAX));
                    [REACHED, a, b, c]
                }
            };
            let at = out.place(mask);
            out.table[at] = entry;
        }
        out
    }
}

/// The relaxation: subtrees alone, and pairs of meeting subtrees alone.
#[derive(Debug, Default)]
pub struct Relaxation {
    /// Single subtrees.
    pub singles: Vec<Subtree>,
    /// Pairs of meeting subtrees, by their places in `singles`.
    pub pairs: Vec<(usize, usize, Subtree)>,
}

impl Relaxation {
    /// Folded sets planned, over every subtree and pair.
    #[must_use]
    pub fn sets(&self) -> u64 {
        let pairs = self.pairs.iter().map(|(_, _, t)| t.sets() as u64).sum::<u64>();
        self.singles.iter().map(|t| t.sets() as u64).sum::<u64>() + pairs
    }
}

/// The subtrees of `carton`'s base creases among `active` that hold at most
/// `MAX_SUBTREE_CREASES` folded creases, each planned alone, and the pairs of them whose
/// regions meet and that hold at most as many together, on `checker` (the plan's: its work and
/// its caches, whose keys name the panels a verdict saw, so verdicts with panels removed are
/// shared soundly). When its meter halts, the subtrees planned so far are kept.
pub fn relax(carton: &Carton, checker: &mut Checker<'_>, active: u64) -> Relaxation {
    let mut out = Relaxation::default();
    let (roots, meets) = crate::groups::meetings(carton);
    let subtree = |c: usize| (carton.moved[c], crate::groups::subtree_creases(carton, c) & active);
    let mut place = vec![usize::MAX; roots.len()];
    for (i, &c) in roots.iter().enumerate() {
        let (panels, creases) = subtree(c);
        if creases == 0 || creases.count_ones() > MAX_SUBTREE_CREASES {
            continue;
        }
        let Some(to_go) = alone(carton, checker, panels, (creases, creases)) else { return out };
        place[i] = out.singles.len();
        out.singles.push(Subtree::new(vec![CreaseId(c as u8)], creases, to_go));
    }
    for (i, j) in meets {
        let (a, b) = (place[i], place[j]);
        if a == usize::MAX || b == usize::MAX {
            continue;
        }
        let (pa, ca) = subtree(roots[i]);
        let (pb, cb) = subtree(roots[j]);
        if (ca | cb).count_ones() > MAX_SUBTREE_CREASES {
            continue;
        }
        let Some(to_go) = alone(carton, checker, pa | pb, (ca | cb, ca)) else { return out };
        let roots = vec![CreaseId(roots[i] as u8), CreaseId(roots[j] as u8)];
        out.pairs.push((a, b, Subtree::new(roots, ca | cb, to_go)));
    }
    out
}

/// [`fewest_aerial`] of `creases` (and of its first subtree `side`) with every panel but
/// `panels` and the base removed; `None` when the checker's meter halts.
fn alone(
    carton: &Carton,
    checker: &mut Checker<'_>,
    panels: u128,
    (creases, side): (u64, u64),
) -> Option<Vec<(u64, ToGo)>> {
    let kept = checker.ignored;
    checker.ignored = !(panels | 1u128 << carton.base.index());
    let to_go = fewest_aerial(carton, checker, creases, side);
    checker.ignored = kept;
    checker.meter.halted().is_none().then_some(to_go)
}

/// Every set of `creases` reachable from flat with the checker's ignored panels absent, and the
/// fewest aerial folds completing each (backward over the sets, largest first): in all of
/// `creases`, and in `side` alone (over every completion, not only the fewest overall).
fn fewest_aerial(carton: &Carton, checker: &mut Checker<'_>, creases: u64, side: u64) -> Vec<(u64, ToGo)> {
    let mut states: Vec<u64> = vec![0];
    let mut index: WordMap<u64, usize> = WordMap::default();
    index.insert(0, 0);
    // Per valid fold: the set it leads to and whether it is aerial.
    let mut edges: Vec<Vec<(usize, CreaseId, bool)>> = Vec::new();
    let mut next = 0;
    while next < states.len() {
        let mask = states[next];
        let view = checker.view(mask);
        let mut out = Vec::new();
        for c in (0..carton.creases.len()).map(|c| CreaseId(c as u8)) {
            if creases & c.bit() == 0 || mask & c.bit() != 0 {
                continue;
            }
            let ok = checker.check_fold_in(&view, c).is_ok();
            if checker.meter.halted().is_some() {
                return Vec::new();
            }
            if ok {
                let child = mask | c.bit();
                let j = *index.entry(child).or_insert_with(|| {
                    states.push(child);
                    states.len() - 1
                });
                out.push((j, c, is_aerial_in(carton, view.frames(), c)));
            }
        }
        checker.recycle(view);
        edges.push(out);
        next += 1;
    }
    let mut best: Vec<ToGo> = vec![None; states.len()];
    for i in (0..states.len()).rev() {
        best[i] = if states[i] == creases {
            Some([0; 3])
        } else {
            let mut m: ToGo = None;
            for &(j, c, aerial) in &edges[i] {
                let Some(b) = best[j] else { continue };
                let a = u32::from(aerial);
                let (x, y) = if side & c.bit() != 0 { (a, 0) } else { (0, a) };
                let here = [b[0] + a, b[1] + x, b[2] + y];
                m = Some(m.map_or(here, |m| [m[0].min(here[0]), m[1].min(here[1]), m[2].min(here[2])]));
            }
            m
        };
    }
    states.into_iter().zip(best).collect()
}

#[cfg(test)]
mod tests {
    use super::Subtree;

    /// The places by runs are the creases' bits of the mask packed one by one, in crease order.
    #[test]
    fn a_place_by_runs_packs_the_creases_bits_in_order() {
        let mut next = crate::testing::xorshift(0x9e37_79b9_7f4a_7c15);
        for round in 0..2000 {
            // Up to MAX_SUBTREE_CREASES creases anywhere in 64 bits, in runs or scattered; the
            // top and bottom bits too.
            let mut creases = match round % 4 {
                0 => next() & next() & next(),
                1 => (next() & 0xfff) << (next() % 52),
                2 => 1 << 63 | 1 | (next() & 0x0f0f << 8),
                _ => next() & next(),
            };
            while creases.count_ones() > super::MAX_SUBTREE_CREASES {
                creases &= creases - 1;
            }
            let subtree = Subtree {
                roots: Vec::new(),
                creases,
                table: Vec::new(),
                reached: 0,
                runs: Subtree::runs(creases),
            };
            let mask = next();
            let (mut rest, mut one_by_one, mut bit) = (creases, 0usize, 1usize);
            while rest != 0 {
                if mask & rest & rest.wrapping_neg() != 0 {
                    one_by_one |= bit;
                }
                (rest, bit) = (rest & (rest - 1), bit << 1);
            }
            assert_eq!(subtree.place(mask), one_by_one, "creases {creases:#x}, mask {mask:#x}");
        }
    }
}
