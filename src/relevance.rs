//! Relevance: which creases a fold check actually depends on, and the caches keyed on them.
//!
//! The memo search checks every distinct (folded set, crease) transition once, but most of
//! those checks repeat an earlier one: a fold's sweep only meets the panels near it, and where a
//! far panel stands cannot change the verdict. Two caches turn the repeats into lookups:
//!
//! - **Pairs.** The first contact of one moving panel with one other body over the fold's whole
//!   sweep depends only on the poses of the two bodies and of the fold's axis: on the states of
//!   the creases on the two bodies' paths from the base (the fold's axis lies on the moving
//!   panel's path). A pair verdict is cached on exactly those bits of the folded set.
//! - **Folds.** A fold's verdict is the first of its pairs' contacts. Pairs whose static panel is
//!   outside every moving solid's swept cylinder (the broad phase) cannot touch, so the verdict
//!   depends on the moving panels' poses, on the poses of the panels inside a cylinder, and on
//!   *which* panels those are. The fold key is the crease, the folded set restricted to the
//!   creases that place the moving panels and the panels inside a cylinder, and the set of those
//!   panels itself. Two states with the same key pose every body that can be touched the same
//!   way and leave every other body outside the cylinders: the sweep is the same computation.
//!
//! Both keys are exact, not bounds: a cached verdict is bit for bit the verdict a direct check
//! would compute (the tests compare them on sampled states of every preset and random cartons).
//! With the caches off (`relevance: false`) every fold is swept; the plan is the same.

use std::collections::HashMap;

use crate::collision::{Body, FoldCollision};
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
    /// Pair verdicts needed after the broad phase (cached or swept).
    pub pair_verdicts: u64,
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
    folds: HashMap<FoldKey, Result<(), FoldCollision>>,
    pairs: HashMap<PairKey, Option<Contact>>,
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
        Self { placing, moving, folds: HashMap::new(), pairs: HashMap::new(), stats: CacheStats::default() }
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
        self.stats.pair_verdicts += 1;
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

    /// Entries held (folds, pairs).
    #[must_use]
    pub fn len(&self) -> (usize, usize) {
        (self.folds.len(), self.pairs.len())
    }
}
