//! The relaxation behind the live lattice and the aerial bound is sound: a set it calls dead has
//! no completion, and its aerial figures never exceed the true ones; plans over the live sets
//! are those over every set.

use cartonfold::is_aerial_in;
use cartonfold::PlanOptions;
use cartonfold::{plan, preset, Carton, CreaseId, PresetParams};
use cartonfold::{relax, Relaxation};
use cartonfold::{CheckOptions, Checker};

use crate::gen::{random_carton, Rng};

fn preset_carton(name: &str) -> Carton {
    Carton::from_spec(preset(name, &PresetParams::default()).unwrap()).unwrap()
}

/// A set's valid folds: the set each leads to, the crease, whether it is aerial.
type Folds = Vec<(usize, CreaseId, bool)>;

/// Every reachable folded set of `carton` (breadth first) and its valid folds.
fn lattice(carton: &Carton) -> (Vec<u64>, Vec<Folds>) {
    let mut checker = Checker::new(carton, CheckOptions::default()).unwrap();
    let active: Vec<CreaseId> = carton.folded_creases().collect();
    let (mut states, mut edges) = (vec![0u64], Vec::new());
    let mut index = std::collections::HashMap::from([(0u64, 0usize)]);
    let mut next = 0;
    while next < states.len() {
        let mask = states[next];
        let view = checker.view(mask);
        let mut out = Vec::new();
        for &c in &active {
            if mask & c.bit() == 0 && checker.check_fold_in(&view, c).is_ok() {
                let child = mask | c.bit();
                let j = *index.entry(child).or_insert_with(|| {
                    states.push(child);
                    states.len() - 1
                });
                out.push((j, c, is_aerial_in(carton, view.frames(), c)));
            }
        }
        edges.push(out);
        next += 1;
    }
    (states, edges)
}

/// Per reachable set: the fewest aerial folds of every completion within each crease mask of
/// `parts` (over all completions of the whole carton), `None` where it has none.
fn true_to_go(carton: &Carton, parts: &[u64]) -> (Vec<u64>, Vec<Option<Vec<u32>>>) {
    let (states, edges) = lattice(carton);
    let full = carton.full_mask();
    let mut best: Vec<Option<Vec<u32>>> = vec![None; states.len()];
    for i in (0..states.len()).rev() {
        if states[i] == full {
            best[i] = Some(vec![0; parts.len()]);
            continue;
        }
        for &(j, c, aerial) in &edges[i] {
            let Some(b) = &best[j] else { continue };
            let here: Vec<u32> =
                parts.iter().zip(b).map(|(&m, &v)| v + u32::from(aerial && m & c.bit() != 0)).collect();
            best[i] = Some(match &best[i] {
                None => here,
                Some(m) => m.iter().zip(&here).map(|(a, b)| *a.min(b)).collect(),
            });
        }
    }
    (states, best)
}

/// The crease masks whose true figures the relaxation bounds: each single subtree; each pair,
/// its first subtree and its second.
fn parts(r: &Relaxation) -> Vec<u64> {
    let mut out: Vec<u64> = r.singles.iter().map(|t| t.creases).collect();
    for (a, b, t) in &r.pairs {
        out.extend([t.creases, r.singles[*a].creases, r.singles[*b].creases]);
    }
    out
}

#[test]
fn a_set_the_relaxation_calls_dead_has_no_completion_and_its_figures_are_lower_bounds() {
    let mut rng = Rng::new(0x5ab7_4ee5_0000_0001);
    let mut cartons: Vec<Carton> =
        ["paper-tray", "tray", "lidded-tray", "fefco-0201", "telescope-tray", "square-box"]
            .iter()
            .map(|n| preset_carton(n))
            .collect();
    cartons.extend((0..40).map(|_| Carton::from_spec(random_carton(&mut rng, 9)).unwrap()));
    let (mut dead, mut caught, mut pairs) = (0, 0, 0);
    for carton in &cartons {
        let mut checker = Checker::new(carton, CheckOptions::default()).unwrap();
        let r = relax(carton, &mut checker, carton.full_mask());
        pairs += r.pairs.len();
        let parts = parts(&r);
        let (states, truth) = true_to_go(carton, &parts);
        for (&mask, truth) in states.iter().zip(&truth) {
            let relaxed: Vec<_> =
                r.singles.iter().chain(r.pairs.iter().map(|p| &p.2)).map(|t| t.to_go(mask)).collect();
            let alive = relaxed.iter().all(Option::is_some);
            let Some(truth) = truth else {
                dead += 1;
                caught += usize::from(!alive);
                continue;
            };
            assert!(alive, "{}: {mask:#x} can be completed", carton.name());
            let mut figures = Vec::new();
            for v in r.singles.iter().map(|t| t.to_go(mask).unwrap()) {
                figures.push(v[0]);
            }
            for v in r.pairs.iter().map(|p| p.2.to_go(mask).unwrap()) {
                figures.extend(v);
            }
            for (k, (f, t)) in figures.iter().zip(truth).enumerate() {
                assert!(
                    f <= t,
                    "{}: {mask:#x}, part {k:#x}: {f} aerial folds alone, {t} in the carton",
                    carton.name()
                );
            }
        }
    }
    // The comparison means something only where sets are dead and pairs are planned.
    assert!(pairs > 40 && dead > 10_000, "{pairs} pairs, {dead} dead sets");
    // On these cartons the pairs find most dead sets (the square box: every one).
    assert!(caught * 10 > dead * 9, "{caught} of {dead} dead sets caught");
}

#[test]
fn a_carton_counted_over_its_live_sets_gets_the_plan_of_every_set() {
    let mut rng = Rng::new(0x5ab7_4ee5_0000_0002);
    let mut cartons = vec![preset_carton("square-box"), preset_carton("pentagon-box")];
    cartons.extend((0..30).map(|_| Carton::from_spec(random_carton(&mut rng, 10)).unwrap()));
    let mut live_plans = 0;
    for carton in &cartons {
        let n = carton.folded_creases().count();
        if n < 2 {
            continue;
        }
        let every =
            PlanOptions { top: 20, max_states: 1 << n, budget: u64::MAX >> 11, ..PlanOptions::default() };
        // Fewer states than 2^n: the lattice is explored through its live sets.
        let live = PlanOptions { max_states: (1 << n) - 1, ..every.clone() };
        let a = plan(carton, &every).unwrap();
        let b = match plan(carton, &live) {
            Ok(b) => b,
            // Neither the live sets nor the best-first search's fit in maxStates.
            Err(e) => {
                assert_eq!(e.path, "options.maxStates", "{}: {e}", carton.name());
                continue;
            }
        };
        assert_eq!(a.blocked_sets, None, "{}", carton.name());
        assert_eq!(a.sequences, b.sequences, "{}", carton.name());
        if b.count_unknown.is_some() {
            // Live sets outnumber maxStates too: the best-first search.
            assert_eq!(b.blocked_sets, Some("visited"));
            continue;
        }
        assert_eq!(a.count, b.count, "{}", carton.name());
        assert!(b.blocked_sets == Some("live") || b.count.as_deref() == Some("0"), "{}", carton.name());
        assert!(b.stats.states_expanded <= a.stats.states_expanded);
        // A fold blocked in a live set is blocked there in the whole lattice too.
        for f in &b.blocked {
            let g = a.blocked.iter().find(|g| g.crease == f.crease).unwrap();
            assert!(f.states <= g.states, "{}: {}", carton.name(), f.crease);
        }
        live_plans += 1;
    }
    assert!(live_plans > 20, "{live_plans}");
}
