//! The paper's per-state and per-fold costs (Eq. 10–15).

use crate::kinematics::Frame;
use crate::model::{Carton, CreaseId, PanelId};

/// A corner within this height (mm) of the table rests on it.
pub const ON_TABLE: f64 = 0.01;

/// The bounding-box figures of one state S_t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateMetrics {
    /// V(S_t): volume of the workbench-axis-aligned box around all panels, thickness included
    /// (mm³, Eq. 10).
    pub volume: f64,
    /// MaxDim(S_t): the box's longest side (mm, Eq. 12).
    pub max_dim: f64,
}

impl StateMetrics {
    /// The figures of the box from `lo` to `hi`.
    #[must_use]
    pub fn of_box(lo: glam::DVec3, hi: glam::DVec3) -> Self {
        let size = hi - lo;
        StateMetrics { volume: size.x * size.y * size.z, max_dim: size.max_element() }
    }
}

/// The bounding-box figures of the state whose panel poses are `frames`.
#[must_use]
pub fn metrics_of(carton: &Carton, frames: &[Frame]) -> StateMetrics {
    let mut lo = glam::DVec3::splat(f64::INFINITY);
    let mut hi = glam::DVec3::splat(f64::NEG_INFINITY);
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
    StateMetrics::of_box(lo, hi)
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
