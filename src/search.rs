//! The sequence search (paper Section 3.2, Eq. 6–9): every valid fold order counted, the best
//! listed.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

use crate::collision::{bit, has, Checker, FoldCollision, View};
use crate::count::Count;
use crate::decimal::Fixed;
use crate::error::{Error, ErrorCode};
use glam::DVec3;

use crate::cost::{is_aerial_at, is_aerial_in, Criterion, FoldFacts, Metrics, Reach, Terms};
use crate::kinematics::Frame;
use crate::model::{Carton, CreaseId, PanelId, MAX_CREASES};
use crate::plan::{
    BlockedFold, CheckUsed, FinalOverlap, Plan, PlanOptions, RankedSequence, SearchMode, Stats, MAX_LISTED,
    MAX_STATES, PLAN_FORMAT,
};
use crate::relevance::{Relevance, WordMap};
use crate::sort::{sort_order, sorted_by};
use crate::subtrees::{relax, Relaxation};
use crate::work::{Halt, Hook, Meter, Progress, UNITS_PER_SECOND};

/// The reach where no fold is asked about.
struct NoRobot;

impl Reach for NoRobot {
    fn executable(&self, _: &mut Checker<'_>, _: u64, _: CreaseId) -> bool {
        true
    }
}

const NO_ROBOT: NoRobot = NoRobot;

/// The bounded best-first search holds at most this many waiting prefixes per folded set that
/// `maxStates` allows (a prefix takes about the memory of a set in the counting search).
pub const PREFIXES_PER_STATE: usize = 1;
/// The open search's bound poses a crease's child both ways for at most this many of its other
/// unfolded creases (2⁴ poses).
pub const AERIAL_BOUND_CREASES: u32 = 4;

/// Plans `carton`, asking `reach` whether a fold can be executed and calling `progress`
/// regularly; when it returns `false` the search stops and the plan comes back with
/// `cancelled: true`.
///
/// # Errors
/// Returns an [`Error`] for unusable options.
pub fn plan<R: Reach>(
    carton: &Carton,
    options: &PlanOptions,
    reach: &R,
    progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<Plan, Error> {
    if options.rank.contains(&Criterion::Executable) && !reach.has_motion() {
        return Err(Error::new(
            ErrorCode::BadOption,
            "rank",
            "executable runs the arm's motion check, which the planner's WebAssembly module leaves \
             out: rank by outOfReach here, or by executable on the command line (cartonfold plan \
             --rank executable,aerial,maxDim)",
        ));
    }
    let checker = checker_for(carton, options, Some(Box::new(progress)))?;
    let mut search = Search::new(carton, options, checker, reach);
    // The folded box first: an overlap there explains a count of 0, and is cheap to find.
    let final_overlaps = search.final_overlaps();
    search.overlapping = !final_overlaps.is_empty();
    let outcome = match search.checker.meter.halted() {
        Some(Halt::OverBudget) => Outcome::OverBudget,
        Some(Halt::Cancelled) => Outcome::Cancelled { listed: Vec::new() },
        None => match options.mode {
            SearchMode::Memo => search.memo(),
            SearchMode::Tree => search.tree(),
        },
    };
    let (count, listed, why) = match outcome {
        Outcome::Done { count, listed } => (Some(count), listed, None),
        Outcome::Open { listed, why } => (None, listed, Some(why)),
        Outcome::Cancelled { listed } => (None, listed, None),
        Outcome::TooManyStates => {
            let what = match options.mode {
                SearchMode::Memo => "folded sets",
                SearchMode::Tree => "tree nodes",
            };
            return Err(Error::new(
                ErrorCode::TooMany,
                "options.maxStates",
                format!("the search needs more than {} {what}; raise maxStates", options.max_states),
            ));
        }
        Outcome::TooManyPrefixes => {
            return Err(Error::new(
                ErrorCode::TooMany,
                "options.maxStates",
                format!(
                    "the best-first search needs more than {} waiting sequence prefixes (maxStates bounds them \
                     too); raise maxStates, or ask for fewer sequences (top)",
                    PREFIXES_PER_STATE * options.max_states
                ),
            ));
        }
        Outcome::OverBudget => return Err(over_budget(options.budget)),
    };
    Ok(search.finish(count, why, listed, final_overlaps))
}

/// The error of a plan that needs more work than its budget.
fn over_budget(budget: u64) -> Error {
    Error::new(
        ErrorCode::TooMany,
        "options.budget",
        format!(
            "the plan needs more than {budget} work units (about {} s of work); raise budget \
             (every {UNITS_PER_SECOND} units is about a second more)",
            Fixed(budget as f64 / UNITS_PER_SECOND as f64, 1)
        ),
    )
}

/// Validates `options` and builds the collision checker.
fn checker_for<'a>(
    carton: &'a Carton,
    options: &PlanOptions,
    hook: Option<Hook<'a>>,
) -> Result<Checker<'a>, Error> {
    let bad = |code, path: &str, message: String| Error::new(code, format!("options.{path}"), message);
    if options.budget == 0 {
        return Err(bad(ErrorCode::OutOfRange, "budget", "0 work units cannot plan anything".to_owned()));
    }
    // Listing and state budgets bound memory: a wasm instance that runs out of it traps.
    if options.max_sequences > MAX_LISTED {
        let message = format!("{} is beyond {MAX_LISTED}", options.max_sequences);
        return Err(bad(ErrorCode::OutOfRange, "maxSequences", message));
    }
    if options.max_states > MAX_STATES {
        return Err(bad(
            ErrorCode::OutOfRange,
            "maxStates",
            format!("{} is beyond {MAX_STATES}", options.max_states),
        ));
    }
    if options.rank.is_empty() {
        return Err(bad(ErrorCode::BadOption, "rank", "at least one criterion is needed".to_owned()));
    }
    let has_robot = carton.cell.as_ref().is_some_and(|c| c.robot.is_some());
    if options.rank.contains(&Criterion::OutOfReach) && !has_robot {
        return Err(bad(
            ErrorCode::BadCell,
            "rank",
            "outOfReach needs a robot: add cell.robot to the carton (or a cell)".to_owned(),
        ));
    }
    if options.rank.contains(&Criterion::Executable) {
        let robot = carton.cell.as_ref().and_then(|c| c.robot.as_ref());
        match robot {
            None => {
                return Err(bad(
                    ErrorCode::BadCell,
                    "rank",
                    "executable needs a robot: add cell.robot to the carton (or a cell)".to_owned(),
                ))
            }
            Some(r) if r.variant.name != crate::cell::VARIANTS[0].name => {
                return Err(bad(
                    ErrorCode::BadCell,
                    "rank",
                    format!(
                        "executable needs the arm model, which only the {} has: rank the {} by \
                         outOfReach",
                        crate::cell::VARIANTS[0].name,
                        r.variant.name
                    ),
                ))
            }
            Some(_) => {}
        }
    }
    let mut checker = Checker::new(carton, options.check).map_err(|e| e.under("options"))?;
    checker.meter = Meter::new(options.budget, hook);
    if options.relevance {
        checker.cache = Some(Relevance::new(carton));
    }
    checker.meter.progress.budget = options.budget;
    Ok(checker)
}

/// What the paper's tree search does on a carton, counted exactly over the folded-set graph
/// (for a benchmark where running it would take too long).
#[derive(Clone, Debug, PartialEq)]
pub struct TreeWork {
    /// Tree nodes the search expands: collision-free prefixes that are not complete sequences.
    pub nodes: Count,
    /// Fold checks it makes: every such prefix times the creases it tries next.
    pub checks: Count,
    /// The fold checks the memo search makes: (folded set, crease), each once.
    pub transitions: Vec<(u64, CreaseId)>,
}

/// Counts the tree search's work and lists the memo search's transitions.
///
/// # Errors
/// Returns a [`Error`] for unusable options or too many folded sets.
pub fn tree_work(carton: &Carton, options: &PlanOptions) -> Result<TreeWork, Error> {
    let checker = checker_for(carton, options, None)?;
    // Counting asks no reach.
    let mut search = Search::new(carton, options, checker, &NO_ROBOT);
    let graph = search.explore(false, false).map_err(|stop| match stop {
        Stop::OverBudget => over_budget(options.budget),
        _ => Error::new(
            ErrorCode::TooMany,
            "options.maxStates",
            format!("the search needs more than {} folded sets", options.max_states),
        ),
    })?;
    let n = search.active.len() as u64;
    let mut paths = vec![Count::zero(); graph.states.len()];
    paths[0] = Count::one();
    let (mut nodes, mut checks) = (Count::zero(), Count::zero());
    let mut transitions = Vec::new();
    for (i, &mask) in graph.states.iter().enumerate() {
        if mask == search.full {
            continue;
        }
        let here = paths[i].clone();
        nodes.add(&here);
        checks.add(&here.times(n - u64::from(mask.count_ones())));
        transitions.extend(search.active.iter().filter(|c| mask & c.bit() == 0).map(|&c| (mask, c)));
        for f in graph.edges(i) {
            paths[f.next as usize].add(&here);
        }
    }
    Ok(TreeWork { nodes, checks, transitions })
}

/// The reachable folded sets (`states`, breadth first), each one's bounding-box cost terms and
/// its valid folds.
struct Graph {
    states: Vec<u64>,
    terms: Vec<Terms>,
    /// Every set's valid folds, set after set: set i's are `folds[starts[i]..starts[i + 1]]`.
    folds: Vec<Fold>,
    starts: Vec<u32>,
}

/// A valid fold out of a folded set.
#[derive(Clone, Copy, Debug)]
struct Fold {
    crease: CreaseId,
    facts: FoldFacts,
    /// The index of the folded set it leads to.
    next: u32,
}

impl Graph {
    /// The valid folds out of set `i`.
    fn edges(&self, i: usize) -> &[Fold] {
        &self.folds[self.starts[i] as usize..self.starts[i + 1] as usize]
    }

    /// The cost terms of fold `f` out of state `i`.
    fn fold_terms(&self, i: usize, f: Fold) -> Terms {
        self.terms[i].with_fold(f.facts)
    }
}

enum Stop {
    Cancelled,
    TooManyStates,
    /// The best-first search's heap outgrew [`PREFIXES_PER_STATE`] × `max_states`.
    TooManyPrefixes,
    OverBudget,
}

impl From<Halt> for Stop {
    fn from(h: Halt) -> Self {
        match h {
            Halt::Cancelled => Stop::Cancelled,
            Halt::OverBudget => Stop::OverBudget,
        }
    }
}

enum Outcome {
    Done {
        count: Count,
        listed: Vec<(Terms, Vec<CreaseId>)>,
    },
    /// The lattice was too large to count: the top K are exact, the count is unknown.
    Open {
        listed: Vec<(Terms, Vec<CreaseId>)>,
        why: String,
    },
    Cancelled {
        listed: Vec<(Terms, Vec<CreaseId>)>,
    },
    TooManyStates,
    TooManyPrefixes,
    OverBudget,
}

impl Outcome {
    fn of(stop: Stop, listed: Vec<(Terms, Vec<CreaseId>)>) -> Self {
        match stop {
            Stop::Cancelled => Outcome::Cancelled { listed },
            Stop::TooManyStates => Outcome::TooManyStates,
            Stop::TooManyPrefixes => Outcome::TooManyPrefixes,
            Stop::OverBudget => Outcome::OverBudget,
        }
    }
}

/// The most path creases a child may have for [`Search::aerial_cases`] to keep its answers.
const AERIAL_KEPT_DEPTH: usize = 6;

/// A cover of the bound's that no folds make (some chosen panel cannot move): more than any real
/// one (at most 64 folds) and, summed over 65 panels, far within a `u64`.
const NEVER: u32 = u32::MAX / 4;

/// A cover from the sum of shares [`Search::share`] keeps: `NEVER` where any share is.
fn cover_of(sum: u64) -> u32 {
    u32::try_from(sum).map_or(NEVER, |s| s.min(NEVER))
}

/// Whether a fold is aerial, over the states in which it can happen.
#[derive(Clone, Copy)]
enum Aerial {
    /// In every one.
    Always,
    /// In every one but where the child's other path creases are all unfolded.
    UnlessFlat,
    /// Otherwise.
    Mixed,
}

/// A folded set the open search has reached.
struct OpenState {
    mask: u64,
    terms: Terms,
    /// The aerial folds out of it, by crease bit.
    aerial: u64,
    /// The lower bound on every completion's cost; `None` when the state has none.
    bound: Option<Terms>,
    /// The valid folds, once expanded: crease, the fold's cost terms, the set it leads to.
    folds: Option<Vec<(CreaseId, Terms, usize)>>,
    /// The prefixes expanded here.
    pops: usize,
}

/// The smallest failing example of one crease, and how many folded sets it fails in.
#[derive(Clone)]
struct Blocked {
    example: u64,
    collision: FoldCollision,
    states: u64,
}

/// The creases of a mask, in crease order.
#[derive(Clone, Copy, Debug)]
struct Creases(u64);

impl Iterator for Creases {
    type Item = CreaseId;
    fn next(&mut self) -> Option<CreaseId> {
        (self.0 != 0).then(|| {
            let c = CreaseId(self.0.trailing_zeros() as u8);
            self.0 &= self.0 - 1;
            c
        })
    }
}

struct Search<'a, R: Reach + ?Sized> {
    carton: &'a Carton,
    options: &'a PlanOptions,
    checker: Checker<'a>,
    /// Asked whether a fold can be executed (the out-of-reach criterion).
    reach: &'a R,
    active: Vec<CreaseId>,
    full: u64,
    /// Position of each crease id in string order, for tie-breaking keys.
    id_rank: Vec<u8>,
    /// Per panel: the creases on its path from the base, as a mask and in order from the base.
    placing: Vec<u64>,
    paths: Vec<Vec<CreaseId>>,
    /// Per panel: the creases hinged on it.
    children: Vec<Vec<CreaseId>>,
    /// Per crease: its blocked fold, once one is found.
    blocked: Vec<Option<Blocked>>,
    /// Per folded set: the creases found blocked from it.
    failed: WordMap<u64, u64>,
    stats: Stats,
    /// Folded sets visited by earlier groups' searches, for one progress gauge over all.
    progress_base: u64,
    /// Bodies overlap in the folded carton: no sequence can end there, the count is 0.
    overlapping: bool,
    limit: usize,
    /// The work of posing a state and measuring its terms: ten units per panel posed, two per
    /// prism corner boxed, one per outline vertex tested for an aerial fold.
    state_units: u64,
    /// The base creases' subtrees planned alone, for the aerial bound (planned when the open
    /// search first needs them; see [`crate::subtrees`]).
    subtrees: Option<Relaxation>,
    /// Which sets the blocked report covers, when not every reachable one (see
    /// [`Plan::blocked_sets`]).
    blocked_sets: Option<&'static str>,
    /// The bound's lists, kept between calls: the panels that may move with their figures,
    /// the covers, each panel's cover below it.
    scratch: (Vec<(i128, usize)>, Vec<u32>, Vec<u64>),
    /// Per panel at most [`AERIAL_KEPT_DEPTH`] creases deep, by the folded states of its path
    /// creases: [`Self::aerial_cases`]'s answer for the crease above it, once known.
    aerial_kept: Vec<[Option<Aerial>; 1 << AERIAL_KEPT_DEPTH]>,
}

/// The folded set's order key: states with fewer folds first, then by mask.
fn example_key(mask: u64) -> (u32, u64) {
    (mask.count_ones(), mask)
}

impl<'a, R: Reach + ?Sized> Search<'a, R> {
    fn new(carton: &'a Carton, options: &'a PlanOptions, checker: Checker<'a>, reach: &'a R) -> Self {
        let active: Vec<CreaseId> = carton.folded_creases().collect();
        let by_id = sort_order(carton.creases.len(), &|a, b| carton.creases[a].id.cmp(&carton.creases[b].id));
        let mut id_rank = vec![0u8; carton.creases.len()];
        for (r, &i) in by_id.iter().enumerate() {
            id_rank[i] = r as u8;
        }
        Self {
            carton,
            options,
            checker,
            reach,
            full: carton.full_mask(),
            active,
            id_rank,
            placing: crate::relevance::placing(carton),
            paths: carton
                .panels
                .iter()
                .map(|p| {
                    let mut path = Vec::new();
                    let mut at = p.parent_crease;
                    while let Some(c) = at {
                        path.push(c);
                        at = carton.panels[carton.creases[c.index()].parent.index()].parent_crease;
                    }
                    path.reverse();
                    path
                })
                .collect(),
            children: (0..carton.panels.len())
                .map(|p| {
                    (0..carton.creases.len())
                        .filter(|&c| carton.creases[c].parent.index() == p)
                        .map(|c| CreaseId(c as u8))
                        .collect()
                })
                .collect(),
            blocked: vec![None; carton.creases.len()],
            failed: WordMap::default(),
            stats: Stats::default(),
            progress_base: 0,
            overlapping: false,
            limit: options.top.min(options.max_sequences),
            state_units: carton.panels.iter().map(|p| 10 + 5 * p.outline.len() as u64).sum(),
            subtrees: None,
            blocked_sets: None,
            scratch: Default::default(),
            aerial_kept: vec![[None; 1 << AERIAL_KEPT_DEPTH]; carton.panels.len()],
        }
    }

    /// Why the work stopped, if it did.
    fn halted(&self) -> Option<Stop> {
        self.checker.meter.halted().map(Stop::from)
    }

    /// CC(S, u) with bookkeeping.
    fn check(&mut self, view: &View, c: CreaseId) -> bool {
        let mask = view.folded();
        self.stats.transitions_checked += 1;
        let verdict = self.checker.check_fold_in(view, c);
        if self.checker.meter.halted().is_some() {
            return false;
        }
        match verdict {
            Ok(()) => true,
            Err(collision) => {
                let entry =
                    self.blocked[c.index()].get_or_insert(Blocked { example: mask, collision, states: 0 });
                // The tree search meets the same folded set once per prefix reaching it.
                let failed = self.failed.entry(mask).or_insert(0);
                if *failed & c.bit() == 0 {
                    *failed |= c.bit();
                    entry.states += 1;
                }
                if example_key(mask) < example_key(entry.example) {
                    entry.example = mask;
                    entry.collision = collision;
                }
                false
            }
        }
    }

    /// The creases that fold without collision from the state `mask`, each checked once, in
    /// crease order.
    fn valid_folds(&mut self, view: &View) -> Result<Creases, Stop> {
        let mask = view.folded();
        let mut valid = 0;
        for k in 0..self.active.len() {
            let c = self.active[k];
            if mask & c.bit() != 0 {
                continue;
            }
            let ok = self.check(view, c);
            if let Some(stop) = self.halted() {
                return Err(stop);
            }
            if ok {
                valid |= c.bit();
            }
        }
        Ok(Creases(valid))
    }

    /// The state `mask` posed, its figures and whether each fold from it is aerial (false for a
    /// crease folded in it or never folding).
    fn terms(&mut self, mask: u64) -> (View, Terms, u64) {
        self.checker.meter.spend(self.state_units);
        let view = self.checker.view(mask);
        let frames = view.frames();
        // Only a fold still to make is read: the folded creases' entries stay false.
        let open = self.full & !mask;
        let aerial =
            Creases(open).filter(|&c| is_aerial_in(self.carton, frames, c)).fold(0, |m, c| m | c.bit());
        // The state's box, from the view's panel boxes (the same corners `bounding_box` takes).
        let (lo, hi) = view.hull(|_| true);
        let terms = Terms::of_box(lo, hi);
        (view, terms, aerial)
    }

    /// The robot's verdicts on folding `c` from `mask` (aerial or not as given): out of reach
    /// (false without a robot), and not executable as a motion (asked only when ranked by).
    fn facts(&mut self, mask: u64, c: CreaseId, aerial: bool) -> FoldFacts {
        let out_of_reach = !self.reach.executable(&mut self.checker, mask, c);
        let unexecutable = self.options.rank.contains(&Criterion::Executable)
            && !self.reach.runs(&mut self.checker, mask, c);
        FoldFacts { aerial, out_of_reach, unexecutable }
    }

    fn key(&self, order: &[CreaseId]) -> Vec<u8> {
        order.iter().map(|c| self.id_rank[c.index()]).collect()
    }

    /// Passes the search's position to the meter's next progress call.
    fn at(&mut self, done: u64, total: u64, found: u64) {
        let (done, total) = (done + self.progress_base, total + self.progress_base);
        let p = &mut self.checker.meter.progress;
        (p.states_done, p.states_total, p.sequences_found) = (done, total, found);
    }

    /// Every folded set reachable from the flat blank, breadth first: a fold adds one crease,
    /// so sets appear in order of size and every fold leads to a later index. With `costs`, each
    /// set's figures and each fold's aerial and reach verdicts too (a search that only counts
    /// needs neither; the reach verdict is the robot's inverse kinematics per fold).
    ///
    /// With `live`, a fold into a set the relaxation ([`crate::subtrees`]) proves dead is left
    /// out: the sets visited are those that may still be completed, and the counts and best
    /// completions over them are the same (a dead set completes in no way).
    fn explore(&mut self, costs: bool, live: bool) -> Result<Graph, Stop> {
        let mut index: WordMap<u64, usize> = WordMap::default();
        let mut states: Vec<u64> = vec![0];
        index.insert(0, 0);
        let flat_live = !live || self.alive(0);
        // One list of folds for all the sets (not one allocation per set).
        let (mut folds, mut starts) = (Vec::new(), vec![0u32]);
        let mut terms = Vec::new();
        let mut next = 0;
        while next < states.len() {
            let mask = states[next];
            let (view, state_terms, aerial) =
                if costs { self.terms(mask) } else { (self.checker.view(mask), Terms::default(), 0) };
            // Every set pushed is live (the flat one checked below), so a fold's set is dead only
            // through a part holding it.
            for c in self.valid_folds(&view)? {
                let child = mask | c.bit();
                if live && !(flat_live && self.alive_with(child, c)) {
                    continue;
                }
                let id = *index.entry(child).or_insert_with(|| {
                    states.push(child);
                    states.len() - 1
                });
                let aerial = aerial & c.bit() != 0;
                let facts = if costs { self.facts(mask, c, aerial) } else { FoldFacts::default() };
                folds.push(Fold { crease: c, facts, next: id as u32 });
            }
            starts.push(folds.len() as u32);
            terms.push(state_terms);
            self.checker.recycle(view);
            next += 1;
            self.stats.states_expanded += 1;
            if states.len() > self.options.max_states {
                return Err(Stop::TooManyStates);
            }
            self.at(next as u64, states.len() as u64, 0);
        }
        self.checker.meter.report();
        if let Some(stop) = self.halted() {
            return Err(stop);
        }
        Ok(Graph { states, terms, folds, starts })
    }

    fn memo(&mut self) -> Outcome {
        if !self.options.count {
            if self.overlapping {
                return self.stopped(Stop::TooManyStates);
            }
            return match self.open() {
                Ok(listed) => Outcome::Open { listed, why: "not counted (count: false)".to_owned() },
                Err(stop) => Outcome::of(stop, Vec::new()),
            };
        }
        let groups =
            if self.options.groups { crate::groups::groups(self.carton, self.full) } else { Vec::new() };
        if groups.len() > 1 {
            if let Some(outcome) = self.memo_groups(&groups) {
                return outcome;
            }
        }
        self.checker.meter.progress.states_bound =
            1u64.checked_shl(self.active.len() as u32).unwrap_or(u64::MAX);
        // A lattice that may not fit in maxStates is explored through its live sets only.
        let live = self.options.live
            && (self.active.len() >= 64 || 1u64 << self.active.len() > self.options.max_states as u64);
        if live {
            // With bodies inside each other in the folded carton every set is dead: the count is
            // 0 without planning the parts alone to find which.
            if self.overlapping {
                return self.stopped(Stop::TooManyStates);
            }
            if let Err(stop) = self.relaxation() {
                return self.stopped(stop);
            }
        }
        let graph = match self.explore(true, live) {
            Ok(g) => {
                self.blocked_sets = live.then_some("live");
                g
            }
            Err(Stop::TooManyStates) if !self.overlapping => {
                let why = format!(
                    "the carton has more than {} folded sets (maxStates): the best sequences were found by a \
                     bounded best-first search without visiting them all",
                    self.options.max_states
                );
                return match self.open() {
                    Ok(listed) => Outcome::Open { listed, why },
                    Err(stop) => Outcome::of(stop, Vec::new()),
                };
            }
            Err(stop) => return self.stopped(stop),
        };
        let ways = match self.ways(&graph) {
            Ok(ways) => ways,
            Err(stop) => return self.stopped(stop),
        };
        // Backward over the DAG: the lexicographically cheapest completion of every folded set
        // (the first of equal ones).
        let n = graph.states.len();
        let mut best: Vec<Option<Terms>> = vec![None; n];
        for i in (0..n).rev() {
            best[i] = if graph.states[i] == self.full {
                Some(Terms::default())
            } else {
                graph
                    .edges(i)
                    .iter()
                    .filter_map(|&f| best[f.next as usize].map(|h| graph.fold_terms(i, f).plus(h)))
                    .min_by(|a, b| a.cmp_by(*b, &self.options.rank))
            };
        }
        let count = ways[0].clone();
        match self.best_first(&graph, &best) {
            Ok(listed) => Outcome::Done { count, listed },
            Err(stop) => Outcome::of(stop, Vec::new()),
        }
    }

    /// The number of completions of every folded set of `graph` (Eq. 9's valid sequences),
    /// backward over the DAG.
    fn ways(&mut self, graph: &Graph) -> Result<Vec<Count>, Stop> {
        let n = graph.states.len();
        let mut ways = vec![Count::zero(); n];
        for i in (0..n).rev() {
            if graph.states[i] == self.full {
                ways[i] = Count::one();
                continue;
            }
            // Each fold adds a count of up to n digits.
            if !self.checker.meter.spend(graph.edges(i).len() as u64 * (1 + n as u64 / 4096)) {
                return Err(self.halted().unwrap_or(Stop::Cancelled));
            }
            let mut w = Count::zero();
            for f in graph.edges(i) {
                w.add(&ways[f.next as usize]);
            }
            ways[i] = w;
        }
        Ok(ways)
    }

    /// Counts a carton that splits into independent `groups` group by group. Each group's
    /// lattice is explored with the other groups flat — the same fold checks, since no fold in
    /// one group can meet another — and its sequences counted; the groups' sequences interleave
    /// freely. A blocked fold fails in its group's sets times every set of the other groups, and
    /// its smallest failing set is its group's (the others flat). The best sequences come from
    /// the bounded best-first search over the whole lattice, as when the carton is not counted.
    /// `None` (the whole lattice is counted as usual) when a group alone has more than
    /// `max_states` sets, or when the best-first search outgrows `max_states` on a carton whose
    /// whole lattice fits in it.
    fn memo_groups(&mut self, groups: &[u64]) -> Option<Outcome> {
        let (active, full) = (self.active.clone(), self.full);
        let mut counts = Vec::new();
        let bound = groups.iter().fold(0u64, |b, g| b.saturating_add(1 << g.count_ones()));
        self.checker.meter.progress.states_bound = bound;
        // Each group's sets add to those of the groups before it: one gauge over the bound.
        self.progress_base = 0;
        for &g in groups {
            self.active = active.iter().copied().filter(|c| g & c.bit() != 0).collect();
            self.full = g;
            let counted = self.explore(false, false).and_then(|graph| {
                let ways = self.ways(&graph)?;
                Ok((graph.states.len() as u64, ways[0].clone()))
            });
            match counted {
                Ok((sets, ways)) => {
                    self.progress_base += sets;
                    counts.push((g, sets, ways));
                }
                Err(stop) => {
                    (self.active, self.full) = (active, full);
                    self.restart();
                    return match stop {
                        Stop::TooManyStates if !self.overlapping => None,
                        stop => Some(self.stopped(stop)),
                    };
                }
            }
        }
        (self.active, self.full) = (active, full);
        let sizes: Vec<u64> = counts.iter().map(|(g, _, _)| u64::from(g.count_ones())).collect();
        let count = counts.iter().fold(Count::multinomial(&sizes), |c, (_, _, w)| c.mul(w));
        // The blocked report over the whole lattice, before the best-first search adds its own.
        let mut blocked = std::mem::replace(&mut self.blocked, vec![None; self.carton.creases.len()]);
        for (c, b) in
            blocked.iter_mut().enumerate().filter_map(|(c, b)| Some((CreaseId(c as u8), b.as_mut()?)))
        {
            let others = counts
                .iter()
                .filter(|(g, _, _)| g & c.bit() == 0)
                .fold(1u64, |p, &(_, n, _)| p.saturating_mul(n));
            b.states = b.states.saturating_mul(others);
        }
        let sets = counts.iter().try_fold(1u64, |p, &(_, n, _)| p.checked_mul(n));
        let fits = sets.is_some_and(|s| s <= self.options.max_states as u64);
        if count.is_zero() {
            self.blocked = blocked;
            return Some(Outcome::Done { count, listed: Vec::new() });
        }
        match self.open() {
            Ok(listed) => {
                self.blocked = blocked;
                Some(Outcome::Done { count, listed })
            }
            Err(Stop::TooManyStates | Stop::TooManyPrefixes) if fits => {
                self.restart();
                None
            }
            Err(stop) => Some(Outcome::of(stop, Vec::new())),
        }
    }

    /// The outcome of a counting search stopped short by `stop`. A folded carton with bodies
    /// inside each other has no sequence (its last fold always ends inside another body), so
    /// then the answer is known anyway: 0, with no blocked report (the overlaps say why), rather
    /// than a refusal at `maxStates` or the budget, or a best-first search through the whole
    /// lattice for a sequence that cannot exist. A cancel still cancels.
    fn stopped(&mut self, stop: Stop) -> Outcome {
        if self.overlapping && !matches!(stop, Stop::Cancelled) {
            self.restart();
            return Outcome::Done { count: Count::zero(), listed: Vec::new() };
        }
        Outcome::of(stop, Vec::new())
    }

    /// Forgets the blocked folds a search found before another one starts (its work stays in
    /// the statistics).
    fn restart(&mut self) {
        self.progress_base = 0;
        self.blocked.fill(None);
        self.failed = WordMap::default();
    }

    /// Lists the best `limit` sequences in exact rank order: A* over the state DAG with the exact
    /// cost-to-go as heuristic pops complete sequences in (cost, id order) order.
    fn best_first(
        &mut self,
        graph: &Graph,
        best: &[Option<Terms>],
    ) -> Result<Vec<(Terms, Vec<CreaseId>)>, Stop> {
        let options: &'a PlanOptions = self.options;
        let rank = &options.rank[..];
        let mut out = Vec::new();
        let Some(h0) = best[0] else { return Ok(out) };
        let mut heap = BinaryHeap::new();
        heap.push(Reverse(Box::new(Prefix {
            f: h0,
            key: Vec::new(),
            g: Terms::default(),
            state: 0,
            order: Vec::new(),
            rank,
        })));
        while let Some(Reverse(e)) = heap.pop() {
            if out.len() >= self.limit {
                break;
            }
            // The popped entry's order and key are copied once per fold out of it.
            let n = self.active.len() as u64;
            if !self.checker.meter.spend(n * (1 + graph.edges(e.state).len() as u64)) {
                return Err(self.halted().unwrap_or(Stop::Cancelled));
            }
            if e.order.len() == self.active.len() {
                out.push((e.g, e.order));
                continue;
            }
            for &f in graph.edges(e.state) {
                let j = f.next as usize;
                let Some(h) = best[j] else { continue };
                let g = e.g.plus(graph.fold_terms(e.state, f));
                let mut order = e.order.clone();
                order.push(f.crease);
                heap.push(Reverse(Box::new(Prefix {
                    f: g.plus(h),
                    key: self.key(&order),
                    g,
                    state: j,
                    order,
                    rank,
                })));
            }
        }
        Ok(out)
    }

    /// The top K without the whole lattice: A* over sequence prefixes with an admissible bound
    /// ([`Search::bound`]), folded sets discovered and expanded only as the search reaches them.
    /// A set is expanded for at most K prefixes: a later prefix reaching it costs at least as
    /// much as each of the K before it (same bound, popped later), so with any completion it is
    /// beaten by K sequences. Complete sequences pop in exact (cost, id order) order.
    fn open(&mut self) -> Result<Vec<(Terms, Vec<CreaseId>)>, Stop> {
        self.progress_base = 0;
        self.checker.meter.progress.states_bound = 0;
        let options: &'a PlanOptions = self.options;
        let rank = &options.rank[..];
        let mut states: Vec<OpenState> = Vec::new();
        let mut index: WordMap<u64, usize> = WordMap::default();
        let mut out = Vec::new();
        self.relaxation()?;
        let root = self.open_state(0);
        let Some(root_bound) = root.bound else { return Ok(Vec::new()) };
        let mut heap = BinaryHeap::new();
        heap.push(Reverse(Box::new(Prefix {
            f: root_bound,
            key: Vec::new(),
            g: Terms::default(),
            state: 0,
            order: Vec::new(),
            rank,
        })));
        states.push(root);
        index.insert(0, 0);
        let n = self.active.len();
        let mut expanded = 0u64;
        while let Some(Reverse(e)) = heap.pop() {
            if out.len() >= self.limit {
                break;
            }
            // A pop sifts a heap of prefixes that each hold their order and key (measured: about
            // 12 units per crease of the order keeps the budget's "a second" here).
            if !self.checker.meter.spend(n as u64 * 12) {
                return Err(self.halted().unwrap_or(Stop::Cancelled));
            }
            if e.order.len() == n {
                out.push((e.g, e.order));
                continue;
            }
            if states[e.state].pops >= self.limit {
                continue;
            }
            states[e.state].pops += 1;
            if states[e.state].folds.is_none() {
                let mask = states[e.state].mask;
                let view = self.checker.view(mask);
                let mut folds = Vec::new();
                for c in self.valid_folds(&view)? {
                    let child = mask | c.bit();
                    let j = match index.get(&child) {
                        Some(&j) => j,
                        None => {
                            let info = self.open_state(child);
                            states.push(info);
                            index.insert(child, states.len() - 1);
                            if states.len() > self.options.max_states {
                                return Err(Stop::TooManyStates);
                            }
                            states.len() - 1
                        }
                    };
                    let aerial = states[e.state].aerial & c.bit() != 0;
                    let t = states[e.state].terms.with_fold(self.facts(mask, c, aerial));
                    folds.push((c, t, j));
                }
                self.checker.recycle(view);
                if let Some(stop) = self.halted() {
                    return Err(stop);
                }
                states[e.state].folds = Some(folds);
                expanded += 1;
                self.stats.states_expanded = expanded;
                self.at(expanded, states.len() as u64, out.len() as u64);
            }
            let folds = states[e.state].folds.clone().unwrap_or_default();
            // Every waiting prefix holds its order: the heap is bounded too.
            if heap.len() + folds.len() > PREFIXES_PER_STATE * self.options.max_states {
                return Err(Stop::TooManyPrefixes);
            }
            if !self.checker.meter.spend((12 * n * folds.len()) as u64) {
                return Err(self.halted().unwrap_or(Stop::Cancelled));
            }
            for (c, t, j) in folds {
                // A set already expanded for K prefixes takes no more, nor one with no completion.
                let Some(bound) = states[j].bound else { continue };
                if states[j].pops >= self.limit {
                    continue;
                }
                let g = e.g.plus(t);
                let mut order = e.order.clone();
                order.push(c);
                let f = g.plus(bound);
                heap.push(Reverse(Box::new(Prefix { f, key: self.key(&order), g, state: j, order, rank })));
            }
        }
        self.checker.meter.report();
        Ok(out)
    }

    /// Plans the base creases' subtrees alone, once (see [`crate::subtrees`]).
    fn relaxation(&mut self) -> Result<(), Stop> {
        if self.subtrees.is_none() {
            let relaxed = relax(self.carton, &mut self.checker, self.full);
            if let Some(stop) = self.halted() {
                return Err(stop);
            }
            self.stats.subtree_sets = relaxed.sets();
            self.subtrees = Some(relaxed);
        }
        Ok(())
    }

    /// Whether the relaxation leaves the folded set `mask` a completion: none when one of its
    /// subtrees, or pairs of them, has none alone.
    fn alive(&self, mask: u64) -> bool {
        let Some(r) = &self.subtrees else { return true };
        r.singles.iter().chain(r.pairs.iter().map(|p| &p.2)).all(|t| t.to_go(mask).is_some())
    }

    /// Whether every part holding crease `c` can complete `mask` alone: [`Self::alive`] for a set
    /// whose other parts are known to complete.
    fn alive_with(&self, mask: u64, c: CreaseId) -> bool {
        let Some(r) = &self.subtrees else { return true };
        r.singles
            .iter()
            .chain(r.pairs.iter().map(|p| &p.2))
            .all(|t| t.creases & c.bit() == 0 || t.to_go(mask).is_some())
    }

    /// A folded set as the open search keeps it: its figures, its aerial folds and its bound.
    fn open_state(&mut self, mask: u64) -> OpenState {
        let (view, terms, aerial) = self.terms(mask);
        let bound = self.bound(&view, terms, aerial);
        self.checker.recycle(view);
        OpenState { mask, terms, aerial, bound, folds: None, pops: 0 }
    }

    /// A lower bound on the cost of every completion of the state `view` shows (its own figures
    /// `terms`) — lexicographically, criterion by criterion in rank order, each bound holding for
    /// every completion that ties the bounds of the criteria before it (a completion that does
    /// not tie them is worse anyway):
    ///
    /// - aerial folds, summed over the base creases' subtrees: the unfolded creases whose fold
    ///   is aerial whichever of the child's other unfolded path creases have folded by then (its
    ///   pose composed for each, at most [`AERIAL_BOUND_CREASES`] of them; more count as not
    ///   known), or, where larger, the subtree's fewest aerial folds planned alone and its share
    ///   of each pair it is in ([`crate::subtrees`]). A crease whose child is on the table only
    ///   while all of those are unfolded is *tight*: where the first figure is its subtree's
    ///   bound, a completion with no more aerial folds than the bound folds it before every one
    ///   of its unfolded ancestors.
    ///
    /// `None` when a subtree or pair planned alone cannot complete the state: no completion.
    /// - volume and MaxDim: the state's own figure for its next fold; for the state after m more
    ///   folds, a panel that has not moved keeps its pose, so the box holds the *settled* panels
    ///   (every crease from the base folded or never moving) and each unmoved panel. Moving a set
    ///   of panels takes at least the folds of a tree cover (each moved panel has a folded crease
    ///   on its path; when aerial folds rank earlier, folding a crease first takes its tight
    ///   descendants): so after m folds some panel among the first j by box figure has not
    ///   moved, for the least j whose cover needs more than m folds.
    /// - out of reach: 0.
    fn bound(&mut self, view: &View, terms: Terms, aerial: u64) -> Option<Terms> {
        let mask = view.folded();
        let open = self.full & !mask;
        let rest = open.count_ones();
        if rest == 0 {
            return Some(Terms::default());
        }
        let carton = self.carton;
        // Known aerial folds and tight creases, per base crease whose subtree holds them.
        // (On the stack: the search poses a bound for every set it meets, and on wasm32 an
        // allocation costs more than the arithmetic here.)
        let mut known = [0u32; MAX_CREASES];
        let mut tight_in = [0u64; MAX_CREASES];
        for k in 0..self.active.len() {
            let c = self.active[k];
            if open & c.bit() == 0 {
                continue;
            }
            let child = carton.creases[c.index()].child;
            let root = self.paths[child.index()][0].index();
            let others = self.placing[child.index()] & open & !c.bit();
            if others == 0 {
                known[root] += u32::from(aerial & c.bit() != 0);
            } else if others.count_ones() <= AERIAL_BOUND_CREASES {
                match self.aerial_cases(child, mask, others) {
                    Aerial::Always => known[root] += 1,
                    Aerial::UnlessFlat => tight_in[root] |= c.bit(),
                    Aerial::Mixed => {}
                }
            }
        }
        // A subtree planned alone bounds its aerial folds at least as well. Its tight creases
        // stay tight only where the two bounds agree: a completion tying a larger bound may make
        // a tight crease's fold aerial.
        if let Some(relaxed) = &self.subtrees {
            // Each subtree needs at least its fewest aerial folds alone, and at least its own
            // share of every completion of a pair it is in.
            let mut alone = [0u32; MAX_CREASES];
            for (k, t) in relaxed.singles.iter().enumerate() {
                let r = t.roots[0].index();
                alone[k] = known[r].max(t.to_go(mask)?[0]);
            }
            for (a, b, t) in &relaxed.pairs {
                let [_, ha, hb] = t.to_go(mask)?;
                alone[*a] = alone[*a].max(ha);
                alone[*b] = alone[*b].max(hb);
            }
            // Tight creases stay tight only where the crease-by-crease bound is the subtree's: a
            // completion tying a larger bound may make a tight crease's fold aerial.
            for (t, &v) in relaxed.singles.iter().zip(&alone) {
                let r = t.roots[0].index();
                if v > known[r] {
                    (known[r], tight_in[r]) = (v, 0);
                }
            }
        }
        let known_aerial = known.iter().map(|&k| i128::from(k)).sum();
        let tight = tight_in.iter().fold(0, |m, t| m | t);
        let mut out = terms.state_part();
        out.add(Criterion::AerialFolds, known_aerial);
        let rank = &self.options.rank;
        let aerial_at = rank.iter().position(|&c| c == Criterion::AerialFolds);
        // The settled panels' box.
        let hull = view.hull(|p| self.placing[p] & open == 0);
        let (mut unmoved, mut covers, mut under) = std::mem::take(&mut self.scratch);
        for criterion in Criterion::ALL.into_iter().filter(|c| c.is_box_figure()) {
            let Some(at) = rank.iter().position(|&c| c == criterion) else { continue };
            let tight_here = if aerial_at.is_some_and(|a| a < at) { tight } else { 0 };
            // The criterion's state term for a box.
            let figure = |lo: DVec3, hi: DVec3| criterion.box_term(lo, hi).unwrap_or(0);
            let base = figure(hull.0, hull.1);
            // The panels that may still move, each with the figure of the box holding it too.
            unmoved.clear();
            for p in (0..carton.panels.len()).filter(|&p| self.placing[p] & open != 0) {
                let (lo, hi) = view.panel_box(p);
                unmoved.push((figure(hull.0.min(lo), hull.1.max(hi)), p));
            }
            // Largest figure first (then by panel): at most 65 panels, by insertion.
            for i in 1..unmoved.len() {
                let mut j = i;
                while j > 0 && unmoved[j].0 > unmoved[j - 1].0 {
                    unmoved.swap(j, j - 1);
                    j -= 1;
                }
            }
            // The folds to move the first j panels, for j = 1, 2, ...
            let below = self.tight_below(tight_here);
            covers.clear();
            // Each panel's cover of its subtree, as the sum of its child creases' shares (see
            // [`Self::share`]; at least `NEVER` means none): choosing a panel changes its own
            // share and, while they change, those of the panels above it, one step each.
            under.clear();
            under.resize(carton.panels.len(), 0);
            let mut chosen = 0u128;
            let mut steps = 0u64;
            for &(_, p) in &unmoved {
                let mut x = p;
                let mut was = self.share(x, chosen, open, &below, &under);
                chosen |= bit(p);
                let mut after = self.share(x, chosen, open, &below, &under);
                while was != after {
                    let Some(y) = carton.panels[x].parent_crease else { break };
                    steps += 1;
                    let q = carton.creases[y.index()].parent.index();
                    let old = self.share(q, chosen, open, &below, &under);
                    under[q] = under[q] - u64::from(was) + u64::from(after);
                    let new = self.share(q, chosen, open, &below, &under);
                    (x, was, after) = (q, old, new);
                }
                covers.push(cover_of(under[carton.base.index()]));
            }
            // A step is one panel's share recomputed.
            self.checker.meter.spend(6 * (steps + unmoved.len() as u64));
            let mut j = 0;
            for m in 1..rest {
                while j < covers.len() && covers[j] <= m {
                    j += 1;
                }
                out.add(criterion, unmoved.get(j).map_or(base, |&(v, _)| v.max(base)));
            }
        }
        self.scratch = (unmoved, covers, under);
        Some(out)
    }

    /// Per crease: how many `tight` creases lie below it (in its child's subtree).
    fn tight_below(&self, tight: u64) -> [u32; MAX_CREASES] {
        let carton = self.carton;
        let mut below = [0u32; MAX_CREASES];
        // Children before parents: the reverse of the parent-first panel order.
        for &p in carton.order.iter().rev() {
            let Some(c) = carton.panels[p.index()].parent_crease else { continue };
            let mut n = 0;
            for &d in &self.children[p.index()] {
                n += below[d.index()] + u32::from(tight & d.bit() != 0);
            }
            below[c.index()] = n;
        }
        below
    }

    /// The share of panel `x` in its parent's cover: the fewest folds that move every panel in
    /// `chosen` in `x`'s subtree, by folding the crease above `x` (which takes `below` of it
    /// first) or, where `x` is not chosen itself, by what its own cover takes (`under[x]`, the
    /// sum of its children's shares). Never more than [`NEVER`]: no fold can.
    fn share(&self, x: usize, chosen: u128, open: u64, below: &[u32], under: &[u64]) -> u32 {
        let Some(y) = self.carton.panels[x].parent_crease else { return cover_of(under[x]) };
        let deeper = if has(chosen, x) { NEVER } else { cover_of(under[x]) };
        let here = if open & y.bit() != 0 { 1 + below[y.index()] } else { NEVER };
        deeper.min(here)
    }

    /// How the fold of the crease above `child` is, over every state that folds some of
    /// `others` (unfolded creases on its path) on top of `mask`: its pose composed for each.
    fn aerial_cases(&mut self, child: PanelId, mask: u64, others: u64) -> Aerial {
        let carton = self.carton;
        let path = &self.paths[child.index()];
        self.checker.meter.spend((6 * path.len() as u64 + 6) << others.count_ones());
        // The answer depends only on which of the child's path creases are folded (`others` is
        // the rest of them but its own): kept by that key for a child not too deep.
        let key = (path.len() <= AERIAL_KEPT_DEPTH)
            .then(|| path.iter().enumerate().fold(0, |k, (i, c)| k | usize::from(mask & c.bit() != 0) << i));
        if let Some(kept) = key.and_then(|k| self.aerial_kept[child.index()][k]) {
            return kept;
        }
        let ends = self.checker.end_frames();
        // Every subset of `others`, as the bits of a counter spread over them.
        let bits: Vec<u64> = (0..64).map(|k| 1u64 << k).filter(|b| others & b != 0).collect();
        let mut flat_only = true;
        let mut always = true;
        for combo in 0..1u64 << bits.len() {
            let extra =
                bits.iter().enumerate().filter(|(k, _)| combo & (1 << k) != 0).fold(0, |m, (_, b)| m | b);
            let folded = mask | extra;
            let frame = path.iter().fold(Frame::IDENTITY, |f, &k| {
                f.then_local(&ends[k.index()][usize::from(folded & k.bit() != 0)])
            });
            let up = is_aerial_at(carton, &frame, child);
            always &= up;
            if combo != 0 {
                flat_only &= up;
            }
        }
        let answer = if always {
            Aerial::Always
        } else if flat_only {
            Aerial::UnlessFlat
        } else {
            Aerial::Mixed
        };
        if let Some(k) = key {
            self.aerial_kept[child.index()][k] = Some(answer);
        }
        answer
    }

    fn tree(&mut self) -> Outcome {
        let mut top: BinaryHeap<(TopKey<'a>, Vec<CreaseId>)> = BinaryHeap::new();
        let mut count = 0u64;
        let mut order = Vec::new();
        // A halt inside the last reach verdict leaves no later check to see it: ask the meter too.
        let stopped =
            self.dfs(0, Terms::default(), &mut order, &mut top, &mut count).err().or_else(|| self.halted());
        let listed = sorted_by(top.into_vec(), Ord::cmp);
        let listed = listed.into_iter().map(|(k, o)| (k.g, o)).collect();
        match stopped {
            Some(stop) => Outcome::of(stop, listed),
            None => Outcome::Done { count: Count::from(count), listed },
        }
    }

    fn dfs(
        &mut self,
        mask: u64,
        g: Terms,
        order: &mut Vec<CreaseId>,
        top: &mut BinaryHeap<(TopKey<'a>, Vec<CreaseId>)>,
        count: &mut u64,
    ) -> Result<(), Stop> {
        if mask == self.full {
            *count += 1;
            let options: &'a PlanOptions = self.options;
            let key = TopKey { g, key: self.key(order), rank: &options.rank };
            if top.len() < self.limit {
                top.push((key, order.clone()));
            } else if top.peek().is_some_and(|(worst, _)| key < *worst) {
                top.pop();
                top.push((key, order.clone()));
            }
            return Ok(());
        }
        self.stats.states_expanded += 1;
        let n = self.stats.states_expanded;
        if n > self.options.max_states as u64 {
            return Err(Stop::TooManyStates);
        }
        self.at(n, n, *count);
        let (view, state_terms, aerial) = self.terms(mask);
        for c in self.valid_folds(&view)? {
            let t = state_terms.with_fold(self.facts(mask, c, aerial & c.bit() != 0));
            order.push(c);
            self.dfs(mask | c.bit(), g.plus(t), order, top, count)?;
            order.pop();
        }
        self.checker.recycle(view);
        Ok(())
    }

    /// The bodies inside each other in the folded carton.
    fn final_overlaps(&mut self) -> Vec<FinalOverlap> {
        let carton = self.carton;
        let folded = carton.angles(carton.full_mask());
        self.checker
            .penetrations(&folded)
            .into_iter()
            .map(|(a, b, depth)| FinalOverlap {
                a: carton.panels[a.index()].id.clone(),
                b: b.name(carton),
                depth: libm::round(depth * 1000.0) / 1000.0,
            })
            .collect()
    }

    fn finish(
        mut self,
        count: Option<Count>,
        count_unknown: Option<String>,
        listed: Vec<(Terms, Vec<CreaseId>)>,
        final_overlaps: Vec<FinalOverlap>,
    ) -> Plan {
        let carton = self.carton;
        let ids = |mask: u64| -> Vec<String> {
            (0..carton.creases.len())
                .filter(|i| mask & (1 << i) != 0)
                .map(|i| carton.creases[i].id.clone())
                .collect()
        };
        let complete = count.as_ref().is_some_and(|c| c.to_u64() == Some(listed.len() as u64));
        let has_robot = carton.cell.as_ref().is_some_and(|c| c.robot.is_some());
        let sequences = listed
            .into_iter()
            .enumerate()
            .map(|(i, (g, order))| RankedSequence {
                rank: i + 1,
                order: order.iter().map(|c| carton.creases[c.index()].id.clone()).collect(),
                metrics: Metrics::of(g, has_robot, self.options.rank.contains(&Criterion::Executable)),
            })
            .collect();
        // In crease order.
        let blocked = std::mem::take(&mut self.blocked)
            .into_iter()
            .enumerate()
            .filter_map(|(c, b)| Some((CreaseId(c as u8), b?)))
            .map(|(c, b)| BlockedFold {
                crease: carton.creases[c.index()].id.clone(),
                states: b.states,
                folded: ids(b.example),
                moving: carton.panels[b.collision.moving.index()].id.clone(),
                other: b.collision.other.name(carton),
                angle: libm::round(b.collision.angle * 1000.0) / 1000.0,
            })
            .collect();
        self.stats.collision_queries = self.checker.queries;
        if let Some(r) = &self.checker.cache {
            self.stats.fold_cache_hits = r.stats.fold_hits;
            self.stats.pair_cache_hits = r.stats.pair_hits;
        }
        self.stats.pair_verdicts = self.checker.pair_sweeps + self.stats.pair_cache_hits;
        self.stats.work = self.checker.meter.used();
        let check = CheckUsed::of(&self.options.check);
        Plan {
            format: PLAN_FORMAT,
            carton: carton.name.clone(),
            creases: self.active.iter().map(|c| carton.creases[c.index()].id.clone()).collect(),
            cancelled: count.is_none() && count_unknown.is_none(),
            count_unknown: count_unknown.clone(),
            count: count.map(|c| c.to_string()),
            complete,
            rank_by: self.options.rank.iter().map(|c| c.name()).collect(),
            mode: self.options.mode.name(),
            check,
            sequences,
            blocked,
            blocked_sets: if count_unknown.is_some() { Some("visited") } else { self.blocked_sets },
            final_overlaps,
            stats: self.stats,
        }
    }
}

/// A sequence prefix waiting in a best-first search's heap, ordered by its bound `f` over
/// `rank`, then by its crease-id key (the final tie-break). The heap holds it boxed: sifting
/// moves a pointer, not 170 bytes (on wasm32 a bulk-memory call each).
struct Prefix<'r> {
    f: Terms,
    key: Vec<u8>,
    /// Its own cost so far.
    g: Terms,
    /// The folded set it reaches.
    state: usize,
    order: Vec<CreaseId>,
    rank: &'r [Criterion],
}

impl PartialEq for Prefix<'_> {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}

impl Eq for Prefix<'_> {}

impl PartialOrd for Prefix<'_> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Prefix<'_> {
    fn cmp(&self, o: &Self) -> Ordering {
        self.f.cmp_by(o.f, self.rank).then_with(|| self.key.cmp(&o.key))
    }
}

/// A complete sequence's place in the tree search's bounded top-K heap (max-heap: worst on top).
#[derive(Clone, Debug, PartialEq, Eq)]
struct TopKey<'r> {
    g: Terms,
    key: Vec<u8>,
    rank: &'r [Criterion],
}

impl PartialOrd for TopKey<'_> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for TopKey<'_> {
    fn cmp(&self, o: &Self) -> Ordering {
        self.g.cmp_by(o.g, self.rank).then_with(|| self.key.cmp(&o.key))
    }
}
