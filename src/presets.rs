//! Parametric carton blanks: `paper-tray` (the paper's case study), `tray` and `lidded-tray`.
//!
//! All three are drawn inside face up with the base at [0, L] × [0, W]. Walls of height H hang
//! off the base's edges; corner flaps hang off the front and back walls and fold inside the end
//! walls. Every piece leaves a clearance `G` = 1 mm to its neighbours in the folded box (real
//! blanks are drawn with such allowances), so the folded box is collision-free:
//!
//! - the front and back walls are `t + G` narrower than the base at each end, so their corner
//!   flaps, hinged on those ends, stand at x ∈ [G, t + G] inside the end walls (x ∈ [−t, 0]);
//! - corner flaps are `G` shorter than their wall at top and bottom;
//! - the lid is narrower again, so its side flaps hang just inside the corner flaps, and its
//!   depth stops the front tuck flap `G` short of the front wall.

use serde::{Deserialize, Serialize};

use crate::model::{CartonSpec, CreaseSpec, PanelSpec, CARTON_FORMAT};

/// Clearance between neighbouring pieces of the folded box (mm).
pub const CLEARANCE: f64 = 1.0;

/// A preset's size parameters (mm); `None` takes the preset's default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetParams {
    /// Inside length along x.
    #[serde(rename = "L", default, skip_serializing_if = "Option::is_none")]
    pub l: Option<f64>,
    /// Inside width along y.
    #[serde(rename = "W", default, skip_serializing_if = "Option::is_none")]
    pub w: Option<f64>,
    /// Wall height.
    #[serde(rename = "H", default, skip_serializing_if = "Option::is_none")]
    pub h: Option<f64>,
    /// Board thickness.
    #[serde(rename = "t", default, skip_serializing_if = "Option::is_none")]
    pub t: Option<f64>,
}

/// A preset's description and default sizes.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct PresetInfo {
    /// The preset's name.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// The number of creases.
    pub creases: usize,
    /// Default L, W, H, t (mm).
    pub defaults: [f64; 4],
}

/// A preset request that cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub struct PresetError {
    /// `name` or `params.L`, `params.W`, ...
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for PresetError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

impl std::error::Error for PresetError {}

const PRESETS: [PresetInfo; 3] = [
    PresetInfo {
        name: "paper-tray",
        description: "The paper's case study: an open box of 330 × 240 × 140 mm in 2 mm board; base, four walls, two corner flaps on the back wall and a liner folded 180° inside the front wall (7 creases)",
        creases: 7,
        defaults: [330.0, 240.0, 140.0, 2.0],
    },
    PresetInfo {
        name: "tray",
        description: "An open tray: base, four walls, and corner flaps on the front and back walls that fold inside the end walls (8 creases)",
        creases: 8,
        defaults: [300.0, 200.0, 80.0, 2.0],
    },
    PresetInfo {
        name: "lidded-tray",
        description: "The tray with a lid on the back wall, the lid's front tuck flap and its two side flaps (12 creases)",
        creases: 12,
        defaults: [300.0, 200.0, 80.0, 2.0],
    },
];

/// Every preset.
#[must_use]
pub fn presets() -> Vec<PresetInfo> {
    PRESETS.to_vec()
}

/// Builds preset `name` with `params`.
///
/// # Errors
/// Returns the unknown name or the parameter that cannot make a box.
pub fn preset(name: &str, params: &PresetParams) -> Result<CartonSpec, PresetError> {
    let info = PRESETS.iter().find(|p| p.name == name).ok_or_else(|| PresetError {
        path: "name".to_owned(),
        message: format!("unknown preset \"{name}\" (expected paper-tray, tray or lidded-tray)"),
    })?;
    let [dl, dw, dh, dt] = info.defaults;
    let size = Size {
        l: params.l.unwrap_or(dl),
        w: params.w.unwrap_or(dw),
        h: params.h.unwrap_or(dh),
        t: params.t.unwrap_or(dt),
    };
    size.validate()?;
    Ok(match name {
        "paper-tray" => paper_tray(size),
        "tray" => tray(size, false),
        _ => tray(size, true),
    })
}

#[derive(Clone, Copy, Debug)]
struct Size {
    l: f64,
    w: f64,
    h: f64,
    t: f64,
}

impl Size {
    fn validate(&self) -> Result<(), PresetError> {
        let bad = |p: &str, message: String| PresetError { path: format!("params.{p}"), message };
        for (p, v) in [("L", self.l), ("W", self.w), ("H", self.h), ("t", self.t)] {
            if !v.is_finite() || v <= 0.0 {
                return Err(bad(p, format!("{v} mm must be a positive number")));
            }
            if v > 5000.0 {
                return Err(bad(p, format!("{v} mm is beyond 5000 mm")));
            }
        }
        if self.t > 20.0 {
            return Err(bad("t", format!("{} mm board is beyond 20 mm", self.t)));
        }
        let least = 10.0 * (self.t + CLEARANCE);
        for (p, v) in [("L", self.l), ("W", self.w), ("H", self.h)] {
            if v < least {
                return Err(bad(
                    p,
                    format!("{v} mm is too small for {} mm board: at least {least} mm", self.t),
                ));
            }
        }
        Ok(())
    }
}

/// Collects panels and creases.
struct Blank {
    name: String,
    t: f64,
    panels: Vec<PanelSpec>,
    creases: Vec<CreaseSpec>,
}

impl Blank {
    fn new(name: String, t: f64) -> Self {
        let base = PanelSpec { id: "base".to_owned(), outline: Vec::new() };
        Self { name, t, panels: vec![base], creases: Vec::new() }
    }

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }

    /// Adds panel `id` = [x0, x1] × [y0, y1], hinged on `parent` along `line`.
    #[allow(clippy::too_many_arguments)]
    fn panel(
        &mut self,
        crease: &str,
        id: &str,
        parent: &str,
        rect: [f64; 4],
        line: [[f64; 2]; 2],
        angle: f64,
    ) {
        self.panels
            .push(PanelSpec { id: id.to_owned(), outline: Self::rect(rect[0], rect[1], rect[2], rect[3]) });
        self.creases.push(CreaseSpec {
            id: crease.to_owned(),
            parent: parent.to_owned(),
            child: id.to_owned(),
            line,
            initial: 0.0,
            final_angle: angle,
        });
    }

    fn finish(self) -> CartonSpec {
        CartonSpec {
            format: CARTON_FORMAT.to_owned(),
            name: self.name,
            thickness: self.t,
            base: "base".to_owned(),
            panels: self.panels,
            creases: self.creases,
            cell: None,
        }
    }
}

/// The base, the four walls and the back wall's corner flaps, shared by every preset.
/// `ids` names the creases front, left, back, right, back-left, back-right.
fn walls(b: &mut Blank, s: Size, front_full: bool, flap: f64, ids: [&str; 6]) {
    let (l, w, h, t, g) = (s.l, s.w, s.h, s.t, CLEARANCE);
    b.panels[0].outline = Blank::rect(0.0, 0.0, l, w);
    let (fx0, fx1) = if front_full { (0.0, l) } else { (t + g, l - t - g) };
    let (kx0, kx1) = (t + g, l - t - g);
    b.panel(ids[0], "front", "base", [fx0, -h, fx1, 0.0], [[fx0, 0.0], [fx1, 0.0]], 90.0);
    b.panel(ids[1], "left", "base", [-h, 0.0, 0.0, w], [[0.0, 0.0], [0.0, w]], 90.0);
    b.panel(ids[2], "back", "base", [kx0, w, kx1, w + h], [[kx0, w], [kx1, w]], 90.0);
    b.panel(ids[3], "right", "base", [l, 0.0, l + h, w], [[l, 0.0], [l, w]], 90.0);
    let (y0, y1) = (w + g, w + h - g);
    b.panel(ids[4], "back-left", "back", [kx0 - flap, y0, kx0, y1], [[kx0, y0], [kx0, y1]], 90.0);
    b.panel(ids[5], "back-right", "back", [kx1, y0, kx1 + flap, y1], [[kx1, y0], [kx1, y1]], 90.0);
}

/// The paper's case study. The paper shows its blank only as a figure; this is a plausible
/// 7-crease blank of its sizes (L × W × H = 330 × 240 × 140 mm, 2 mm board), base and lateral
/// structure only, top open. Creases are numbered like the paper's: 1 front wall, 2 left wall,
/// 3 back wall, 4 right wall, 5 and 6 the back wall's corner flaps (they tuck inside the end
/// walls), 7 the front wall's liner (folded 180° onto the front wall's inside).
fn paper_tray(s: Size) -> CartonSpec {
    let (l, h, g) = (s.l, s.h, CLEARANCE);
    let mut b = Blank::new(format!("paper-tray {}x{}x{}", s.l, s.w, s.h), s.t);
    let flap = (s.w / 3.0).min(0.8 * h);
    walls(&mut b, s, true, flap, ["1", "2", "3", "4", "5", "6"]);
    b.panel("7", "liner", "front", [g, -2.0 * h + g, l - g, -h], [[g, -h], [l - g, -h]], 180.0);
    b.finish()
}

/// The tray, and with `lid` the lidded tray.
fn tray(s: Size, lid: bool) -> CartonSpec {
    let (l, w, h, t, g) = (s.l, s.w, s.h, s.t, CLEARANCE);
    let name = if lid { "lidded-tray" } else { "tray" };
    let mut b = Blank::new(format!("{name} {}x{}x{}", s.l, s.w, s.h), t);
    let flap = (0.4 * w).min(0.8 * h);
    walls(&mut b, s, false, flap, ["front", "left", "back", "right", "back-left", "back-right"]);
    let (fx0, fx1) = (t + g, l - t - g);
    let (y0, y1) = (-h + g, -g);
    b.panel("front-left", "front-left", "front", [fx0 - flap, y0, fx0, y1], [[fx0, y0], [fx0, y1]], 90.0);
    b.panel("front-right", "front-right", "front", [fx1, y0, fx1 + flap, y1], [[fx1, y0], [fx1, y1]], 90.0);
    if lid {
        // The lid closes over the box from the back wall's top edge; its front edge stops
        // t + G short of the front wall so the tuck flap hangs inside it.
        let (lx0, lx1) = (2.0 * (t + g), l - 2.0 * (t + g));
        let depth = w - t - g;
        let (ly0, ly1) = (w + h, w + h + depth);
        let drop = (0.5 * h).min(40.0);
        let m = 2.0 * g;
        b.panel("lid", "lid", "back", [lx0, ly0, lx1, ly1], [[lx0, ly0], [lx1, ly0]], 90.0);
        b.panel(
            "tuck",
            "tuck",
            "lid",
            [lx0 + m, ly1, lx1 - m, ly1 + drop],
            [[lx0 + m, ly1], [lx1 - m, ly1]],
            90.0,
        );
        b.panel(
            "lid-left",
            "lid-left",
            "lid",
            [lx0 - drop, ly0 + m, lx0, ly1 - m],
            [[lx0, ly0 + m], [lx0, ly1 - m]],
            90.0,
        );
        b.panel(
            "lid-right",
            "lid-right",
            "lid",
            [lx1, ly0 + m, lx1 + drop, ly1 - m],
            [[lx1, ly0 + m], [lx1, ly1 - m]],
            90.0,
        );
    }
    b.finish()
}
