//! The paper's cell, placed for a blank.

use super::spec::{
    default_home, default_variant, CellSpec, DispenserSpec, FixtureSpec, MotionSpec, RobotSpec,
    StabilizerSpec, ToolSpec, WorkObjectSpec,
};
use crate::model::Carton;

/// The paper cell's cup plate: turned this far from square to the flange (degrees).
pub const PAPER_PLATE_TILT: f64 = 30.0;

/// How far the paper cell's robot base stands off the blank's high-x edge (mm).
pub const PAPER_ROBOT_GAP: f64 = 100.0;

/// The paper's cell for a carton's blank (spanning `lo`–`hi`, mm): two 20 mm aluminium
/// profiles along the blank's low-x and low-y edges meeting at the datum, a row of three
/// stabilizer cups above the low-x profile, the L-support dispenser beside the blank's high-x
/// edge, level with its high-y edge, and a CRB 15000-5/0.95 on the bench beside the blank's
/// high-x edge, [`PAPER_ROBOT_GAP`] clear of it, a quarter of the blank's y extent below its
/// middle, facing −x; its tool's cup plate is turned [`PAPER_PLATE_TILT`].
///
/// The placement and the plate are what `cartonfold suggest` found for paper-tray: with the
/// paper's straight tool, or the robot behind the high-y edge, no sequence of it is executable
/// as a motion; from here, with this plate, the three best of the paper's ranking are.
#[must_use]
pub fn paper_cell(carton: &Carton) -> CellSpec {
    let (lo, hi) = carton.extents();
    // As `motion::placements` computes its "+x side, shifted −25 %" placement.
    let (centre, half) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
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
            position: [centre.x + (half.x + PAPER_ROBOT_GAP), centre.y + -0.5 * half.y, 0.0],
            yaw: -180.0,
            home: default_home(),
        }),
        tool: Some(ToolSpec { plate_tilt: PAPER_PLATE_TILT, ..ToolSpec::default() }),
        work_object: Some(WorkObjectSpec { datum: [lo.x, lo.y] }),
        stabilizers,
        dispenser: Some(DispenserSpec { position: [hi.x + 120.0, hi.y, 40.0] }),
        motion: Some(MotionSpec::default()),
    }
}
