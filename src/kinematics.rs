//! The pose of every panel for a crease angle vector θ, and the paper's C, D and P.

use glam::{DVec2, DVec3};

use crate::model::{centroid, Carton, CreaseId, PanelId};

pub use crate::geometry::Frame;

/// A crease's rotation axis in its parent's local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// A point on the axis (mm).
    pub point: DVec3,
    /// The unit direction; a positive angle is a right-handed turn about it.
    pub direction: DVec3,
}

/// The axis crease `c` turns about when its angle has the sign of `angle_sign` (0 counts as
/// valley: both pivots give the same pose at 0°).
#[must_use]
pub fn crease_axis(carton: &Carton, c: CreaseId, angle_sign: f64) -> Axis {
    let crease = &carton.creases[c.index()];
    let z = if angle_sign >= 0.0 { carton.thickness } else { 0.0 };
    let d: DVec2 = (crease.end - crease.start).normalize();
    Axis { point: crease.start.extend(z), direction: d.extend(0.0) }
}

/// The child's pose relative to its parent at `angle_deg`.
#[must_use]
pub fn crease_frame(carton: &Carton, c: CreaseId, angle_deg: f64) -> Frame {
    if angle_deg == 0.0 {
        return Frame::IDENTITY;
    }
    let axis = crease_axis(carton, c, angle_deg);
    Frame::about_axis(axis.point, axis.direction, angle_deg.to_radians())
}

/// The pose of every panel (indexed like `carton.panels`) for crease angles `angles_deg`
/// (indexed like `carton.creases`).
#[must_use]
pub fn poses(carton: &Carton, angles_deg: &[f64]) -> Vec<Frame> {
    let mut out = vec![Frame::IDENTITY; carton.panels.len()];
    for &p in &carton.order {
        if let Some(c) = carton.panels[p.index()].parent_crease {
            let crease = &carton.creases[c.index()];
            let angle = angles_deg.get(c.index()).copied().unwrap_or(crease.initial);
            out[p.index()] = out[crease.parent.index()].then_local(&crease_frame(carton, c, angle));
        }
    }
    out
}

/// Each crease's local frame at its initial and at its final angle: a folded set's poses are
/// composed from these.
#[must_use]
pub fn end_frames(carton: &Carton) -> Vec<[Frame; 2]> {
    (0..carton.creases.len())
        .map(|i| {
            let (c, crease) = (CreaseId(i as u8), &carton.creases[i]);
            [crease_frame(carton, c, crease.initial), crease_frame(carton, c, crease.final_angle)]
        })
        .collect()
}

/// The corners of panel `p`'s prism in its local frame: the outline at z = 0, then at z = t.
#[must_use]
pub fn prism_corners(carton: &Carton, p: PanelId) -> Vec<DVec3> {
    let outline = &carton.panels[p.index()].outline;
    let t = carton.thickness;
    outline.iter().map(|v| v.extend(0.0)).chain(outline.iter().map(|v| v.extend(t))).collect()
}

/// The paper's connectivity matrix C: `c[i][j]` is 1 when panel i's motion moves panel j
/// (j lies in i's subtree, j ≠ i). The base's row marks every other panel: it carries them all.
#[must_use]
pub fn connectivity(carton: &Carton) -> Vec<Vec<u8>> {
    let n = carton.panels.len();
    let mut c = vec![vec![0u8; n]; n];
    for (j, panel) in carton.panels.iter().enumerate() {
        let mut at = panel.parent_crease;
        while let Some(k) = at {
            let parent = carton.creases[k.index()].parent;
            c[parent.index()][j] = 1;
            at = carton.panels[parent.index()].parent_crease;
        }
    }
    c
}

/// The paper's D: `[h, w, t]` per panel (mm). `w` is the panel's extent along the crease that
/// joins it to its parent and `h` its extent across it (how far it reaches from the crease); for
/// the base they are the outline's extents along y and x.
#[must_use]
pub fn dimensions(carton: &Carton) -> Vec<[f64; 3]> {
    carton
        .panels
        .iter()
        .map(|panel| {
            let along = match panel.parent_crease {
                Some(c) => {
                    let cr = &carton.creases[c.index()];
                    (cr.end - cr.start).normalize()
                }
                None => DVec2::X,
            };
            let across = along.perp();
            let extent = |d: DVec2| {
                let (lo, hi) =
                    panel.outline.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v.dot(d)), hi.max(v.dot(d)))
                    });
                hi - lo
            };
            [extent(across), extent(along), carton.thickness]
        })
        .collect()
}

/// The paper's P: the geometric centre of every panel's prism in the workbench frame (mm).
#[must_use]
pub fn centres(carton: &Carton, angles_deg: &[f64]) -> Vec<[f64; 3]> {
    let frames = poses(carton, angles_deg);
    carton
        .panels
        .iter()
        .zip(&frames)
        .map(|(panel, f)| {
            let c = centroid(&panel.outline).extend(carton.thickness * 0.5);
            f.point(c).to_array()
        })
        .collect()
}
