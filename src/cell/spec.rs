//! The robot cell as written (`cell` in a carton, or a `cartonfold/cell@1` file) and as validated.

use glam::{DQuat, DVec2, DVec3};
use serde::Serialize;

use super::arm::{Variant, VARIANTS};
use crate::decimal::Num;
use crate::error::{Error, ErrorCode};
use crate::geometry::Frame;
use crate::json::{At, Fields, Json, JsonError, Read};

/// The format tag of a standalone cell file.
pub const CELL_FORMAT: &str = "cartonfold/cell@1";

/// A fixed obstacle: an axis-aligned box in the workbench frame (mm).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct FixtureSpec {
    /// The fixture's id, unique among panels and fixtures.
    pub id: String,
    /// The box's lowest corner.
    pub min: [f64; 3],
    /// The box's highest corner.
    pub max: [f64; 3],
}

/// The cell as written in JSON (all but the fixtures optional; defaults documented per field).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct CellSpec {
    /// `cartonfold/cell@1` in a standalone file; absent inside a carton.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    /// Fixed obstacles on the workbench.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub fixtures: Vec<FixtureSpec>,
    /// The robot; without one nothing is checked for reach.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<RobotSpec>,
    /// The suction tool (default: [`ToolSpec::default`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tool: Option<ToolSpec>,
    /// The work object (default: datum at the workbench origin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub work_object: Option<WorkObjectSpec>,
    /// Stabilizer suction cups on the bench, switched on while the robot folds.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub stabilizers: Vec<StabilizerSpec>,
    /// The L-support dispenser.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dispenser: Option<DispenserSpec>,
    /// Speeds, zones, offsets, signals.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
}

/// Where the robot stands.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct RobotSpec {
    /// One of [`VARIANTS`] (default `CRB 15000-5/0.95`).
    pub variant: String,
    /// The base origin in the workbench frame (mm).
    pub position: [f64; 3],
    /// The base's turn about z (degrees): the direction of the robot's +x on the bench.
    pub yaw: f64,
    /// The home joint angles (degrees).
    pub home: [f64; 6],
}

pub(crate) fn default_variant() -> String {
    VARIANTS[0].name.to_owned()
}

pub(crate) fn default_home() -> [f64; 6] {
    [0.0, -20.0, 20.0, 0.0, 90.0, 0.0]
}

/// The suction tool.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct ToolSpec {
    /// The TCP's distance from the flange along the tool axis (mm).
    pub tcp_length: f64,
    /// The tool's mass (kg).
    pub mass: f64,
    /// Two rows of cup centres in the tool's xy plane (mm).
    pub cup_rows: [Vec<[f64; 2]>; 2],
    /// Each cup's diameter at the board (mm); every cup must seal on the grasped panel.
    pub cup_diameter: f64,
    /// The tool body for collisions: a box of this size (mm, along tool x, y, z) ...
    pub body_size: [f64; 3],
    /// ... whose face nearest the work is this far behind the TCP (the cups' length, mm).
    pub body_standoff: f64,
    /// The cup plate's turn about the tool's x axis from square to the flange (degrees, 0–90;
    /// 0: a straight tool). An angled plate lets the wrist stay above a panel the cups hold
    /// upright. The TCP keeps `tcp_length` out along the flange axis; its z axis is the plate's
    /// normal.
    #[serde(default)]
    pub plate_tilt: f64,
}

impl ToolSpec {
    /// The TCP in the flange frame (tool0): `tcp_length` out along z, turned `plate_tilt` about x.
    #[must_use]
    pub fn tcp_in_flange(&self) -> Frame {
        Frame { rotation: self.tilt(), translation: DVec3::new(0.0, 0.0, self.tcp_length) }
    }

    /// The frame at a TCP `tcp` whose z axis is the flange axis: the straight tool's TCP, which
    /// the arm's kinematics solve for.
    #[must_use]
    pub fn straight(&self, tcp: &Frame) -> Frame {
        if self.plate_tilt == 0.0 {
            *tcp
        } else {
            Frame { rotation: tcp.rotation * self.tilt().inverse(), translation: tcp.translation }
        }
    }

    /// The plate's turn from the flange axis.
    fn tilt(&self) -> DQuat {
        if self.plate_tilt == 0.0 {
            DQuat::IDENTITY
        } else {
            crate::geometry::turn(DVec3::X, self.plate_tilt.to_radians())
        }
    }
}

impl Default for ToolSpec {
    fn default() -> Self {
        // Two rows of four 16 mm cups, 30 mm apart, on a 120 × 60 × 100 mm body, cups 15 mm long.
        let row = |y: f64| vec![[-45.0, y], [-15.0, y], [15.0, y], [45.0, y]];
        Self {
            tcp_length: 130.0,
            mass: 1.0,
            cup_rows: [row(-18.0), row(18.0)],
            cup_diameter: 16.0,
            body_size: [120.0, 60.0, 100.0],
            body_standoff: 15.0,
            plate_tilt: 0.0,
        }
    }
}

/// The work object: the bench frame and the blank datum (the corner of the two positioning
/// profiles the blank is pushed against).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct WorkObjectSpec {
    /// The datum in the workbench frame (mm).
    pub datum: [f64; 2],
}

/// A stabilizer suction cup on the bench.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct StabilizerSpec {
    /// Its id (also its output signal's suffix).
    pub id: String,
    /// The cup's lip in the workbench frame (mm).
    pub position: [f64; 3],
}

/// The L-support dispenser.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct DispenserSpec {
    /// The top support's pick point in the workbench frame (mm).
    pub position: [f64; 3],
}

/// Motion defaults.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
#[serde(rename_all = "camelCase")]
pub struct MotionSpec {
    /// Approach and retreat distance along the tool axis (mm).
    pub approach: f64,
    /// TCP speed in free moves (mm/s).
    pub travel_speed: f64,
    /// TCP speed while folding (mm/s).
    pub fold_speed: f64,
    /// Reorientation speed (°/s).
    pub orientation_speed: f64,
    /// Zone of free moves (`fine` or `z1` … `z200`).
    pub travel_zone: String,
    /// Zone of grasps and folds.
    pub fold_zone: String,
    /// Dwell after switching vacuum (s).
    pub dwell: f64,
    /// Output signal of the tool's vacuum.
    pub vacuum_signal: String,
    /// Input signal confirming vacuum.
    pub vacuum_ok_signal: String,
    /// Output signal of the stabilizer cups.
    pub stabilizer_signal: String,
}

impl Default for MotionSpec {
    fn default() -> Self {
        Self {
            approach: 60.0,
            travel_speed: 250.0,
            fold_speed: 100.0,
            orientation_speed: 90.0,
            travel_zone: "z10".to_owned(),
            fold_zone: "fine".to_owned(),
            dwell: 0.3,
            vacuum_signal: "doToolVacuum".to_owned(),
            vacuum_ok_signal: "diToolVacuumOk".to_owned(),
            stabilizer_signal: "doStabilizers".to_owned(),
        }
    }
}

impl Read for FixtureSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["id", "min", "max"])?;
        Ok(FixtureSpec { id: o.req("id")?, min: o.req("min")?, max: o.req("max")? })
    }
}

impl Read for CellSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let names =
            ["format", "fixtures", "robot", "tool", "workObject", "stabilizers", "dispenser", "motion"];
        let o = Fields::new(v, at, &names)?;
        Ok(CellSpec {
            format: o.opt("format")?,
            fixtures: o.or_default("fixtures")?,
            robot: o.opt("robot")?,
            tool: o.opt("tool")?,
            work_object: o.opt("workObject")?,
            stabilizers: o.or_default("stabilizers")?,
            dispenser: o.opt("dispenser")?,
            motion: o.opt("motion")?,
        })
    }
}

impl Read for RobotSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["variant", "position", "yaw", "home"])?;
        Ok(RobotSpec {
            variant: o.or("variant", default_variant())?,
            position: o.req("position")?,
            yaw: o.or_default("yaw")?,
            home: o.or("home", default_home())?,
        })
    }
}

impl Read for ToolSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(
            v,
            at,
            &["tcpLength", "mass", "cupRows", "cupDiameter", "bodySize", "bodyStandoff", "plateTilt"],
        )?;
        Ok(ToolSpec {
            tcp_length: o.req("tcpLength")?,
            mass: o.req("mass")?,
            cup_rows: o.req("cupRows")?,
            cup_diameter: o.opt("cupDiameter")?.unwrap_or(16.0),
            body_size: o.req("bodySize")?,
            body_standoff: o.req("bodyStandoff")?,
            plate_tilt: o.opt("plateTilt")?.unwrap_or(0.0),
        })
    }
}

impl Read for WorkObjectSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["datum"])?;
        Ok(WorkObjectSpec { datum: o.req("datum")? })
    }
}

impl Read for StabilizerSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["id", "position"])?;
        Ok(StabilizerSpec { id: o.req("id")?, position: o.req("position")? })
    }
}

impl Read for DispenserSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["position"])?;
        Ok(DispenserSpec { position: o.req("position")? })
    }
}

/// Every field optional: a missing one takes [`MotionSpec::default`]'s.
impl Read for MotionSpec {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let names = [
            "approach",
            "travelSpeed",
            "foldSpeed",
            "orientationSpeed",
            "travelZone",
            "foldZone",
            "dwell",
            "vacuumSignal",
            "vacuumOkSignal",
            "stabilizerSignal",
        ];
        let o = Fields::new(v, at, &names)?;
        let d = MotionSpec::default();
        Ok(MotionSpec {
            approach: o.or("approach", d.approach)?,
            travel_speed: o.or("travelSpeed", d.travel_speed)?,
            fold_speed: o.or("foldSpeed", d.fold_speed)?,
            orientation_speed: o.or("orientationSpeed", d.orientation_speed)?,
            travel_zone: o.or("travelZone", d.travel_zone.clone())?,
            fold_zone: o.or("foldZone", d.fold_zone.clone())?,
            dwell: o.or("dwell", d.dwell)?,
            vacuum_signal: o.or("vacuumSignal", d.vacuum_signal.clone())?,
            vacuum_ok_signal: o.or("vacuumOkSignal", d.vacuum_ok_signal.clone())?,
            stabilizer_signal: o.or("stabilizerSignal", d.stabilizer_signal.clone())?,
        })
    }
}

/// A validated robot placement.
#[derive(Clone, Debug)]
pub struct Robot {
    /// The variant.
    pub variant: Variant,
    /// The base frame in the workbench frame.
    pub base: Frame,
    /// Home joint angles (degrees).
    pub home: [f64; 6],
}

/// A validated cell (the fixtures live on the carton).
#[derive(Clone, Debug)]
pub struct Cell {
    /// The robot, when reach is to be checked.
    pub robot: Option<Robot>,
    /// The tool.
    pub tool: ToolSpec,
    /// The blank datum (mm).
    pub datum: DVec2,
    /// Stabilizer cups.
    pub stabilizers: Vec<StabilizerSpec>,
    /// The dispenser's pick point.
    pub dispenser: Option<DVec3>,
    /// Motion defaults.
    pub motion: MotionSpec,
}

fn finite(v: f64, path: &str) -> Result<f64, Error> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::new(ErrorCode::NotFinite, path.to_owned(), format!("{} is not a finite number", Num(v))))
    }
}

fn within(v: f64, lo: f64, hi: f64, path: &str, unit: &str) -> Result<f64, Error> {
    finite(v, path)?;
    if v < lo || v > hi {
        return Err(Error::new(
            ErrorCode::OutOfRange,
            path.to_owned(),
            format!("{} {unit} must be in [{}, {}]", Num(v), Num(lo), Num(hi)),
        ));
    }
    Ok(v)
}

fn point3(p: [f64; 3], path: &str) -> Result<DVec3, Error> {
    for (k, v) in p.iter().enumerate() {
        within(*v, -100_000.0, 100_000.0, &format!("{path}[{k}]"), "mm")?;
    }
    Ok(DVec3::from(p))
}

/// RAPID's predefined `zonedata` (a module may only name these without declaring its own).
pub const ZONES: [&str; 15] = [
    "fine", "z0", "z1", "z5", "z10", "z15", "z20", "z30", "z40", "z50", "z60", "z80", "z100", "z150", "z200",
];

fn zone(z: &str, path: &str) -> Result<(), Error> {
    if ZONES.contains(&z) {
        Ok(())
    } else {
        Err(Error::new(
            ErrorCode::OutOfRange,
            path.to_owned(),
            format!("\"{z}\" is not one of RAPID's predefined zones ({})", ZONES.join(", ")),
        ))
    }
}

fn signal(s: &str, path: &str) -> Result<(), Error> {
    let ok = !s.is_empty()
        && s.len() <= 32
        && s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(())
    } else {
        Err(Error::new(ErrorCode::BadId, path.to_owned(), format!("\"{s}\" is not a RAPID signal name")))
    }
}

impl CellSpec {
    /// Validates the cell (paths start with `prefix`, e.g. `cell`). `base_top` is the height of
    /// the base panel's top face: a robot standing inside the carton's footprint is refused.
    ///
    /// # Errors
    /// Names the first offending field.
    pub fn validate(&self, prefix: &str, blank: Option<(DVec2, DVec2)>) -> Result<Cell, Error> {
        let at = |f: &str| format!("{prefix}.{f}");
        if let Some(f) = &self.format {
            if f != CELL_FORMAT {
                return Err(Error::new(
                    ErrorCode::Format,
                    at("format"),
                    format!("expected \"{CELL_FORMAT}\", found \"{f}\""),
                ));
            }
        }
        let robot = match &self.robot {
            None => None,
            Some(r) => {
                let variant = *VARIANTS.iter().find(|v| v.name == r.variant).ok_or_else(|| {
                    let names: Vec<&str> = VARIANTS.iter().map(|v| v.name).collect();
                    Error::new(
                        ErrorCode::UnknownId,
                        at("robot.variant"),
                        format!("unknown variant \"{}\" (expected one of {})", r.variant, names.join(", ")),
                    )
                })?;
                let position = point3(r.position, &at("robot.position"))?;
                let yaw = within(r.yaw, -360.0, 360.0, &at("robot.yaw"), "°")?;
                for (k, j) in r.home.iter().enumerate() {
                    within(*j, -360.0, 360.0, &at(&format!("robot.home[{k}]")), "°")?;
                }
                if let Some((lo, hi)) = blank {
                    let inside =
                        position.x > lo.x && position.x < hi.x && position.y > lo.y && position.y < hi.y;
                    if inside && position.z < 50.0 {
                        return Err(Error::new(
                            ErrorCode::OutOfRange,
                            at("robot.position"),
                            "the robot's base stands inside the blank on the table".to_owned(),
                        ));
                    }
                }
                let rotation = crate::geometry::turn(DVec3::Z, yaw.to_radians());
                Some(Robot { variant, base: Frame { rotation, translation: position }, home: r.home })
            }
        };
        let tool = self.tool.clone().unwrap_or_default();
        within(tool.tcp_length, 0.0, 1000.0, &at("tool.tcpLength"), "mm")?;
        within(tool.mass, 0.0, 12.0, &at("tool.mass"), "kg")?;
        within(tool.body_standoff, 0.0, 500.0, &at("tool.bodyStandoff"), "mm")?;
        within(tool.cup_diameter, 1.0, 200.0, &at("tool.cupDiameter"), "mm")?;
        within(tool.plate_tilt, 0.0, 90.0, &at("tool.plateTilt"), "°")?;
        for (k, v) in tool.body_size.iter().enumerate() {
            within(*v, 1.0, 1000.0, &at(&format!("tool.bodySize[{k}]")), "mm")?;
        }
        for (r, row) in tool.cup_rows.iter().enumerate() {
            if row.is_empty() {
                return Err(Error::new(
                    ErrorCode::Degenerate,
                    at(&format!("tool.cupRows[{r}]")),
                    "a row needs a cup".to_owned(),
                ));
            }
            for (k, c) in row.iter().enumerate() {
                for (i, v) in c.iter().enumerate() {
                    within(*v, -500.0, 500.0, &at(&format!("tool.cupRows[{r}][{k}][{i}]")), "mm")?;
                }
            }
        }
        let datum = match &self.work_object {
            Some(w) => {
                let d = point3([w.datum[0], w.datum[1], 0.0], &at("workObject.datum"))?;
                d.truncate()
            }
            None => DVec2::ZERO,
        };
        // Which ids an earlier stabilizer already has: by sorting (ids, then places), not a hash
        // set (the planner module holds no other string hash map).
        let ids = &self.stabilizers;
        let order = crate::sort::sort_order(ids.len(), &|a, b| ids[a].id.cmp(&ids[b].id).then(a.cmp(&b)));
        let mut repeated = vec![false; ids.len()];
        for w in order.windows(2) {
            if ids[w[0]].id == ids[w[1]].id {
                repeated[w[1]] = true;
            }
        }
        for (i, s) in self.stabilizers.iter().enumerate() {
            signal(&s.id, &at(&format!("stabilizers[{i}].id")))?;
            if repeated[i] {
                return Err(Error::new(
                    ErrorCode::BadId,
                    at(&format!("stabilizers[{i}].id")),
                    format!("id \"{}\" is used twice", s.id),
                ));
            }
            point3(s.position, &at(&format!("stabilizers[{i}].position")))?;
        }
        let dispenser = match &self.dispenser {
            Some(d) => Some(point3(d.position, &at("dispenser.position"))?),
            None => None,
        };
        let motion = self.motion.clone().unwrap_or_default();
        within(motion.approach, 0.0, 500.0, &at("motion.approach"), "mm")?;
        within(motion.travel_speed, 1.0, 2200.0, &at("motion.travelSpeed"), "mm/s")?;
        within(motion.fold_speed, 1.0, 2200.0, &at("motion.foldSpeed"), "mm/s")?;
        within(motion.orientation_speed, 1.0, 500.0, &at("motion.orientationSpeed"), "°/s")?;
        within(motion.dwell, 0.0, 60.0, &at("motion.dwell"), "s")?;
        zone(&motion.travel_zone, &at("motion.travelZone"))?;
        zone(&motion.fold_zone, &at("motion.foldZone"))?;
        signal(&motion.vacuum_signal, &at("motion.vacuumSignal"))?;
        signal(&motion.vacuum_ok_signal, &at("motion.vacuumOkSignal"))?;
        signal(&motion.stabilizer_signal, &at("motion.stabilizerSignal"))?;
        Ok(Cell { robot, tool, datum, stabilizers: self.stabilizers.clone(), dispenser, motion })
    }
}
