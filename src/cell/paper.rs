//! The paper's cell, placed for a blank.

use super::spec::{
    default_home, default_variant, CellSpec, DispenserSpec, FixtureSpec, MotionSpec, RobotSpec,
    StabilizerSpec, ToolSpec, WorkObjectSpec,
};
use crate::model::Carton;

/// The paper's cell for a carton's blank (spanning `lo`–`hi`, mm): two 20 mm aluminium
/// profiles along the blank's low-x and low-y edges meeting at the datum, a row of three
/// stabilizer cups above the low-x profile, the L-support dispenser beside the blank's high-x
/// edge, and a CRB 15000-5/0.95 on the bench behind the blank's high-y edge, 250 mm clear of
/// it, centred on the base panel's x, facing the blank (−y).
#[must_use]
pub fn paper_cell(carton: &Carton) -> CellSpec {
    let (lo, hi) = carton.extents();
    let base_centre = crate::model::centroid(&carton.panels[carton.base.index()].outline);
    let profile = 20.0;
    let fixtures = vec![
        FixtureSpec {
            id: "profile-x".to_owned(),
            min: [lo.x - profile, lo.y - profile, 0.0],
            max: [hi.x, lo.y - 0.5, profile],
        },
        FixtureSpec {
            id: "profile-y".to_owned(),
            min: [lo.x - profile, lo.y - profile, 0.0],
            max: [lo.x - 0.5, hi.y, profile],
        },
    ];
    let stabilizers = (0..3)
        .map(|k| {
            let x = lo.x + (hi.x - lo.x) * (0.25 + 0.25 * f64::from(k));
            StabilizerSpec { id: format!("stab{}", k + 1), position: [x, lo.y - profile * 0.5, profile] }
        })
        .collect();
    CellSpec {
        format: None,
        fixtures,
        robot: Some(RobotSpec {
            variant: default_variant(),
            position: [base_centre.x, hi.y + 250.0, 0.0],
            yaw: -90.0,
            home: default_home(),
        }),
        tool: Some(ToolSpec::default()),
        work_object: Some(WorkObjectSpec { datum: [lo.x, lo.y] }),
        stabilizers,
        dispenser: Some(DispenserSpec { position: [hi.x + 120.0, (lo.y + hi.y) * 0.5, 40.0] }),
        motion: Some(MotionSpec::default()),
    }
}
