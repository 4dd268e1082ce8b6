//! Which creases a fold check actually depends on, and the verdict caches keyed on them.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use crate::bodies::{Body, FoldCollision};
use crate::geometry::Aabb;
use crate::model::{Carton, CreaseId, PanelId};

/// Where along a fold's sweep a contact happens: the turn (a sweep through 0° has two), then
/// the angle turned in it (radians). Earlier contacts compare smaller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Contact {
    pub turn: u8,
    pub phi: f64,
}

impl Contact {
    /// Whether `self` comes strictly before `other` along the sweep.
    pub fn before(self, other: Contact) -> bool {
        self.turn < other.turn || (self.turn == other.turn && self.phi < other.phi)
    }
}

/// A hasher for the caches' small integer keys: a multiply-rotate per word (the std hasher's
/// SipHash guards against adversarial keys, which folded-set masks are not, at several times
/// the cost). Deterministic, so lookups do not depend on a random seed either.
#[derive(Clone, Copy, Debug, Default)]
pub struct WordHasher(u64);

impl Hasher for WordHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }
    fn write_u8(&mut self, n: u8) {
        self.write_u64(u64::from(n));
    }
    fn write_u16(&mut self, n: u16) {
        self.write_u64(u64::from(n));
    }
    fn write_u32(&mut self, n: u32) {
        self.write_u64(u64::from(n));
    }
    fn write_u64(&mut self, n: u64) {
        self.0 = (self.0.rotate_left(5) ^ n).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_u128(&mut self, n: u128) {
        self.write_u64(n as u64);
        self.write_u64((n >> 64) as u64);
    }
    fn write_usize(&mut self, n: usize) {
        self.write_u64(n as u64);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

/// A `HashMap` with [`WordHasher`].
pub type WordMap<K, V> = HashMap<K, V, BuildHasherDefault<WordHasher>>;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct FoldKey {
    crease: CreaseId,
    bits: u64,
    candidates: u128,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct PairKey {
    crease: CreaseId,
    moving: PanelId,
    other: Body,
    bits: u64,
}

/// What the caches saved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CacheStats {
    /// Fold checks answered from the fold cache.
    pub fold_hits: u64,
    /// Pair verdicts answered from the pair cache.
    pub pair_hits: u64,
}

/// The creases that place each panel, and the two caches.
#[derive(Debug)]
pub struct Relevance {
    /// Per panel: the creases on its path from the base.
    placing: Vec<u64>,
    /// Per crease: the creases that place its moving panels (its ancestors, itself, its subtree).
    moving: Vec<u64>,
    folds: WordMap<FoldKey, Result<(), FoldCollision>>,
    pairs: WordMap<PairKey, Option<Contact>>,
    /// Per (crease, folded set restricted to `moving`): the cylinders its moving solids sweep.
    cylinders: WordMap<(CreaseId, u64), Vec<Aabb>>,
    /// Hits and lookups so far.
    pub stats: CacheStats,
}

/// Per panel of `carton`: the creases on its path from the base (the creases that place it).
#[must_use]
pub fn placing(carton: &Carton) -> Vec<u64> {
    let mut placing = vec![0u64; carton.panels.len()];
    for &p in &carton.order {
        if let Some(c) = carton.panels[p.index()].parent_crease {
            let parent = carton.creases[c.index()].parent;
            placing[p.index()] = placing[parent.index()] | c.bit();
        }
    }
    placing
}

impl Relevance {
    /// Empty caches for `carton`.
    #[must_use]
    pub fn new(carton: &Carton) -> Self {
        let placing = placing(carton);
        let moving = (0..carton.creases.len())
            .map(|c| {
                let moved = carton.moved[c];
                (0..carton.panels.len()).filter(|&p| moved & (1u128 << p) != 0).fold(0, |m, p| m | placing[p])
            })
            .collect();
        Self {
            placing,
            moving,
            folds: WordMap::default(),
            pairs: WordMap::default(),
            cylinders: WordMap::default(),
            stats: CacheStats::default(),
        }
    }

    fn fold_key(&self, folded: u64, c: CreaseId, candidates: u128) -> FoldKey {
        let mut bits = self.moving[c.index()];
        let mut rest = candidates;
        while rest != 0 {
            let p = rest.trailing_zeros() as usize;
            bits |= self.placing[p];
            rest &= rest - 1;
        }
        FoldKey { crease: c, bits: folded & bits, candidates }
    }

    fn pair_key(&self, folded: u64, c: CreaseId, moving: PanelId, other: Body) -> PairKey {
        let mut bits = self.placing[moving.index()];
        if let Body::Panel(o) = other {
            bits |= self.placing[o.index()];
        }
        PairKey { crease: c, moving, other, bits: folded & bits }
    }

    /// The cached verdict of folding `c` from `folded` with `candidates` inside the cylinders.
    pub(crate) fn fold(
        &mut self,
        folded: u64,
        c: CreaseId,
        candidates: u128,
    ) -> Option<Result<(), FoldCollision>> {
        let hit = self.folds.get(&self.fold_key(folded, c, candidates)).copied();
        self.stats.fold_hits += u64::from(hit.is_some());
        hit
    }

    /// Records a fold verdict.
    pub(crate) fn keep_fold(
        &mut self,
        folded: u64,
        c: CreaseId,
        candidates: u128,
        v: Result<(), FoldCollision>,
    ) {
        let key = self.fold_key(folded, c, candidates);
        self.folds.insert(key, v);
    }

    /// The cached first contact of `moving` with `other` while `c` folds from `folded`.
    pub(crate) fn pair(
        &mut self,
        folded: u64,
        c: CreaseId,
        moving: PanelId,
        other: Body,
    ) -> Option<Option<Contact>> {
        let hit = self.pairs.get(&self.pair_key(folded, c, moving, other)).copied();
        self.stats.pair_hits += u64::from(hit.is_some());
        hit
    }

    /// Records a pair's first contact.
    pub(crate) fn keep_pair(
        &mut self,
        folded: u64,
        c: CreaseId,
        moving: PanelId,
        other: Body,
        v: Option<Contact>,
    ) {
        let key = self.pair_key(folded, c, moving, other);
        self.pairs.insert(key, v);
    }

    /// The cached cylinders swept by crease `c`'s moving solids from `folded`.
    pub(crate) fn cylinders(&self, folded: u64, c: CreaseId) -> Option<&[Aabb]> {
        self.cylinders.get(&(c, folded & self.moving[c.index()])).map(Vec::as_slice)
    }

    /// Records the cylinders of crease `c` from `folded`.
    pub(crate) fn keep_cylinders(&mut self, folded: u64, c: CreaseId, cylinders: Vec<Aabb>) {
        self.cylinders.insert((c, folded & self.moving[c.index()]), cylinders);
    }
}
