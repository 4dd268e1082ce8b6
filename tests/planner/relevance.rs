//! The relevance caches are exact: a cached verdict equals a direct check, and plans are the
//! same with the caches on and off.

use cartonfold::PlanOptions;
use cartonfold::Relevance;
use cartonfold::{plan, preset, Carton, CreaseId, PresetParams, SearchMode};
use cartonfold::{CheckMode, CheckOptions, Checker};

use crate::gen::{random_carton, Rng};

fn presets() -> Vec<Carton> {
    ["paper-tray", "tray", "lidded-tray", "fefco-0201", "fefco-0427", "telescope-tray"]
        .iter()
        .map(|n| Carton::from_spec(preset(n, &PresetParams::default()).unwrap()).unwrap())
        .collect()
}

/// Checks `states` random folded sets of `carton` with and without the caches, every unfolded
/// crease from each; returns the fold and pair cache hits.
fn compare(carton: &Carton, check: CheckOptions, rng: &mut Rng, states: usize) -> (u64, u64) {
    let mut cached = Checker::new(carton, check).unwrap();
    cached.cache = Some(Relevance::new(carton));
    let mut direct = Checker::new(carton, check).unwrap();
    let active: Vec<CreaseId> = carton.folded_creases().collect();
    for _ in 0..states {
        // Sets of every size, not only reachable ones: the keys must hold in any state.
        let p = rng.range(0.0, 1.0);
        let mask = active.iter().filter(|_| rng.chance(p)).fold(0, |m, c| m | c.bit());
        for &c in &active {
            if mask & c.bit() != 0 {
                continue;
            }
            let (a, b) = (cached.check_fold(mask, c), direct.check_fold(mask, c));
            assert_eq!(a, b, "{}: folding {} from {mask:#x}", carton.name(), carton.creases()[c.index()].id);
        }
    }
    let stats = cached.cache.as_ref().unwrap().stats;
    (stats.fold_hits, stats.pair_hits)
}

#[test]
fn a_cached_verdict_equals_a_direct_check() {
    let mut rng = Rng::new(0x0e1e_7a4c_e000_0001);
    let continuous = CheckOptions::default();
    let sampled = CheckOptions { mode: CheckMode::Sampled { step_deg: 2.0 }, ..continuous };
    let mut hits = (0, 0);
    for carton in presets() {
        let (f, p) = compare(&carton, continuous, &mut rng, 160);
        hits = (hits.0 + f, hits.1 + p);
        compare(&carton, sampled, &mut rng, 20);
    }
    for _ in 0..40 {
        let carton = Carton::from_spec(random_carton(&mut rng, 10)).unwrap();
        let (f, p) = compare(&carton, continuous, &mut rng, 40);
        hits = (hits.0 + f, hits.1 + p);
    }
    // The comparison means something only when the caches answer.
    assert!(hits.0 > 1000 && hits.1 > 10_000, "fold hits {}, pair hits {}", hits.0, hits.1);
}

/// A checker keeps each panel's pose by the states of its path creases; a view built from kept
/// poses (and in a recycled view's buffers) equals one posed afresh, bit for bit. Sixty sets
/// per carton: a panel has at most 2^depth poses, so most of the warm checker's are kept ones.
#[test]
fn a_view_from_kept_poses_equals_one_posed_afresh() {
    let mut rng = Rng::new(0x0e1e_7a4c_e000_0002);
    let mut cartons = presets();
    cartons.extend((0..20).map(|_| Carton::from_spec(random_carton(&mut rng, 12)).unwrap()));
    for carton in &cartons {
        let check = CheckOptions::default();
        let mut warm = Checker::new(carton, check).unwrap();
        let active: Vec<CreaseId> = carton.folded_creases().collect();
        for _ in 0..60 {
            let p = rng.range(0.0, 1.0);
            let mask = active.iter().filter(|_| rng.chance(p)).fold(0, |m, c| m | c.bit());
            let fresh = Checker::new(carton, check).unwrap().view(mask);
            let view = warm.view(mask);
            assert_eq!(view.frames(), fresh.frames(), "{}: {mask:#x}", carton.name());
            assert_eq!(view.frames(), &cartonfold::poses(carton, &carton.angles(mask))[..]);
            for k in 0..carton.panels().len() {
                assert_eq!(
                    view.panel_box(k),
                    fresh.panel_box(k),
                    "{}: panel {k} at {mask:#x}",
                    carton.name()
                );
            }
            warm.recycle(view);
        }
    }
}

#[test]
fn plans_are_the_same_with_relevance_on_and_off() {
    let mut rng = Rng::new(0x0e1e_7a4c_e000_0002);
    let mut cartons: Vec<Carton> = presets().into_iter().filter(|c| c.creases().len() <= 12).collect();
    cartons.extend((0..30).map(|_| Carton::from_spec(random_carton(&mut rng, 8)).unwrap()));
    for carton in &cartons {
        for mode in [SearchMode::Memo, SearchMode::Tree] {
            if mode == SearchMode::Tree && carton.creases().len() > 8 {
                continue;
            }
            let on = PlanOptions { top: 200, mode, budget: u64::MAX >> 11, ..PlanOptions::default() };
            let off = PlanOptions { relevance: false, ..on.clone() };
            let (a, b) = (plan(carton, &on).unwrap(), plan(carton, &off).unwrap());
            assert_eq!(a.count, b.count, "{}", carton.name());
            assert_eq!(a.sequences, b.sequences, "{}", carton.name());
            assert_eq!(a.blocked, b.blocked, "{}", carton.name());
            assert_eq!(a.stats.transitions_checked, b.stats.transitions_checked);
            assert!(a.stats.collision_queries <= b.stats.collision_queries);
        }
    }
}

#[test]
fn the_bounded_best_first_search_lists_the_exact_top_k() {
    use cartonfold::Criterion::{AerialFolds, MaxDim, Volume};
    let mut rng = Rng::new(0x0e1e_7a4c_e000_0003);
    let mut cartons: Vec<Carton> = presets().into_iter().filter(|c| c.creases().len() <= 12).collect();
    cartons.extend((0..40).map(|_| Carton::from_spec(random_carton(&mut rng, 9)).unwrap()));
    let (mut counted_sets, mut open_sets) = (0, 0);
    for carton in &cartons {
        for rank in
            [vec![AerialFolds, MaxDim], vec![Volume], vec![MaxDim, AerialFolds], vec![AerialFolds, Volume]]
        {
            let counted = PlanOptions { rank, top: 25, budget: u64::MAX >> 11, ..PlanOptions::default() };
            let open = PlanOptions { count: false, ..counted.clone() };
            let (a, b) = (plan(carton, &counted).unwrap(), plan(carton, &open).unwrap());
            assert_eq!(a.sequences, b.sequences, "{} by {:?}", carton.name(), counted.rank);
            if !a.final_overlaps.is_empty() {
                // Overlapping when folded: no sequence exists, and the plan says so without a search.
                assert_eq!((b.count.as_deref(), a.count.as_deref()), (Some("0"), Some("0")));
                continue;
            }
            assert_eq!((b.count, b.cancelled), (None, false));
            assert!(b.count_unknown.is_some());
            (counted_sets, open_sets) =
                (counted_sets + a.stats.states_expanded, open_sets + b.stats.states_expanded);
        }
    }
    // The bound prunes: the searches expand fewer folded sets than the lattices hold.
    assert!(open_sets * 2 < counted_sets, "{open_sets} of {counted_sets}");
}

#[test]
fn a_carton_with_more_possible_sets_than_max_states_is_counted_over_its_live_sets() {
    let carton = Carton::from_spec(preset("lidded-tray", &PresetParams::default()).unwrap()).unwrap();
    let full = plan(&carton, &PlanOptions { top: 3, ..PlanOptions::default() }).unwrap();
    // 2^12 = 4,096 possible folded sets, more than 4,000: only those that can still be completed
    // are visited (1,702 of the 4,096 reachable), and counted exactly.
    let small = plan(&carton, &PlanOptions { top: 3, max_states: 4000, ..PlanOptions::default() }).unwrap();
    assert_eq!(small.sequences, full.sequences);
    assert_eq!(small.count, full.count);
    assert_eq!((small.blocked_sets, full.blocked_sets), (Some("live"), None));
    assert!(small.stats.states_expanded * 2 < full.stats.states_expanded, "{:?}", small.stats);
    assert!(full.count_unknown.is_none() && small.count_unknown.is_none());
}
