//! The ranking criteria and their cost terms: the one place a metric is added.

use std::cmp::Ordering;
use std::fmt;

use glam::DVec3;
use serde::ser::{Serialize, SerializeStruct, Serializer};

use crate::collision::Checker;
use crate::kinematics::Frame;
use crate::model::{Carton, CreaseId, PanelId};

/// A corner within this height (mm) of the table rests on it.
pub const ON_TABLE: f64 = 0.01;

/// How many criteria there are.
const N: usize = 5;

/// One ranking criterion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Criterion {
    /// C_vol: Σ V(S_t), the bounding-box volume before each fold (Eq. 11).
    Volume,
    /// C_dim: Σ MaxDim(S_t), the bounding box's longest side before each fold (Eq. 13).
    MaxDim,
    /// C_aerial: the number of aerial folds (Eq. 15).
    AerialFolds,
    /// Ours: the number of folds the cell's robot cannot execute (a tool body collision, or a
    /// TCP outside the wrist-centre envelope on the arc or at its approach and retreat).
    OutOfReach,
    /// Ours: the number of folds the cell's robot cannot run as a motion (`crate::motion`: one
    /// joint branch along the whole primitive, every link and the tool clear), each distinct
    /// fold judged once. The planner's WebAssembly module has no motion check and refuses it.
    Executable,
}

/// How a criterion is named, reported and shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Info {
    /// The name on the wire (plan options, plan documents, programs).
    pub name: &'static str,
    /// Other names accepted when parsing.
    pub aliases: &'static [&'static str],
    /// A count of folds (reported as an integer) rather than a sum of lengths or volumes.
    pub counts: bool,
    /// Reported only when the carton's cell has a robot (and ranking by it needs one).
    pub needs_robot: bool,
    /// Judged (and reported) only when ranked by: it runs the arm's motion check.
    pub needs_motion: bool,
    /// The CLI table's column: heading, width and decimals.
    pub column: (&'static str, usize, usize),
}

impl Criterion {
    /// Every criterion, in the order metrics are reported.
    pub const ALL: [Criterion; N] = [
        Criterion::Volume,
        Criterion::MaxDim,
        Criterion::AerialFolds,
        Criterion::OutOfReach,
        Criterion::Executable,
    ];

    /// The CLI table's columns, left to right.
    pub const TABLE: [Criterion; N] = [
        Criterion::AerialFolds,
        Criterion::MaxDim,
        Criterion::Volume,
        Criterion::OutOfReach,
        Criterion::Executable,
    ];

    /// How the criterion is named, reported and shown.
    #[must_use]
    pub fn info(self) -> Info {
        let info = |name, aliases, counts, needs_robot, column| Info {
            name,
            aliases,
            counts,
            needs_robot,
            needs_motion: false,
            column,
        };
        match self {
            Self::Volume => info("volume", &[], false, false, ("volume", 16, 0)),
            Self::MaxDim => info("maxDim", &[], false, false, ("maxDim", 10, 1)),
            Self::AerialFolds => info("aerialFolds", &["aerial"], true, false, ("aerial", 8, 0)),
            Self::OutOfReach => info("outOfReach", &[], true, true, ("outOfReach", 10, 0)),
            Self::Executable => {
                Info { needs_motion: true, ..info("executable", &[], true, true, ("notExecutable", 13, 0)) }
            }
        }
    }

    /// The state term: the figure of the box from `lo` to `hi` that the fold out of that state
    /// costs, or `None` for a criterion the fold itself decides.
    fn of_box(self, lo: DVec3, hi: DVec3) -> Option<f64> {
        let size = hi - lo;
        match self {
            // V(S_t): the volume of the workbench-axis-aligned box around all panels, thickness
            // included (mm³, Eq. 10).
            Self::Volume => Some(size.x * size.y * size.z),
            // MaxDim(S_t): the box's longest side (mm, Eq. 12).
            Self::MaxDim => Some(size.max_element()),
            Self::AerialFolds | Self::OutOfReach | Self::Executable => None,
        }
    }

    /// The fold term: 1 when the fold counts, or `None` for a criterion of the state.
    fn of_fold(self, fold: FoldFacts) -> Option<bool> {
        match self {
            Self::AerialFolds => Some(fold.aerial),
            Self::OutOfReach => Some(fold.out_of_reach),
            Self::Executable => Some(fold.unexecutable),
            Self::Volume | Self::MaxDim => None,
        }
    }

    /// The state term of the box from `lo` to `hi`, quantized, or `None` for a criterion the
    /// fold decides.
    #[must_use]
    pub fn box_term(self, lo: DVec3, hi: DVec3) -> Option<i128> {
        self.of_box(lo, hi).map(quantize)
    }

    /// Whether the criterion is a figure of the state's bounding box (whose lower bound the
    /// search derives from the panels that cannot have moved yet).
    #[must_use]
    pub fn is_box_figure(self) -> bool {
        self.of_box(DVec3::ZERO, DVec3::ONE).is_some()
    }

    /// The criterion's name on the wire (`volume`, `maxDim`, `aerialFolds`, `outOfReach`,
    /// `executable`).
    #[must_use]
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// Parses a criterion name or alias (`aerial` for `aerialFolds`).
    #[must_use]
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.info().name == name || c.info().aliases.contains(&name))
    }

    /// The paper's case-study ranking: aerial folds, then MaxDim.
    #[must_use]
    pub fn paper_default() -> Vec<Self> {
        vec![Self::AerialFolds, Self::MaxDim]
    }

    fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Parses a comma-separated criteria list such as `aerial,maxDim`.
///
/// # Errors
/// Returns the first unknown or repeated name.
pub fn parse_criteria(list: &str) -> Result<Vec<Criterion>, String> {
    let mut out = Vec::new();
    for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let c = Criterion::parse(name).ok_or_else(|| {
            let names: Vec<&str> = Criterion::ALL
                .iter()
                .map(|c| c.info().aliases.first().copied().unwrap_or(c.name()))
                .collect();
            let (last, rest) = names.split_last().unwrap_or((&"", &[]));
            format!("unknown criterion \"{name}\" (expected {} or {last})", rest.join(", "))
        })?;
        if out.contains(&c) {
            return Err(format!("criterion \"{name}\" is listed twice"));
        }
        out.push(c);
    }
    if out.is_empty() {
        return Err("at least one criterion is needed".to_owned());
    }
    Ok(out)
}

/// Rounds a cost term to the integer number of 10⁻⁶ units.
#[must_use]
pub fn quantize(value: f64) -> i128 {
    let q = libm::round(value * 1e6);
    // The same integer: on wasm32 a float-to-i128 conversion is a call, to i64 one instruction.
    if q.abs() < 9.0e18 {
        i128::from(q as i64)
    } else {
        q as i128
    }
}

/// Whether a robot can execute a fold: what [`Criterion::OutOfReach`] counts. The search asks
/// it; the cell (`crate::reach`) answers.
pub trait Reach {
    /// Whether folding `c` from the folded set `folded` can be executed (true where there is no
    /// robot to ask).
    fn executable(&self, checker: &mut Checker<'_>, folded: u64, c: CreaseId) -> bool;

    /// Whether this reach runs the arm's motion check ([`Criterion::Executable`]).
    fn has_motion(&self) -> bool {
        false
    }

    /// Whether the cell's robot can run folding `c` from `folded` as a motion (true where
    /// there is no motion check: [`has_motion`](Self::has_motion) says which).
    fn runs(&self, _checker: &mut Checker<'_>, _folded: u64, _c: CreaseId) -> bool {
        true
    }
}

/// What a fold's own terms are read from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FoldFacts {
    /// a(S_t, u_t): the moving panel is not lying on the table when the fold starts (Eq. 14).
    pub aerial: bool,
    /// The cell's robot cannot execute the fold.
    pub out_of_reach: bool,
    /// The cell's robot cannot run the fold as a motion.
    pub unexecutable: bool,
}

/// The cost terms of one fold, or a sum of them, by criterion: box figures quantized
/// (`quantize`), fold terms counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Terms([i128; N]);

impl Terms {
    /// The state terms of the state whose bounding box runs from `lo` to `hi` (the fold terms
    /// left at 0).
    #[must_use]
    pub fn of_box(lo: DVec3, hi: DVec3) -> Terms {
        let mut t = Terms::default();
        for c in Criterion::ALL {
            if let Some(v) = c.box_term(lo, hi) {
                t.0[c.index()] = v;
            }
        }
        t
    }

    /// The state terms of the state whose panel poses are `frames`.
    #[must_use]
    pub fn of_state(carton: &Carton, frames: &[Frame]) -> Terms {
        let (lo, hi) = bounding_box(carton, frames);
        Terms::of_box(lo, hi)
    }

    /// The terms of a fold out of a state whose state terms are `self`.
    #[must_use]
    pub fn with_fold(self, fold: FoldFacts) -> Terms {
        let mut t = self;
        for c in Criterion::ALL {
            if let Some(counts) = c.of_fold(fold) {
                t.0[c.index()] = i128::from(counts);
            }
        }
        t
    }

    /// Only the state terms (what any fold out of the state costs at least).
    #[must_use]
    pub fn state_part(self) -> Terms {
        self.with_fold(FoldFacts::default())
    }

    /// The sum of two term vectors.
    #[must_use]
    pub fn plus(self, o: Terms) -> Terms {
        let mut t = self;
        for (a, b) in t.0.iter_mut().zip(o.0) {
            *a += b;
        }
        t
    }

    /// The value of `c`.
    #[must_use]
    pub fn get(self, c: Criterion) -> i128 {
        self.0[c.index()]
    }

    /// Adds `v` to the value of `c`.
    pub fn add(&mut self, c: Criterion, v: i128) {
        self.0[c.index()] += v;
    }

    /// Compares two sums lexicographically over `criteria`.
    #[must_use]
    pub fn cmp_by(self, o: Terms, criteria: &[Criterion]) -> Ordering {
        criteria.iter().map(|&c| self.get(c).cmp(&o.get(c))).find(|o| o.is_ne()).unwrap_or(Ordering::Equal)
    }
}

/// A ranked sequence's costs, as reported: each criterion's sum, in mm and mm³ for the box
/// figures and as a count of folds for the others; the robot's only with a robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    sum: Terms,
    with_robot: bool,
    with_motion: bool,
}

impl Metrics {
    /// The reported figures of a sequence's summed terms: the robot's with a robot, the motion
    /// check's when it was run.
    #[must_use]
    pub fn of(sum: Terms, with_robot: bool, with_motion: bool) -> Self {
        Metrics { sum, with_robot, with_motion }
    }

    /// Whether `c` is reported.
    #[must_use]
    pub fn has(&self, c: Criterion) -> bool {
        let info = c.info();
        (self.with_robot || !info.needs_robot) && (self.with_motion || !info.needs_motion)
    }

    /// The reported figure of `c` (mm, mm³ or a count of folds), `None` when not reported.
    #[must_use]
    pub fn get(&self, c: Criterion) -> Option<f64> {
        let v = self.sum.get(c);
        self.has(c).then(|| if c.info().counts { v as f64 } else { v as f64 / 1e6 })
    }

    /// The exact summed terms.
    #[must_use]
    pub fn terms(&self) -> Terms {
        self.sum
    }
}

impl Serialize for Metrics {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        // A struct whose fields are the reported criteria (their names are static).
        let reported = Criterion::ALL.iter().filter(|&&c| self.has(c)).count();
        let mut out = serializer.serialize_struct("Metrics", reported)?;
        for c in Criterion::ALL.into_iter().filter(|&c| self.has(c)) {
            let v = self.sum.get(c);
            if c.info().counts {
                out.serialize_field(c.name(), &(v as u32))?;
            } else {
                out.serialize_field(c.name(), &(v as f64 / 1e6))?;
            }
        }
        out.end()
    }
}

/// The metrics' JSON Schema: an object of the criteria, counts as integers, the robot's optional.
#[cfg(not(target_arch = "wasm32"))]
impl schemars::JsonSchema for Metrics {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Metrics".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let mut properties = serde_json::Map::new();
        let mut required = Vec::new();
        for c in Criterion::ALL {
            let info = c.info();
            let kind = if info.counts { "integer" } else { "number" };
            properties.insert(info.name.to_owned(), serde_json::json!({ "type": kind, "minimum": 0 }));
            if !info.needs_robot {
                required.push(info.name);
            }
        }
        schemars::json_schema!({
            "type": "object",
            "additionalProperties": false,
            "properties": properties,
            "required": required,
        })
    }
}

/// The workbench-axis-aligned box around the state whose panel poses are `frames`, board
/// thickness included.
#[must_use]
pub fn bounding_box(carton: &Carton, frames: &[Frame]) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    let t = carton.thickness;
    for (i, f) in frames.iter().enumerate() {
        // The prism's corners: the outline at z = 0 and at z = t.
        for v in &carton.panels[i].outline {
            for z in [0.0, t] {
                let p = f.point(v.extend(z));
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
    }
    (lo, hi)
}

/// a(S_t, u_t) (Eq. 14): whether folding `c` from the state whose panel poses are `frames` is an
/// aerial fold, i.e. the crease's child panel (not its subtree) does not lie with its whole
/// outside face on the table.
#[must_use]
pub fn is_aerial_in(carton: &Carton, frames: &[Frame], c: CreaseId) -> bool {
    let child = carton.creases[c.index()].child;
    is_aerial_at(carton, &frames[child.index()], child)
}

/// Whether panel `child` posed at `frame` does not lie with its whole outside face on the table.
#[must_use]
pub fn is_aerial_at(carton: &Carton, frame: &Frame, child: PanelId) -> bool {
    carton.panels[child.index()].outline.iter().any(|v| frame.point(v.extend(0.0)).z.abs() > ON_TABLE)
}
