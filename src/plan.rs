//! The plan: its options, their wire form, and the `cartonfold/plan@1` document.

use serde::Serialize;

use crate::collision::{check_mode, CheckMode, CheckOptions};
use crate::cost::{Criterion, Metrics};
use crate::error::{Error, ErrorCode};
use crate::json::{At, Fields, Json, JsonError, Read};
use crate::work::DEFAULT_BUDGET;

/// The plan format tag.
pub const PLAN_FORMAT: &str = "cartonfold/plan@1";
/// The most sequences a plan may list.
pub const MAX_LISTED: usize = 1_000_000;
/// The most folded sets a memo search may hold.
pub const MAX_STATES: usize = 1 << 22;
/// The largest budget a plan's options may ask for: 2⁵³ units.
pub const MAX_BUDGET: u64 = 1 << 53;
/// Which search runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchMode {
    /// Memoised transitions over folded sets (default).
    Memo,
    /// The paper's depth-first backtracking over sequences.
    Tree,
}

impl SearchMode {
    /// The mode's name on the wire.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Memo => "memo",
            Self::Tree => "tree",
        }
    }
}

/// Options of `plan`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOptions {
    /// Ranking criteria, most important first.
    pub rank: Vec<Criterion>,
    /// How many ranked sequences to list (the top K).
    pub top: usize,
    /// The most sequences a plan ever lists, whatever `top` asks for.
    pub max_sequences: usize,
    /// Memo or tree search.
    pub mode: SearchMode,
    /// The collision check.
    pub check: CheckOptions,
    /// The most folded sets the memo search may hold, or tree nodes the tree search expands.
    pub max_states: usize,
    /// The most work units the plan may spend (see `crate::work`).
    pub budget: u64,
    /// Whether fold and pair verdicts are cached on the creases they depend on (see
    /// `crate::relevance`); the plan is the same either way.
    pub relevance: bool,
    /// Whether the memo search counts every valid sequence (visiting every reachable folded
    /// set); without, it finds the top K by a bounded best-first search and leaves the count
    /// unknown. It does that anyway when the sets outnumber `max_states`.
    pub count: bool,
    /// Whether a carton that splits into independent groups of creases (see [`crate::groups`])
    /// is counted group by group, so that one whose folded sets outnumber `max_states` is still
    /// counted exactly; the plan is the same as counting the whole lattice gives.
    pub groups: bool,
    /// Whether a carton with more than `max_states` possible folded sets (2^n) is counted over
    /// its live sets only, those the relaxation of `crate::subtrees` cannot prove dead; the
    /// count and the ranked list are the same, the blocked report covers the live sets.
    pub live: bool,
}

impl Default for PlanOptions {
    fn default() -> Self {
        Self {
            rank: Criterion::paper_default(),
            top: 100,
            max_sequences: 10_000,
            mode: SearchMode::Memo,
            check: CheckOptions::default(),
            max_states: 1 << 18,
            budget: DEFAULT_BUDGET,
            relevance: true,
            count: true,
            groups: true,
            live: true,
        }
    }
}

/// Plan options as written in JSON or passed from JavaScript (every field optional).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlanOptionsSpec {
    /// Criteria, most important first: a list, or one comma-separated string.
    pub rank: Option<RankSpec>,
    /// How many ranked sequences to list.
    pub top: Option<usize>,
    /// The most sequences ever listed.
    pub max_sequences: Option<usize>,
    /// `memo` or `tree`.
    pub mode: Option<String>,
    /// `continuous` or `sampled`.
    pub check: Option<String>,
    /// The sampled check's step (degrees).
    pub tolerance_angle: Option<f64>,
    /// Penetration that still counts as touching (mm).
    pub contact_tolerance: Option<f64>,
    /// The most folded sets the memo search may hold (tree: nodes it expands).
    pub max_states: Option<usize>,
    /// The most work units the plan may spend.
    pub budget: Option<u64>,
    /// Whether verdicts are cached on the creases they depend on (default true).
    pub relevance: Option<bool>,
    /// Whether every valid sequence is counted (default true).
    pub count: Option<bool>,
    /// Whether independent groups are counted apart (default true).
    pub groups: Option<bool>,
    /// Whether a lattice over `maxStates` is counted over its live sets (default true).
    pub live: Option<bool>,
}

/// Ranking criteria as a list or a comma-separated string.
#[derive(Clone, Debug, PartialEq)]
pub enum RankSpec {
    /// `["aerial", "maxDim"]`
    List(Vec<String>),
    /// `"aerial,maxDim"`
    Text(String),
}

impl Read for PlanOptionsSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let names = [
            "rank",
            "top",
            "maxSequences",
            "mode",
            "check",
            "toleranceAngle",
            "contactTolerance",
            "maxStates",
            "budget",
            "relevance",
            "count",
            "groups",
            "live",
        ];
        let o = Fields::new(v, at, &names)?;
        Ok(PlanOptionsSpec {
            rank: o.opt("rank")?,
            top: o.opt("top")?,
            max_sequences: o.opt("maxSequences")?,
            mode: o.opt("mode")?,
            check: o.opt("check")?,
            tolerance_angle: o.opt("toleranceAngle")?,
            contact_tolerance: o.opt("contactTolerance")?,
            max_states: o.opt("maxStates")?,
            budget: o.opt("budget")?,
            relevance: o.opt("relevance")?,
            count: o.opt("count")?,
            groups: o.opt("groups")?,
            live: o.opt("live")?,
        })
    }
}

impl Read for RankSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        match v {
            Json::String(text) => Ok(RankSpec::Text(text.clone())),
            Json::Array(_) => Vec::read(v, at).map(RankSpec::List),
            _ => Err(at.invalid_type(v, "criteria: a list of names, or one comma-separated string")),
        }
    }
}

impl PlanOptionsSpec {
    /// The options, defaults filled in.
    ///
    /// # Errors
    /// Names the first option that cannot be used.
    pub fn to_options(&self) -> Result<PlanOptions, Error> {
        let mut o = PlanOptions::default();
        if let Some(rank) = &self.rank {
            let text = match rank {
                RankSpec::List(names) => names.join(","),
                RankSpec::Text(t) => t.clone(),
            };
            o.rank = crate::cost::parse_criteria(&text)
                .map_err(|m| Error::new(ErrorCode::BadOption, "options.rank", m))?;
        }
        o.top = self.top.unwrap_or(o.top);
        o.max_sequences = self.max_sequences.unwrap_or(o.max_sequences);
        o.max_states = self.max_states.unwrap_or(o.max_states);
        o.budget = self.budget.unwrap_or(o.budget);
        o.relevance = self.relevance.unwrap_or(o.relevance);
        o.count = self.count.unwrap_or(o.count);
        o.groups = self.groups.unwrap_or(o.groups);
        o.live = self.live.unwrap_or(o.live);
        // Progress reports carry the budget to JavaScript, whose numbers are exact up to 2⁵³
        // (about a year of work).
        if o.budget > MAX_BUDGET {
            return Err(Error::new(
                ErrorCode::OutOfRange,
                "options.budget",
                format!("{} is beyond {MAX_BUDGET}", o.budget),
            ));
        }
        o.mode = match self.mode.as_deref() {
            None | Some("memo") => SearchMode::Memo,
            Some("tree") => SearchMode::Tree,
            Some(m) => {
                return Err(Error::new(
                    ErrorCode::BadOption,
                    "options.mode",
                    format!("\"{m}\" is not memo or tree"),
                ))
            }
        };
        o.check.mode = check_mode(self.check.as_deref(), self.tolerance_angle).map_err(|e| {
            // The plan's options are flat: `check` is the mode, `toleranceAngle` its step.
            let path = if e.path == "mode" { "options.check" } else { "options.toleranceAngle" };
            Error::new(e.code, path, e.message)
        })?;
        o.check.contact_tolerance = self.contact_tolerance.unwrap_or(o.check.contact_tolerance);
        Ok(o)
    }
}

/// One listed sequence.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct RankedSequence {
    /// 1 for the best.
    pub rank: usize,
    /// Crease ids in folding order.
    pub order: Vec<String>,
    /// Its costs.
    pub metrics: Metrics,
}

/// A fold that fails in some reachable state.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct BlockedFold {
    /// The crease.
    pub crease: String,
    /// In how many reachable folded sets it fails.
    pub states: u64,
    /// An example: the folded set (crease ids, spec order) — the smallest such set.
    pub folded: Vec<String>,
    /// The moving panel that collides there.
    pub moving: String,
    /// What it collides with (a panel or fixture id, or `table`).
    pub other: String,
    /// The crease angle (degrees) of first contact.
    pub angle: f64,
}

/// Two bodies inside each other in the folded carton (every crease at its final angle): while
/// any pair is, no sequence can be valid, whatever the order — the design, not the order, is at
/// fault.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
pub struct FinalOverlap {
    /// A panel.
    pub a: String,
    /// The panel, fixture or `table` it is inside.
    pub b: String,
    /// How deep (mm): the nominal bodies' minimum translation distance.
    pub depth: f64,
}

/// Search statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct Stats {
    /// Folded sets (memo) or tree nodes (tree) expanded.
    pub states_expanded: u64,
    /// Fold checks CC(S, u) made.
    pub transitions_checked: u64,
    /// Fold checks answered from the fold cache (see `crate::relevance`).
    pub fold_cache_hits: u64,
    /// Pair verdicts the fold checks needed after the broad phase.
    pub pair_verdicts: u64,
    /// Pair verdicts answered from the pair cache.
    pub pair_cache_hits: u64,
    /// Narrow-phase collision queries made.
    pub collision_queries: u64,
    /// Folded sets of the base creases' subtrees, and pairs of them, planned alone for the live
    /// sets and the best-first search's aerial bound (see `crate::subtrees`).
    pub subtree_sets: u64,
    /// Work units spent (see `crate::work`).
    pub work: u64,
}

/// The check a plan used.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct CheckUsed {
    /// `continuous` or `sampled`.
    pub mode: &'static str,
    /// The sampling step (degrees) when sampled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance_angle: Option<f64>,
    /// The contact tolerance (mm).
    pub contact_tolerance: f64,
}

impl CheckUsed {
    /// The report of `options`.
    #[must_use]
    pub fn of(options: &CheckOptions) -> Self {
        let (mode, tolerance_angle) = match options.mode {
            CheckMode::Continuous => ("continuous", None),
            CheckMode::Sampled { step_deg } => ("sampled", Some(step_deg)),
        };
        CheckUsed { mode, tolerance_angle, contact_tolerance: options.contact_tolerance }
    }

    /// The check options this report describes, to check again as the plan did.
    #[must_use]
    pub fn options(&self) -> CheckOptions {
        let mode = match self.tolerance_angle {
            Some(step_deg) if self.mode == "sampled" => CheckMode::Sampled { step_deg },
            _ => CheckMode::Continuous,
        };
        CheckOptions { mode, contact_tolerance: self.contact_tolerance }
    }
}

/// The result of `plan` (`cartonfold/plan@1`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct Plan {
    /// [`PLAN_FORMAT`].
    pub format: &'static str,
    /// The carton's name.
    pub carton: String,
    /// The creases in the sequence (spec order).
    pub creases: Vec<String>,
    /// The exact number of valid sequences, as decimal digits; `None` when cancelled or when
    /// the carton has too many folded sets to count (see `count_unknown`).
    pub count: Option<String>,
    /// Whether `sequences` lists every valid sequence.
    pub complete: bool,
    /// Whether the search was cancelled (the rest is partial).
    pub cancelled: bool,
    /// Why the count is not known when the search was not cancelled: the carton has more
    /// folded sets than `maxStates`, so the best sequences were found without visiting them
    /// all. `sequences` are still the exact top K; `blocked` covers the sets visited.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count_unknown: Option<String>,
    /// The ranking criteria, most important first.
    pub rank_by: Vec<&'static str>,
    /// `memo` or `tree`.
    pub mode: &'static str,
    /// The collision check used.
    pub check: CheckUsed,
    /// The best sequences, in rank order.
    pub sequences: Vec<RankedSequence>,
    /// Folds that fail somewhere, by crease (spec order): in every reachable folded set unless
    /// `blocked_sets` says otherwise.
    pub blocked: Vec<BlockedFold>,
    /// Which folded sets `blocked` covers when not every reachable one: `live` (a carton whose
    /// possible sets, 2^n, outnumber `maxStates` is counted over those that can still be
    /// completed, see `crate::subtrees`) or `visited` (those the best-first search expanded,
    /// when the count is unknown).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blocked_sets: Option<&'static str>,
    /// Bodies inside each other in the folded carton; when there are any, the count is 0.
    pub final_overlaps: Vec<FinalOverlap>,
    /// Work done.
    pub stats: Stats,
}

impl Plan {
    /// The plan as canonical JSON (keys in declaration order, no extra spaces).
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}
