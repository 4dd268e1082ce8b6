//! The collision check CC(S, u): does folding one crease make a moving panel penetrate another body
//! by more than the contact tolerance?

use glam::{DVec2, DVec3, Vec2, Vec3};
use parry3d::math::{Pose, Vector};
use parry3d::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
use parry3d::shape::{Cuboid, SupportMap};

pub use crate::bodies::{Body, FoldCollision};
use crate::decimal::{Fixed, Num};
use crate::error::{Error, ErrorCode};
pub(crate) use crate::geometry::Aabb;
use crate::kinematics::{crease_axis, end_frames, poses, prism_corners, Frame};
use crate::model::{Carton, CreaseId, PanelId};
use crate::relevance::{Contact, Relevance};
use crate::work::Meter;

/// The default contact tolerance (mm).
pub const DEFAULT_CONTACT_TOLERANCE: f64 = 0.05;
/// The default sampling step of the paper's check (degrees).
pub const DEFAULT_TOLERANCE_ANGLE: f64 = 1.0;
/// The finest sampling step accepted (degrees).
pub const MIN_TOLERANCE_ANGLE: f64 = 0.001;
/// The most states the sampled check tests in one fold's sweep.
pub const MAX_SAMPLES: f64 = 20_000.0;
/// The smallest contact tolerance accepted (mm): below it, rounding in the poses of a 1 m blank
/// (about 10⁻¹³ mm) would read as penetration.
pub const MIN_CONTACT_TOLERANCE: f64 = 1e-6;
/// A GJK plane is used when it verifies with at least this gap (mm); closer pairs go to SAT.
const GJK_TRUSTED_GAP: f64 = 0.01;
/// A forced step moves no corner further than this (mm).
const MIN_STEP_TRAVEL: f64 = 0.001;

/// How a fold's sweep is tested.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CheckMode {
    /// Conservative advancement: no collision is missed.
    Continuous,
    /// The paper's check: states every `step_deg` degrees and the final angle.
    Sampled {
        /// The tolerance angle (degrees, > 0).
        step_deg: f64,
    },
}

/// Options of the collision check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckOptions {
    /// Continuous or sampled.
    pub mode: CheckMode,
    /// Penetration (mm) that still counts as touching.
    pub contact_tolerance: f64,
}

impl Default for CheckOptions {
    fn default() -> Self {
        Self { mode: CheckMode::Continuous, contact_tolerance: DEFAULT_CONTACT_TOLERANCE }
    }
}

/// The check mode a mode name (default `continuous`) and a sampling step (default
/// [`DEFAULT_TOLERANCE_ANGLE`], for the sampled check only) ask for: plan and export options
/// read it alike. An error's path is `mode` or `toleranceAngle`.
pub(crate) fn check_mode(mode: Option<&str>, step: Option<f64>) -> Result<CheckMode, Error> {
    match (mode, step) {
        (None | Some("continuous"), None) => Ok(CheckMode::Continuous),
        (None | Some("continuous"), Some(_)) => {
            Err(Error::new(ErrorCode::BadOption, "toleranceAngle", "applies to the sampled check only"))
        }
        (Some("sampled"), step) => {
            Ok(CheckMode::Sampled { step_deg: step.unwrap_or(DEFAULT_TOLERANCE_ANGLE) })
        }
        (Some(m), _) => {
            Err(Error::new(ErrorCode::BadOption, "mode", format!("\"{m}\" is not continuous or sampled")))
        }
    }
}

/// The error of a contact tolerance too large for `body`, which is shrunk by half of it.
#[cold]
#[inline(never)]
fn too_thin(tolerance: f64, body: &str) -> Error {
    Error::new(
        ErrorCode::OutOfRange,
        "contactTolerance",
        format!("{} mm is too large for \"{body}\": it must be under half the smallest size", Num(tolerance)),
    )
}

impl CheckOptions {
    /// Checks that the check can run on `carton`: the contact tolerance and, for the sampled
    /// check, the step (with its sample count bounded before any is tested). An error's path is
    /// `contactTolerance` or `toleranceAngle`.
    fn validate(&self, carton: &Carton) -> Result<(), Error> {
        let tol = self.contact_tolerance;
        if !tol.is_finite() || tol < MIN_CONTACT_TOLERANCE {
            let code = if tol.is_finite() { ErrorCode::OutOfRange } else { ErrorCode::NotFinite };
            return Err(Error::new(
                code,
                "contactTolerance",
                format!("{} mm must be a number ≥ {} mm", Num(tol), Num(MIN_CONTACT_TOLERANCE)),
            ));
        }
        if let CheckMode::Sampled { step_deg } = self.mode {
            if !step_deg.is_finite() || !(MIN_TOLERANCE_ANGLE..=360.0).contains(&step_deg) {
                let code = if step_deg.is_finite() { ErrorCode::OutOfRange } else { ErrorCode::NotFinite };
                return Err(Error::new(
                    code,
                    "toleranceAngle",
                    format!("{}° must be in [{}, 360]", Num(step_deg), Num(MIN_TOLERANCE_ANGLE)),
                ));
            }
            // The samples of the widest sweep, bounded before any is tested.
            let widest = carton.folded_creases().map(|c| &carton.creases[c.index()]).max_by(|a, b| {
                (a.final_angle - a.initial).abs().total_cmp(&(b.final_angle - b.initial).abs())
            });
            if let Some(crease) = widest {
                let span = (crease.final_angle - crease.initial).abs();
                if span / step_deg > MAX_SAMPLES {
                    return Err(Error::new(
                        ErrorCode::OutOfRange,
                        "toleranceAngle",
                        format!(
                            "{}° takes {} samples over crease \"{}\"'s {}° sweep; at most {} \
                             (a step of at least {}°)",
                            Num(step_deg),
                            Fixed((span / step_deg).ceil(), 0),
                            crease.id,
                            Num(span),
                            Num(MAX_SAMPLES),
                            Fixed(span / MAX_SAMPLES, 4)
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// A convex prism (a panel's convex piece × [z0, z1]) as a parry support map.
#[derive(Clone, Debug)]
struct Prism {
    outline: Vec<Vec2>,
    z0: f32,
    z1: f32,
}

impl SupportMap for Prism {
    fn local_support_point(&self, dir: Vector) -> Vector {
        let mut best = self.outline[0];
        let mut best_dot = best.x * dir.x + best.y * dir.y;
        for v in &self.outline[1..] {
            let d = v.x * dir.x + v.y * dir.y;
            if d > best_dot {
                best_dot = d;
                best = *v;
            }
        }
        Vec3::new(best.x, best.y, if dir.z >= 0.0 { self.z1 } else { self.z0 })
    }
}

#[derive(Clone, Debug)]
enum Support {
    Prism(Prism),
    Cuboid(Cuboid),
}

/// One body, shrunk by τ/2, in its local frame.
#[derive(Clone, Debug)]
struct Solid {
    support: Support,
    /// Shrunk corners.
    corners: Vec<DVec3>,
    /// Nominal corners.
    nominal: Vec<DVec3>,
    /// Distinct face normal directions.
    normals: Vec<DVec3>,
    /// Distinct edge directions.
    edges: Vec<DVec3>,
}

impl Solid {
    fn prism(outline: &[DVec2], nominal: Vec<DVec3>, z0: f64, z1: f64) -> Self {
        let n = outline.len();
        let edges: Vec<DVec3> =
            (0..n).map(|k| (outline[(k + 1) % n] - outline[k]).normalize().extend(0.0)).collect();
        let mut normals: Vec<DVec3> = edges.iter().map(|e| DVec3::new(-e.y, e.x, 0.0)).collect();
        normals.push(DVec3::Z);
        let mut all_edges = edges;
        all_edges.push(DVec3::Z);
        Solid {
            support: Support::Prism(Prism {
                outline: outline.iter().map(|v| v.as_vec2()).collect(),
                z0: z0 as f32,
                z1: z1 as f32,
            }),
            corners: outline
                .iter()
                .map(|v| v.extend(z0))
                .chain(outline.iter().map(|v| v.extend(z1)))
                .collect(),
            nominal,
            normals,
            edges: all_edges,
        }
    }

    fn cuboid(half: DVec3, nominal_half: DVec3) -> Self {
        let box_corners = |h: DVec3| -> Vec<DVec3> {
            (0..8)
                .map(|k| {
                    let s = |bit: u32| if k & bit == 0 { -1.0 } else { 1.0 };
                    h * DVec3::new(s(1), s(2), s(4))
                })
                .collect()
        };
        Solid {
            support: Support::Cuboid(Cuboid::new(half.as_vec3())),
            corners: box_corners(half),
            nominal: box_corners(nominal_half),
            normals: vec![DVec3::X, DVec3::Y, DVec3::Z],
            edges: vec![DVec3::X, DVec3::Y, DVec3::Z],
        }
    }

    fn support_map(&self) -> &dyn SupportMap {
        match &self.support {
            Support::Prism(p) => p,
            Support::Cuboid(c) => c,
        }
    }
}

/// A body that moves with a fold: a panel of the moving subtree, or the tool holding one.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mover {
    Panel(PanelId),
    Tool { holder: PanelId, attach: Frame },
}

impl Mover {
    fn frame(self, frames: &[Frame]) -> Frame {
        match self {
            Mover::Panel(p) => frames[p.index()],
            Mover::Tool { holder, attach } => frames[holder.index()].then_local(&attach),
        }
    }
}

/// A state's panel poses and the nominal box of every panel and fixture solid in it (see
/// [`Checker::view`]).
#[derive(Clone, Debug)]
pub struct View {
    folded: u64,
    frames: Vec<Frame>,
    /// Indexed like the checker's solids (panels' pieces, then fixtures).
    boxes: Vec<Aabb>,
    /// Each panel's prism box (its outline at z = 0 and z = t).
    panel_boxes: Vec<Aabb>,
}

impl View {
    /// A view's buffers for `panels` panels and `solids` solids (its entries all to be set).
    #[cold]
    #[inline(never)]
    fn blank(panels: usize, solids: usize) -> View {
        let empty = Aabb { min: DVec3::ZERO, max: DVec3::ZERO };
        View {
            folded: 0,
            frames: vec![Frame::IDENTITY; panels],
            boxes: vec![empty; solids],
            panel_boxes: vec![empty; panels],
        }
    }

    /// The folded set.
    #[must_use]
    pub fn folded(&self) -> u64 {
        self.folded
    }

    /// Every panel's pose.
    #[must_use]
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The box around the panels `include` picks (by index): its low and high corners.
    #[must_use]
    pub fn hull(&self, include: impl Fn(usize) -> bool) -> (DVec3, DVec3) {
        let h = Aabb::hull(&self.panel_boxes, include);
        (h.min, h.max)
    }

    /// Panel `p`'s prism box: its low and high corners.
    #[must_use]
    pub fn panel_box(&self, p: usize) -> (DVec3, DVec3) {
        (self.panel_boxes[p].min, self.panel_boxes[p].max)
    }
}

/// One rotation of a fold's sweep: from crease angle `from`, `limit` radians about the axis
/// through `centre` along unit `omega`.
#[derive(Clone, Debug)]
struct Turn {
    from: f64,
    /// The direction of the crease angle's change (±1).
    sign: f64,
    /// The poses at the turn's start, when they are not the view's own.
    frames: Option<Vec<Frame>>,
    centre: DVec3,
    omega: DVec3,
    limit: f64,
}

impl Turn {
    fn frames<'v>(&'v self, view: &'v View) -> &'v [Frame] {
        self.frames.as_deref().unwrap_or(&view.frames)
    }

    /// The crease angle (degrees) at `phi` radians into the turn.
    fn angle(&self, phi: f64) -> f64 {
        self.from + self.sign * phi.to_degrees()
    }
}

/// A moving solid at the start of a turn: its corners, its extent along the axis and the
/// cylinder about the axis it stays in.
#[derive(Clone, Debug)]
struct Swept {
    solid: usize,
    frame: Frame,
    start: Vec<DVec3>,
    lo: f64,
    hi: f64,
    r_max: f64,
    cylinder: Aabb,
}

/// A plane keeping two bodies apart: every moving corner has `x · normal < level`, every static
/// corner `x · normal ≥ level`.
#[derive(Clone, Copy, Debug)]
struct Plane {
    normal: DVec3,
    level: f64,
}

/// `f` as parry's (f32) pose.
pub(crate) fn to_pose(f: &Frame) -> Pose {
    Pose::from_parts(f.translation.as_vec3(), f.rotation.as_quat())
}

/// Offsets a counter-clockwise convex outline inwards by `e`; `None` when it vanishes.
fn shrink_outline(outline: &[DVec2], e: f64) -> Option<Vec<DVec2>> {
    let n = outline.len();
    let normal = |k: usize| {
        let d = (outline[(k + 1) % n] - outline[k]).normalize();
        DVec2::new(-d.y, d.x)
    };
    let out: Vec<DVec2> = (0..n)
        .map(|k| {
            let (n1, n2) = (normal((k + n - 1) % n), normal(k));
            outline[k] + (n1 + n2) * (e / (1.0 + n1.dot(n2)))
        })
        .collect();
    // The offset polygon must keep every edge's direction (no edge flipped by the offset).
    let ok = (0..n).all(|k| (outline[(k + 1) % n] - outline[k]).dot(out[(k + 1) % n] - out[k]) > 0.0);
    ok.then_some(out)
}

/// The most path creases a panel may have for [`Checker::view`] to keep its poses: 2^6 of them.
const POSED_DEPTH: u32 = 6;

/// The panels' poses in the folded sets seen so far, each panel's by the states of the creases
/// on its path (its *key*, bit k: the k-th crease from the base folded): its frame and prism
/// box, and for a panel of several solids their boxes (a one-piece panel's solid box is its
/// prism box). A panel's pose depends on nothing else, and one composed from the same parent
/// pose and crease frame is the same bit for bit, so a view built from these equals one posed
/// afresh. Room for every key is taken at once (at most 2^6 per panel).
#[derive(Debug)]
struct Posed {
    /// Per panel.
    slots: Vec<PoseSlot>,
    /// By panel and key: the frame and prism box. Read field by field: on wasm32 a copy of over
    /// 64 bytes is a bulk-memory call, one per panel per view.
    poses: Vec<(Frame, Aabb)>,
    /// By panel of several solids and key: its solids' boxes.
    boxes: Vec<Aabb>,
}

/// One panel's place in [`Posed`].
#[derive(Clone, Copy, Debug, Default)]
struct PoseSlot {
    /// The creases on its path.
    depth: u32,
    /// Whether its poses are kept (at most [`POSED_DEPTH`] creases on its path).
    kept: bool,
    /// Where its keys start in `poses` and in `boxes`.
    at: u32,
    boxes_at: u32,
    /// The keys known, as bits.
    known: u64,
}

impl Posed {
    fn new(carton: &Carton, panel_solids: &[std::ops::Range<usize>]) -> Posed {
        let mut slots = vec![PoseSlot::default(); carton.panels.len()];
        for &p in &carton.order {
            if let Some(c) = carton.panels[p.index()].parent_crease {
                slots[p.index()].depth = slots[carton.creases[c.index()].parent.index()].depth + 1;
            }
        }
        let (mut poses, mut boxes) = (0, 0);
        for (slot, solids) in slots.iter_mut().zip(panel_solids) {
            if slot.depth <= POSED_DEPTH {
                (slot.kept, slot.at, slot.boxes_at) = (true, poses, boxes);
                poses += 1 << slot.depth;
                if solids.len() > 1 {
                    boxes += (solids.len() as u32) << slot.depth;
                }
            }
        }
        let empty = Aabb { min: DVec3::ZERO, max: DVec3::ZERO };
        Posed {
            slots,
            poses: vec![(Frame::IDENTITY, empty); poses as usize],
            boxes: vec![empty; boxes as usize],
        }
    }
}

/// The collision checker for one carton: shrunk shapes built once, reused for every query.
#[derive(Debug)]
pub struct Checker<'a> {
    carton: &'a Carton,
    options: CheckOptions,
    /// The panels' convex pieces first, then fixtures, then the tool.
    solids: Vec<Solid>,
    /// Each panel's pieces: a range of `solids`.
    panel_solids: Vec<std::ops::Range<usize>>,
    /// Each fixture's pose (its centre).
    fixture_frames: Vec<Frame>,
    /// Each crease's frame at its initial and final angles ([`end_frames`]), for [`Self::view`].
    ends: Vec<[Frame; 2]>,
    /// The panels' poses and boxes as [`Self::view`] computed them.
    posed: Posed,
    /// A view done with ([`Self::recycle`]): the next one is built in its buffers.
    spare: Option<View>,
    /// Each panel's key in the last view ([`Posed`]).
    keys: Vec<usize>,
    /// The work of a view: ten units per panel posed, two per corner boxed.
    view_units: u64,
    /// The tool body's solid (after the fixtures), centred on its own frame.
    tool_solid: usize,
    simplex: VoronoiSimplex,
    /// Narrow-phase queries made so far (separation tests and analytic table tests).
    pub queries: u64,
    /// Pair sweeps made (pair verdicts not answered by the pair cache).
    pub pair_sweeps: u64,
    /// The relevance caches (see `crate::relevance`); `None` sweeps every fold.
    pub cache: Option<Relevance>,
    /// The work spent, its budget and the progress hook (`Meter::unlimited` unless set): once
    /// it halts, every check returns at once with a meaningless verdict the caller discards.
    pub meter: Meter<'a>,
    /// Panels a fold check treats as absent (by bit, see `has`): none unless set. The
    /// aerial bound's relaxation plans one subtree with the rest of the carton removed.
    pub ignored: u128,
}

impl<'a> Checker<'a> {
    /// Builds the shapes of `carton` for `options`.
    ///
    /// # Errors
    /// Names the option that cannot be used (`contactTolerance`, `toleranceAngle`): out of its
    /// range, or a tolerance too large for the thinnest body, which is shrunk by half of it.
    pub fn new(carton: &'a Carton, options: CheckOptions) -> Result<Self, Error> {
        options.validate(carton)?;
        let too_thin = |body: &str| too_thin(options.contact_tolerance, body);
        let e = options.contact_tolerance * 0.5;
        let t = carton.thickness;
        if t <= 2.0 * e {
            return Err(too_thin("thickness"));
        }
        let mut solids = Vec::new();
        let mut panel_solids = Vec::with_capacity(carton.panels.len());
        for (i, panel) in carton.panels.iter().enumerate() {
            let first = solids.len();
            if panel.pieces.len() == 1 {
                let outline = shrink_outline(&panel.outline, e).ok_or_else(|| too_thin(&panel.id))?;
                solids.push(Solid::prism(&outline, prism_corners(carton, PanelId(i as u16)), e, t - e));
            } else {
                // A non-convex panel: one rigid body, a prism per convex piece. A piece narrower
                // than the tolerance (a sliver left by a drawing's 0.01 mm jog) can penetrate
                // nothing by more than the tolerance across its width, and is skipped.
                for piece in &panel.pieces {
                    let Some(outline) = shrink_outline(piece, e) else { continue };
                    let nominal =
                        piece.iter().map(|v| v.extend(0.0)).chain(piece.iter().map(|v| v.extend(t)));
                    solids.push(Solid::prism(&outline, nominal.collect(), e, t - e));
                }
                if solids.len() == first {
                    return Err(too_thin(&panel.id));
                }
            }
            panel_solids.push(first..solids.len());
        }
        let mut fixture_frames = Vec::new();
        for f in &carton.fixtures {
            let nominal = (f.max - f.min) * 0.5;
            if nominal.min_element() <= e {
                return Err(too_thin(&f.id));
            }
            solids.push(Solid::cuboid(nominal - e, nominal));
            fixture_frames
                .push(Frame { rotation: glam::DQuat::IDENTITY, translation: (f.max + f.min) * 0.5 });
        }
        let tool = carton.cell.as_ref().map(|c| c.tool.clone()).unwrap_or_default();
        let half = DVec3::from(tool.body_size) * 0.5;
        let tool_solid = solids.len();
        let corners: usize = solids.iter().map(|s| s.nominal.len()).sum();
        let posed = Posed::new(carton, &panel_solids);
        solids.push(Solid::cuboid(half - e, half));
        Ok(Self {
            carton,
            options,
            solids,
            panel_solids,
            fixture_frames,
            ends: end_frames(carton),
            posed,
            spare: None,
            keys: vec![0; carton.panels.len()],
            view_units: (10 * carton.panels.len() + 2 * corners) as u64,
            tool_solid,
            simplex: VoronoiSimplex::new(),
            queries: 0,
            pair_sweeps: 0,
            cache: None,
            meter: Meter::unlimited(),
            ignored: 0,
        })
    }

    /// The solids of a body (none for the table).
    fn solids_of(&self, b: Body) -> std::ops::Range<usize> {
        match b {
            Body::Panel(p) => self.panel_solids[p.index()].clone(),
            Body::Fixture(f) => {
                let k = self.tool_solid - self.carton.fixtures.len() + usize::from(f);
                k..k + 1
            }
            Body::Table => 0..0,
        }
    }

    fn frame_of(&self, b: Body, frames: &[Frame]) -> Frame {
        match b {
            Body::Panel(p) => frames[p.index()],
            Body::Fixture(f) => self.fixture_frames[usize::from(f)],
            Body::Table => Frame::IDENTITY,
        }
    }

    fn corners_at(&self, solid: usize, f: &Frame) -> Vec<DVec3> {
        self.solids[solid].corners.iter().map(|c| f.point(*c)).collect()
    }

    fn nominal_aabb(&self, solid: usize, f: &Frame) -> Aabb {
        // One rotation matrix for all the corners (a quaternion rotates each in twice the work).
        let m = glam::DMat3::from_quat(f.rotation);
        Aabb::of(self.solids[solid].nominal.iter().map(|c| m * *c + f.translation))
    }

    /// A plane separating shrunk solid `a` at `fa` (corners `ca`) from solid `b` at `fb`
    /// (corners `cb`), or `None` when they overlap: a penetration deeper than the tolerance.
    fn separate(
        &mut self,
        a: usize,
        fa: &Frame,
        ca: &[DVec3],
        b: usize,
        fb: &Frame,
        cb: &[DVec3],
    ) -> Option<Plane> {
        self.queries += 1;
        let corners = (ca.len() + cb.len()) as u64;
        // GJK: a dozen support points of each body at most, each a pass over its corners.
        if !self.meter.spend(12 * corners) {
            return Some(Plane { normal: DVec3::Z, level: 0.0 });
        }
        let rel = to_pose(&fa.inverse().then_local(fb));
        let (g1, g2) = (self.solids[a].support_map(), self.solids[b].support_map());
        // Start GJK from the direction between the bodies' corner centroids (in a's frame).
        let mean = |c: &[DVec3]| c.iter().copied().sum::<DVec3>() / c.len().max(1) as f64;
        let dir = fa.rotation.inverse() * (mean(cb) - mean(ca));
        let dir = dir.as_vec3().try_normalize().unwrap_or(Vec3::X);
        self.simplex.reset(CsoPoint::from_shapes(&rel, g1, g2, dir));
        let mut best: Option<(f64, Plane)> = None;
        let consider = |axis: DVec3, best: &mut Option<(f64, Plane)>| {
            let Some(axis) = axis.try_normalize() else { return };
            // One pass gives both directions: b beyond a along +axis, or along −axis.
            let ((alo, ahi), (blo, bhi)) = (extent(ca, axis), extent(cb, axis));
            for (gap, normal, level) in [(blo - ahi, axis, blo), (alo - bhi, -axis, -bhi)] {
                if gap > 0.0 && best.is_none_or(|(g, _)| gap > g) {
                    *best = Some((gap, Plane { normal, level }));
                }
            }
        };
        // GJK's direction is only a proposal (its sign convention is not relied on either).
        if let GJKResult::ClosestPoints(_, _, n1) =
            gjk::closest_points(&rel, g1, g2, f32::MAX, true, &mut self.simplex)
        {
            consider(fa.vector(n1.as_dvec3()), &mut best);
            if best.is_some_and(|(g, _)| g > GJK_TRUSTED_GAP) {
                return best.map(|(_, p)| p);
            }
        }
        // The separating-axis test: face normals of either body, then (only when no face
        // separates them clearly) edge-edge cross products.
        let (sa, sb) = (&self.solids[a], &self.solids[b]);
        for n in sa.normals.iter().map(|n| fa.vector(*n)).chain(sb.normals.iter().map(|n| fb.vector(*n))) {
            // Metered per axis: a 1,000-vertex prism has a thousand face normals.
            if !self.meter.spend(corners) {
                return Some(Plane { normal: DVec3::Z, level: 0.0 });
            }
            consider(n, &mut best);
        }
        if best.is_some_and(|(g, _)| g > GJK_TRUSTED_GAP) {
            return best.map(|(_, p)| p);
        }
        for x in sa.edges.iter().map(|e| fa.vector(*e)) {
            // Metered per edge of a: two 1,000-vertex panels take 10⁹ units here.
            if !self.meter.spend(sb.edges.len() as u64 * corners) {
                return Some(Plane { normal: DVec3::Z, level: 0.0 });
            }
            for y in sb.edges.iter().map(|e| fb.vector(*e)) {
                consider(x.cross(y), &mut best);
            }
        }
        best.map(|(_, p)| p)
    }

    /// Whether shrunk solid `a` at `fa` overlaps body `other` at `fb` (a penetration deeper than
    /// the tolerance).
    fn overlaps(&mut self, a: usize, fa: &Frame, other: Body, fb: &Frame) -> bool {
        if other == Body::Table {
            self.queries += 1;
            self.meter.spend(self.solids[a].nominal.len() as u64);
            let tol = self.options.contact_tolerance;
            return self.solids[a].nominal.iter().any(|c| fa.point(*c).z < -tol);
        }
        let ca = self.corners_at(a, fa);
        self.solids_of(other).any(|b| {
            let cb = self.corners_at(b, fb);
            self.separate(a, fa, &ca, b, fb, &cb).is_none()
        })
    }

    /// Whether panel `p` at `fp` overlaps body `other` at `fo`: any of its pieces does.
    fn panel_overlaps(&mut self, p: PanelId, fp: &Frame, other: Body, fo: &Frame) -> bool {
        self.panel_solids[p.index()].clone().any(|a| self.overlaps(a, fp, other, fo))
    }

    /// The bodies that the moving set of crease `c` can touch: static panels (not the crease's
    /// own parent for its child: that pair is hinged and limited by |θ| ≤ 180° instead),
    /// fixtures and the table.
    fn pairs(&self, c: CreaseId) -> Vec<(PanelId, Body)> {
        let carton = self.carton;
        let moved = carton.moved[c.index()];
        let crease = &carton.creases[c.index()];
        let mut pairs = Vec::new();
        for i in 0..carton.panels.len() {
            if !has(moved, i) {
                continue;
            }
            let mi = PanelId(i as u16);
            pairs.push((mi, Body::Table));
            for j in 0..carton.panels.len() {
                if has(moved, j) || (mi == crease.child && PanelId(j as u16) == crease.parent) {
                    continue;
                }
                pairs.push((mi, Body::Panel(PanelId(j as u16))));
            }
            for f in 0..carton.fixtures.len() {
                pairs.push((mi, Body::Fixture(f as u16)));
            }
        }
        pairs
    }

    /// The poses of the state where the creases in `folded` are folded and the nominal box of
    /// every panel and fixture solid in it: computed once, shared by every fold checked from it.
    pub fn view(&mut self, folded: u64) -> View {
        let carton = self.carton;
        self.meter.spend(self.view_units);
        let n = carton.panels.len();
        // A recycled view's buffers have the right lengths: every entry is written below.
        let spare = self.spare.take();
        let View { mut frames, mut boxes, mut panel_boxes, .. } =
            spare.unwrap_or_else(|| View::blank(n, self.tool_solid));
        // Parents first: each panel's pose is its parent's and its own crease's, so it is a
        // function of its path creases' states (its key), and the one computed last time is reused.
        for &p in &carton.order {
            let p = p.index();
            let parent = carton.panels[p].parent_crease.map(|c| {
                let parent = carton.creases[c.index()].parent.index();
                (parent, c, usize::from(folded & c.bit() != 0))
            });
            let slot = self.posed.slots[p];
            let key = match parent {
                Some((parent, _, end)) if slot.kept => {
                    self.keys[parent] | end << self.posed.slots[parent].depth
                }
                _ => 0,
            };
            self.keys[p] = key;
            let range = self.panel_solids[p].clone();
            let solids = range.len();
            if slot.kept && slot.known >> key & 1 != 0 {
                let pose = &self.posed.poses[slot.at as usize + key];
                (frames[p], panel_boxes[p]) = (pose.0, pose.1);
                if solids == 1 {
                    boxes[range.start] = pose.1;
                } else {
                    let from = slot.boxes_at as usize + key * solids;
                    boxes[range].copy_from_slice(&self.posed.boxes[from..from + solids]);
                }
                continue;
            }
            frames[p] = match parent {
                Some((parent, c, end)) => frames[parent].then_local(&self.ends[c.index()][end]),
                None => Frame::IDENTITY,
            };
            for s in range.clone() {
                boxes[s] = self.nominal_aabb(s, &frames[p]);
            }
            // A convex panel's one solid has the prism's corners; a cut panel's box is taken from
            // its outline, as the state's figures take it.
            panel_boxes[p] = if carton.panels[p].pieces.len() == 1 {
                boxes[range.start]
            } else {
                let t = carton.thickness;
                let outline = &carton.panels[p].outline;
                Aabb::of(
                    outline.iter().flat_map(|v| [v.extend(0.0), v.extend(t)]).map(|c| frames[p].point(c)),
                )
            };
            if slot.kept {
                let posed = &mut self.posed;
                posed.poses[slot.at as usize + key] = (frames[p], panel_boxes[p]);
                posed.slots[p].known |= 1 << key;
                if solids > 1 {
                    let from = slot.boxes_at as usize + key * solids;
                    posed.boxes[from..from + solids].copy_from_slice(&boxes[range]);
                }
            }
        }
        let first_fixture = self.tool_solid - carton.fixtures.len();
        for (f, fr) in self.fixture_frames.iter().enumerate() {
            boxes[first_fixture + f] = self.nominal_aabb(first_fixture + f, fr);
        }
        View { folded, frames, boxes, panel_boxes }
    }

    /// Takes back a view no longer needed, for the next [`Self::view`] to reuse its buffers.
    pub fn recycle(&mut self, view: View) {
        self.spare = Some(view);
    }

    /// Each crease's frame at its initial and at its final angle.
    #[must_use]
    pub fn end_frames(&self) -> &[[Frame; 2]] {
        &self.ends
    }

    /// CC(S, u): folds crease `c` from the state where the creases in `folded` are folded.
    ///
    /// # Errors
    /// Returns the first contact along the sweep.
    pub fn check_fold(&mut self, folded: u64, c: CreaseId) -> Result<(), FoldCollision> {
        let view = self.view(folded);
        let verdict = self.check_fold_in(&view, c);
        self.recycle(view);
        verdict
    }

    /// [`check_fold`](Self::check_fold) from the state `view` shows.
    ///
    /// # Errors
    /// Returns the first contact along the sweep.
    pub fn check_fold_in(&mut self, view: &View, c: CreaseId) -> Result<(), FoldCollision> {
        let carton = self.carton;
        let moved = carton.moved[c.index()];
        let movers = || -> Vec<Mover> {
            (0..carton.panels.len())
                .filter(|&p| has(moved, p))
                .map(|p| Mover::Panel(PanelId(p as u16)))
                .collect()
        };
        // The broad phase first, from cached cylinders where the moving panels stood the same.
        let tol = self.options.contact_tolerance;
        let cached = self.cache.as_ref().and_then(|r| r.cylinders(view.folded, c)).map(|cylinders| {
            (candidates(&self.panel_solids, moved | self.ignored, cylinders, view, tol), cylinders.len())
        });
        let (candidates, mut sweeps) = match cached {
            Some((candidates, n)) => {
                self.meter.spend((n * self.panel_solids.len()) as u64);
                (candidates, None)
            }
            None => {
                let turns = self.turns(view, c);
                let swept = self.sweeps(view, &turns, &movers());
                let cylinders: Vec<Aabb> = swept.iter().flatten().flatten().map(|s| s.cylinder).collect();
                self.meter.spend((cylinders.len() * self.panel_solids.len()) as u64);
                let found = candidates(&self.panel_solids, moved | self.ignored, &cylinders, view, tol);
                if self.meter.halted().is_none() {
                    if let Some(r) = self.cache.as_mut() {
                        r.keep_cylinders(view.folded, c, cylinders);
                    }
                }
                (found, Some((turns, swept)))
            }
        };
        if let Some(hit) = self.cache.as_mut().and_then(|r| r.fold(view.folded, c, candidates)) {
            return hit;
        }
        let (turns, swept) = match sweeps.take() {
            Some(ts) => ts,
            None => {
                let turns = self.turns(view, c);
                let swept = self.sweeps(view, &turns, &movers());
                (turns, swept)
            }
        };
        let verdict = match self.options.mode {
            CheckMode::Continuous => self.first_contact(view, c, &turns, &swept, candidates),
            CheckMode::Sampled { step_deg } => self.check_sampled(view, c, step_deg, candidates),
        };
        if self.meter.halted().is_none() {
            if let Some(r) = self.cache.as_mut() {
                r.keep_fold(view.folded, c, candidates, verdict);
            }
        }
        verdict
    }

    /// The rotations of crease `c`'s sweep from `view`'s state: one, or two when it passes 0°
    /// (the pivot changes side there).
    fn turns(&mut self, view: &View, c: CreaseId) -> Vec<Turn> {
        let carton = self.carton;
        let crease = &carton.creases[c.index()];
        let (a0, a1) = (crease.initial, crease.final_angle);
        let pieces: Vec<(f64, f64)> = if a0 * a1 < 0.0 { vec![(a0, 0.0), (0.0, a1)] } else { vec![(a0, a1)] };
        pieces
            .into_iter()
            .map(|(p0, p1)| {
                // The first turn starts in the state itself; a second one at 0°, posed anew.
                let frames = (p0 != a0).then(|| {
                    self.meter.spend(10 * carton.panels.len() as u64);
                    let mut angles = carton.angles(view.folded);
                    angles[c.index()] = p0;
                    poses(carton, &angles)
                });
                let axis = crease_axis(carton, c, if p0 != 0.0 { p0 } else { p1 });
                let parent = frames.as_deref().unwrap_or(&view.frames)[crease.parent.index()];
                Turn {
                    from: p0,
                    sign: (p1 - p0).signum(),
                    centre: parent.point(axis.point),
                    omega: parent.vector(axis.direction) * (p1 - p0).signum(),
                    limit: (p1 - p0).abs().to_radians(),
                    frames,
                }
            })
            .collect()
    }

    /// Every mover's solids placed at the start of every turn, with their swept cylinders:
    /// `[turn][mover][solid]`.
    fn sweeps(&mut self, view: &View, turns: &[Turn], movers: &[Mover]) -> Vec<Vec<Vec<Swept>>> {
        turns
            .iter()
            .map(|turn| {
                movers
                    .iter()
                    .map(|&m| {
                        let f0 = m.frame(turn.frames(view));
                        self.mover_solids(m).map(|s| self.swept(turn, s, f0)).collect()
                    })
                    .collect()
            })
            .collect()
    }

    /// Solid `solid` at `f0` and the cylinder it sweeps in `turn`.
    fn swept(&mut self, turn: &Turn, solid: usize, f0: Frame) -> Swept {
        self.meter.spend(5 * self.solids[solid].corners.len() as u64);
        let start = self.corners_at(solid, &f0);
        let (centre, omega) = (turn.centre, turn.omega);
        // A rotation about ω never changes a body's extent along ω ...
        let (lo, hi) = extent(&start, omega);
        // ... and keeps it inside a cylinder about the axis.
        let r_max = start
            .iter()
            .map(|p| (*p - centre).reject_from_normalized(omega).length())
            .fold(0.0, |m, r| if r > m { r } else { m });
        let (e0, e1) = (centre + omega * (lo - centre.dot(omega)), centre + omega * (hi - centre.dot(omega)));
        let spread =
            DVec3::from((DVec3::ONE - omega * omega).max(DVec3::ZERO).to_array().map(f64::sqrt)) * r_max;
        let cylinder = Aabb { min: e0.min(e1) - spread, max: e0.max(e1) + spread };
        Swept { solid, frame: f0, start, lo, hi, r_max, cylinder }
    }

    /// The continuous check's verdict: every pair's first contact over the whole sweep (from
    /// the pair cache when there is one), the earliest of them (the first pair on a tie).
    fn first_contact(
        &mut self,
        view: &View,
        c: CreaseId,
        turns: &[Turn],
        swept: &[Vec<Vec<Swept>>],
        candidates: u128,
    ) -> Result<(), FoldCollision> {
        let pairs = self.pairs(c);
        self.meter.spend((pairs.len() * turns.len()) as u64);
        let moved = self.carton.moved[c.index()];
        let mut first: Option<(Contact, PanelId, Body)> = None;
        for (m, other) in pairs {
            if let Body::Panel(o) = other {
                if !has(candidates, o.index()) {
                    continue;
                }
            }
            if self.meter.halted().is_some() {
                return Ok(());
            }
            // The mover's place among the moving panels (panel index order).
            let slot = (moved & (bit(m.index()) - 1)).count_ones() as usize;
            let contact = match self.cache.as_mut().and_then(|r| r.pair(view.folded, c, m, other)) {
                Some(v) => v,
                None => {
                    self.pair_sweeps += 1;
                    let v = self.pair_contact(view, turns, swept, slot, other);
                    if self.meter.halted().is_none() {
                        if let Some(r) = self.cache.as_mut() {
                            r.keep_pair(view.folded, c, m, other, v);
                        }
                    }
                    v
                }
            };
            if let Some(k) = contact {
                if first.is_none_or(|(f, _, _)| k.before(f)) {
                    first = Some((k, m, other));
                }
            }
        }
        match first {
            None => Ok(()),
            Some((k, moving, other)) => Err(FoldCollision {
                crease: c,
                moving,
                other,
                angle: turns[usize::from(k.turn)].angle(k.phi),
            }),
        }
    }

    /// The first contact of mover `slot` with body `other` over every turn of the sweep.
    fn pair_contact(
        &mut self,
        view: &View,
        turns: &[Turn],
        swept: &[Vec<Vec<Swept>>],
        slot: usize,
        other: Body,
    ) -> Option<Contact> {
        for (k, turn) in turns.iter().enumerate() {
            let fo = self.frame_of(other, turn.frames(view));
            let mut best: Option<f64> = None;
            for sw in &swept[k][slot] {
                let found = if other == Body::Table {
                    self.table_contact(&sw.frame, sw.solid, turn.centre, turn.omega, turn.limit)
                } else {
                    self.solids_of(other)
                        .filter_map(|o| self.sweep_pair(sw, o, &fo, &view.boxes[o], turn))
                        .min_by(f64::total_cmp)
                };
                if let Some(phi) = found {
                    if best.is_none_or(|b| phi < b) {
                        best = Some(phi);
                    }
                }
                if self.meter.halted().is_some() {
                    return None;
                }
            }
            if let Some(phi) = best {
                return Some(Contact { turn: k as u8, phi });
            }
        }
        None
    }

    fn check_sampled(
        &mut self,
        view: &View,
        c: CreaseId,
        step: f64,
        candidates: u128,
    ) -> Result<(), FoldCollision> {
        let carton = self.carton;
        let crease = &carton.creases[c.index()];
        let (a0, a1) = (crease.initial, crease.final_angle);
        // Panels outside every swept cylinder are outside every sampled pose's box too.
        let pairs: Vec<(PanelId, Body)> = self
            .pairs(c)
            .into_iter()
            .filter(|(_, other)| !matches!(other, Body::Panel(o) if !has(candidates, o.index())))
            .collect();
        let mut angles = carton.angles(view.folded);
        let span = (a1 - a0).abs();
        let dir = (a1 - a0).signum();
        let mut k = 1u32;
        loop {
            let offset = f64::from(k) * step;
            let a = if offset >= span { a1 } else { a0 + dir * offset };
            angles[c.index()] = a;
            // Posing a panel costs about ten corner projections.
            if !self.meter.spend(10 * carton.panels.len() as u64) {
                return Ok(());
            }
            let frames = poses(carton, &angles);
            for &(m, other) in &pairs {
                let fm = frames[m.index()];
                let fo = self.frame_of(other, &frames);
                for piece in self.panel_solids[m.index()].clone() {
                    if other != Body::Table {
                        let corners = self.solids[piece].nominal.len()
                            + self.solids_of(other).map(|o| self.solids[o].nominal.len()).sum::<usize>();
                        self.meter.spend(2 * corners as u64);
                        let box_m = self.nominal_aabb(piece, &fm);
                        if !self.solids_of(other).any(|o| box_m.overlaps(&self.nominal_aabb(o, &fo), 0.0)) {
                            continue;
                        }
                    }
                    if self.overlaps(piece, &fm, other, &fo) && self.meter.halted().is_none() {
                        return Err(FoldCollision { crease: c, moving: m, other, angle: a });
                    }
                }
            }
            if a == a1 {
                return Ok(());
            }
            k += 1;
        }
    }

    fn mover_solids(&self, m: Mover) -> std::ops::Range<usize> {
        match m {
            Mover::Panel(p) => self.panel_solids[p.index()].clone(),
            Mover::Tool { .. } => self.tool_solid..self.tool_solid + 1,
        }
    }

    /// Whether the tool body, held at `attach` (the body box's centre frame in panel `holder`'s
    /// local frame), stays clear of every body while crease `c` folds from the state `folded`.
    /// Bodies moving with the holder keep their place relative to the tool, so they are tested
    /// once, at the start.
    ///
    /// # Errors
    /// Returns the body the tool hits and the crease angle (degrees).
    pub fn check_tool(
        &mut self,
        folded: u64,
        c: CreaseId,
        holder: PanelId,
        attach: Frame,
    ) -> Result<(), (Body, f64)> {
        let carton = self.carton;
        let moved = carton.moved[c.index()];
        let tool = Mover::Tool { holder, attach };
        let view = self.view(folded);
        let at_start = tool.frame(&view.frames);
        let mut others = vec![Body::Table];
        for (j, fo) in view.frames.iter().copied().enumerate() {
            let other = Body::Panel(PanelId(j as u16));
            if !has(moved, j) {
                others.push(other);
            } else if j != holder.index() && self.overlaps(self.tool_solid, &at_start, other, &fo) {
                return Err((other, carton.creases[c.index()].initial));
            }
        }
        others.extend((0..carton.fixtures.len()).map(|f| Body::Fixture(f as u16)));
        let turns = self.turns(&view, c);
        let swept = self.sweeps(&view, &turns, &[tool]);
        self.meter.spend((others.len() * turns.len()) as u64);
        let mut first: Option<(Contact, Body)> = None;
        for other in others {
            if self.meter.halted().is_some() {
                return Ok(());
            }
            if let Some(k) = self.pair_contact(&view, &turns, &swept, 0, other) {
                if first.is_none_or(|(f, _)| k.before(f)) {
                    first = Some((k, other));
                }
            }
        }
        match first {
            None => Ok(()),
            Some((k, other)) => Err((other, turns[usize::from(k.turn)].angle(k.phi))),
        }
    }

    /// The first turn φ ∈ [0, limit] (radians) at which a nominal corner of solid `m` goes below
    /// −τ, in closed form.
    fn table_contact(
        &mut self,
        f0: &Frame,
        m: usize,
        centre: DVec3,
        omega: DVec3,
        limit: f64,
    ) -> Option<f64> {
        self.queries += 1;
        self.meter.spend(self.solids[m].nominal.len() as u64);
        let tol = self.options.contact_tolerance;
        self.solids[m]
            .nominal
            .iter()
            .filter_map(|c| Wave::of(f0.point(*c), centre, omega, -DVec3::Z).first_reach(tol, 0.0, limit))
            .min_by(f64::total_cmp)
    }

    /// Conservative advancement of the swept solid `sw` against static solid `o` (at `fo`, its
    /// nominal box `obox`) over the turn; the first turn angle of contact.
    ///
    /// Each step takes a separating plane and advances to the first turn at which a moving
    /// corner reaches it, in closed form; until then the plane keeps the pair apart.
    fn sweep_pair(&mut self, sw: &Swept, o: usize, fo: &Frame, obox: &Aabb, turn: &Turn) -> Option<f64> {
        let (centre, omega, limit) = (turn.centre, turn.omega, turn.limit);
        if !sw.cylinder.overlaps(obox, self.options.contact_tolerance) {
            return None;
        }
        self.meter.spend(5 * self.solids[o].corners.len() as u64);
        let fixed = self.corners_at(o, fo);
        let (olo, ohi) = extent(&fixed, omega);
        if sw.hi < olo || ohi < sw.lo {
            return None;
        }
        let (m, f0, fo, start, r_max) = (sw.solid, sw.frame, *fo, &sw.start, sw.r_max);
        let min_step = MIN_STEP_TRAVEL / r_max.max(1e-9);
        let (mut phi, mut safe) = (0.0f64, 0.0f64);
        let mut now = Vec::with_capacity(start.len());
        loop {
            // The corners turned, and each one's wave against the new plane.
            if !self.meter.spend(2 * start.len() as u64) {
                return None;
            }
            let turn = Frame::about_axis(centre, omega, phi);
            let fm = turn.then_local(&f0);
            now.clear();
            now.extend(start.iter().map(|p| turn.point(*p)));
            let plane = self.separate(m, &fm, &now, o, &fo, &fixed);
            if self.meter.halted().is_some() {
                return None;
            }
            let Some(plane) = plane else {
                return Some(self.refine(start, &f0, m, o, &fo, &fixed, centre, omega, safe, phi));
            };
            if phi >= limit {
                return None;
            }
            safe = phi;
            let next = start
                .iter()
                .filter_map(|p| {
                    Wave::of(*p, centre, omega, plane.normal).first_reach(plane.level, phi, limit)
                })
                .min_by(f64::total_cmp)?;
            phi = next.max(phi + min_step).min(limit);
        }
    }

    /// Bisects the first overlap between a separated turn `lo` and an overlapping turn `hi`.
    #[allow(clippy::too_many_arguments)]
    fn refine(
        &mut self,
        start: &[DVec3],
        f0: &Frame,
        m: usize,
        o: usize,
        fo: &Frame,
        fixed: &[DVec3],
        centre: DVec3,
        omega: DVec3,
        lo: f64,
        hi: f64,
    ) -> f64 {
        let (mut lo, mut hi) = (lo, hi);
        if hi == 0.0 {
            return 0.0;
        }
        let mut now = Vec::with_capacity(start.len());
        while hi - lo > 1e-7 {
            if !self.meter.spend(start.len() as u64) {
                return hi;
            }
            let mid = 0.5 * (lo + hi);
            let turn = Frame::about_axis(centre, omega, mid);
            now.clear();
            now.extend(start.iter().map(|p| turn.point(*p)));
            if self.separate(m, &turn.then_local(f0), &now, o, fo, fixed).is_none() {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// The pairs that penetrate deeper than the tolerance in the state `angles_deg`, as
    /// [`collisions`](Self::collisions) finds them, each with how deep (mm): the nominal prisms'
    /// minimum translation distance, exact by the separating-axis test over their face normals
    /// and edge cross products (for a non-convex panel, the deepest of its convex pieces).
    pub fn penetrations(&mut self, angles_deg: &[f64]) -> Vec<(PanelId, Body, f64)> {
        let frames = poses(self.carton, angles_deg);
        let pairs = self.collisions_at(&frames);
        pairs.into_iter().map(|(a, b)| (a, b, self.depth(&frames, a, b))).collect()
    }

    /// How deep panel `a` penetrates body `b` with the bodies at `frames` (see
    /// [`penetrations`](Self::penetrations)).
    fn depth(&mut self, frames: &[Frame], a: PanelId, b: Body) -> f64 {
        let fa = frames[a.index()];
        let nominal = |solid: usize, f: &Frame| -> Vec<DVec3> {
            self.solids[solid].nominal.iter().map(|c| f.point(*c)).collect()
        };
        let mut deepest = 0.0f64;
        for sa in self.panel_solids[a.index()].clone() {
            let ca = nominal(sa, &fa);
            if b == Body::Table {
                deepest = deepest.max(ca.iter().map(|c| -c.z).fold(0.0, f64::max));
                continue;
            }
            let fb = self.frame_of(b, frames);
            for sb in self.solids_of(b) {
                let cb = nominal(sb, &fb);
                let (x, y) = (&self.solids[sa], &self.solids[sb]);
                let axes_count = x.normals.len() + y.normals.len() + x.edges.len() * y.edges.len();
                if !self.meter.spend(axes_count as u64 * (ca.len() + cb.len()) as u64) {
                    return deepest;
                }
                let mut axes: Vec<DVec3> = x.normals.iter().map(|n| fa.vector(*n)).collect();
                axes.extend(y.normals.iter().map(|n| fb.vector(*n)));
                for ea in x.edges.iter().map(|e| fa.vector(*e)) {
                    for eb in y.edges.iter().map(|e| fb.vector(*e)) {
                        axes.extend(ea.cross(eb).try_normalize());
                    }
                }
                let depth = axes
                    .iter()
                    .map(|&n| {
                        let ((alo, ahi), (blo, bhi)) = (extent(&ca, n), extent(&cb, n));
                        (ahi - blo).min(bhi - alo)
                    })
                    .fold(f64::INFINITY, f64::min);
                deepest = deepest.max(depth.max(0.0));
            }
        }
        deepest
    }

    /// The pairs of bodies that penetrate deeper than the tolerance in the state `angles_deg`
    /// (panels joined by a crease are hinged and not tested against each other).
    pub fn collisions(&mut self, angles_deg: &[f64]) -> Vec<(Body, Body)> {
        let frames = poses(self.carton, angles_deg);
        self.collisions_at(&frames).into_iter().map(|(a, b)| (Body::Panel(a), b)).collect()
    }

    /// [`collisions`](Self::collisions) with the bodies at `frames`.
    fn collisions_at(&mut self, frames: &[Frame]) -> Vec<(PanelId, Body)> {
        let carton = self.carton;
        let hinged = |i: usize, j: usize| {
            carton.creases.iter().any(|c| {
                (c.parent.index() == i && c.child.index() == j)
                    || (c.parent.index() == j && c.child.index() == i)
            })
        };
        // Each body's nominal box: two bodies whose boxes are apart do not overlap (the
        // separating-axis test would find them apart), so they are not queried.
        let boxes: Vec<Aabb> = (0..carton.panels.len())
            .map(|p| {
                let solids = self.panel_solids[p].clone();
                Aabb::of(solids.map(|s| self.nominal_aabb(s, &frames[p])).flat_map(|b| [b.min, b.max]))
            })
            .collect();
        let mut out = Vec::new();
        for i in 0..carton.panels.len() {
            let fi = frames[i];
            let others: Vec<Body> = std::iter::once(Body::Table)
                .chain(
                    (i + 1..carton.panels.len())
                        .filter(|&j| !hinged(i, j) && boxes[i].overlaps(&boxes[j], 0.0))
                        .map(|j| Body::Panel(PanelId(j as u16))),
                )
                .chain((0..carton.fixtures.len()).map(|f| Body::Fixture(f as u16)))
                .collect();
            for other in others {
                let fo = self.frame_of(other, frames);
                if self.panel_overlaps(PanelId(i as u16), &fi, other, &fo) {
                    out.push((PanelId(i as u16), other));
                }
            }
        }
        out
    }
}

/// The broad phase of a fold: the static panels (those not in `skip`: the moving and the ignored
/// ones) with a solid whose box
/// in `view` meets one of the moving solids' swept `cylinders`, as a bit mask over panels. No
/// other panel can be touched.
// On wasm32 with SIMD, so that the box tests inline (see `Aabb::overlaps`).
#[cfg_attr(target_arch = "wasm32", target_feature(enable = "simd128"))]
fn candidates(
    panel_solids: &[std::ops::Range<usize>],
    skip: u128,
    cylinders: &[Aabb],
    view: &View,
    tol: f64,
) -> u128 {
    let all = Aabb::of(cylinders.iter().flat_map(|c| [c.min, c.max]));
    let mut out = 0u128;
    for (p, range) in panel_solids.iter().enumerate() {
        // A panel's box holds its solids' boxes; the cylinders' box holds the cylinders.
        if has(skip, p) || !all.overlaps(&view.panel_boxes[p], tol) {
            continue;
        }
        let boxes = &view.boxes[range.clone()];
        if cylinders.iter().any(|c| boxes.iter().any(|b| c.overlaps(b, tol))) {
            out |= bit(p);
        }
    }
    out
}

/// Whether panel `p` is in the panel set `mask`. On wasm32 a shift of a `u128` by a variable
/// count is a call into compiler-builtins; one of its `u64` halves shifts in one instruction.
#[inline]
pub(crate) fn has(mask: u128, p: usize) -> bool {
    let half = if p < 64 { mask as u64 } else { (mask >> 64) as u64 };
    (half >> (p & 63)) & 1 != 0
}

/// The panel set holding only `p` (see [`has`]).
#[inline]
pub(crate) fn bit(p: usize) -> u128 {
    let one = u128::from(1u64 << (p & 63));
    if p < 64 {
        one
    } else {
        one << 64
    }
}

/// The extent of `points` along unit `d`.
#[cfg(not(target_arch = "wasm32"))]
fn extent(points: &[DVec3], d: DVec3) -> (f64, f64) {
    // The wasm32 version's comparisons (`pmin`, `pmax`), so that both builds find the same
    // extents, NaNs and signed zeros alike.
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in points {
        let x = p.dot(d);
        if x < lo {
            lo = x;
        }
        if x > hi {
            hi = x;
        }
    }
    (lo, hi)
}

/// [`extent`] on wasm32, with the same comparisons. The scalar loop (once per corner and axis:
/// the separating-axis test's inner loop) took about twice its native time in V8; SIMD's
/// `pmin` and `pmax` are its comparisons (`b < a ? b : a` and `a < b ? b : a`, NaNs and signed
/// zeros alike) as one instruction each, used on one lane. Measured in node: the corpus hex box
/// (its overlaps' depths) plans in 0.43 ms instead of 0.64.
#[cfg(target_arch = "wasm32")]
#[target_feature(enable = "simd128")]
fn extent(points: &[DVec3], d: DVec3) -> (f64, f64) {
    use core::arch::wasm32::{f64x2_extract_lane, f64x2_pmax, f64x2_pmin, f64x2_splat};
    let (mut lo, mut hi) = (f64x2_splat(f64::INFINITY), f64x2_splat(f64::NEG_INFINITY));
    for p in points {
        let x = f64x2_splat(p.dot(d));
        lo = f64x2_pmin(lo, x);
        hi = f64x2_pmax(hi, x);
    }
    (f64x2_extract_lane::<0>(lo), f64x2_extract_lane::<0>(hi))
}

/// A corner's height above a fixed plane while it turns about an axis: K + A cos φ + B sin φ.
#[derive(Clone, Copy, Debug)]
struct Wave {
    k: f64,
    a: f64,
    b: f64,
}

impl Wave {
    /// The height along unit `n` of `point` turned by φ about the axis (`centre`, unit `omega`)
    /// (Rodrigues: r cos φ + (ω × r) sin φ + ω (ω · r)(1 − cos φ)).
    fn of(point: DVec3, centre: DVec3, omega: DVec3, n: DVec3) -> Self {
        let r = point - centre;
        let along = omega.dot(r) * omega.dot(n);
        Wave { k: centre.dot(n) + along, a: r.dot(n) - along, b: omega.cross(r).dot(n) }
    }

    /// The first φ in [from, to] at which the height reaches `level`.
    fn first_reach(self, level: f64, from: f64, to: f64) -> Option<f64> {
        let amplitude = (self.a * self.a + self.b * self.b).sqrt();
        if self.k + amplitude < level {
            return None;
        }
        if self.k - amplitude >= level {
            return Some(from);
        }
        // The height is at least `level` on the arc [ψ − α, ψ + α] (mod 2π).
        let psi = libm::atan2(self.b, self.a);
        let alpha = libm::acos(((level - self.k) / amplitude).clamp(-1.0, 1.0));
        // from ∈ [0, 2π], ψ ∈ [−π, π], α ∈ [0, π]: a few turns at most, and no fmod (which is a
        // slow software routine on wasm32).
        let mut into = from - (psi - alpha);
        while into < 0.0 {
            into += std::f64::consts::TAU;
        }
        while into >= std::f64::consts::TAU {
            into -= std::f64::consts::TAU;
        }
        if into <= 2.0 * alpha {
            return Some(from);
        }
        let enter = from + (std::f64::consts::TAU - into);
        (enter <= to).then_some(enter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shrinking_a_square_moves_every_edge_inwards() {
        let sq = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0), DVec2::new(0.0, 10.0)];
        let s = shrink_outline(&sq, 1.0).unwrap();
        assert!((s[0] - DVec2::new(1.0, 1.0)).length() < 1e-12);
        assert!((s[2] - DVec2::new(9.0, 9.0)).length() < 1e-12);
        assert!(shrink_outline(&sq, 6.0).is_none());
    }
}
