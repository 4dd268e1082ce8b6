//! Parametric carton blanks: the paper's tray and a style library.

use serde::Serialize;

use crate::decimal::Num;
use crate::error::{Error, ErrorCode};
use crate::json::{At, Fields, Json, JsonError, Read};
use crate::model::{CartonSpec, CreaseSpec, PanelSpec, CARTON_FORMAT};

/// Clearance between neighbouring pieces of the folded box (mm).
pub const CLEARANCE: f64 = 1.0;

/// A preset's size parameters (mm); `None` takes the preset's default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
pub struct PresetParams {
    /// Inside length along x.
    #[serde(rename = "L", skip_serializing_if = "Option::is_none")]
    pub l: Option<f64>,
    /// Inside width along y.
    #[serde(rename = "W", skip_serializing_if = "Option::is_none")]
    pub w: Option<f64>,
    /// Wall height.
    #[serde(rename = "H", skip_serializing_if = "Option::is_none")]
    pub h: Option<f64>,
    /// Board thickness.
    #[serde(rename = "t", skip_serializing_if = "Option::is_none")]
    pub t: Option<f64>,
}

impl Read for PresetParams {
    fn read(v: &Json, at: &At) -> Result<Self, JsonError> {
        let o = Fields::new(v, at, &["L", "W", "H", "t"])?;
        Ok(PresetParams { l: o.opt("L")?, w: o.opt("W")?, h: o.opt("H")?, t: o.opt("t")? })
    }
}

/// A preset's description and default sizes.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(not(target_arch = "wasm32"), derive(schemars::JsonSchema))]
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

const PRESETS: [PresetInfo; 6] = [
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
    PresetInfo {
        name: "fefco-0201",
        description: "FEFCO 0201 regular slotted container, planned as the open blank: four body panels, the glue flap free on the last one, and eight end flaps (12 creases)",
        creases: 12,
        defaults: [300.0, 200.0, 150.0, 3.0],
    },
    PresetInfo {
        name: "fefco-0427",
        description: "FEFCO 0427 roll-end tuck-front mailer: base, front and back walls, side walls rolled over inward (double score, 180° in all) trapping four ears, lid and tuck flap (14 creases)",
        creases: 14,
        defaults: [250.0, 180.0, 80.0, 3.0],
    },
    PresetInfo {
        name: "telescope-tray",
        description: "One half of a telescope box (FEFCO 03xx): base, four walls, and four corner flaps on the end walls that fold inside the front and back walls (8 creases)",
        creases: 8,
        defaults: [300.0, 200.0, 60.0, 2.0],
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
pub fn preset(name: &str, params: &PresetParams) -> Result<CartonSpec, Error> {
    let info = PRESETS.iter().chain(&BENCH_CARTONS).find(|p| p.name == name).ok_or_else(|| {
        Error::new(
            ErrorCode::UnknownId,
            "name",
            format!(
                "unknown preset \"{name}\" (expected {})",
                PRESETS.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
            ),
        )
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
        "lidded-tray" => tray(size, true),
        "fefco-0201" => fefco_0201(size),
        "fefco-0427" => fefco_0427(size, false),
        "mailer" => fefco_0427(size, true),
        "square-box" => polygon_box(size, 4, name),
        "pentagon-box" => polygon_box(size, 5, name),
        "hex-box" => polygon_box(size, 6, name),
        "octagon-box" => polygon_box(size, 8, name),
        "shelf-display" => shelf_display(size),
        "header-display" => header_display(size),
        "twin-tray" => twin_tray(size),
        _ => telescope_tray(size),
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
    fn validate(&self) -> Result<(), Error> {
        let bad =
            |p: &str, message: String| Error::new(ErrorCode::OutOfRange, format!("params.{p}"), message);
        for (p, v) in [("L", self.l), ("W", self.w), ("H", self.h), ("t", self.t)] {
            if !v.is_finite() {
                let message = format!("{} mm must be a positive number", Num(v));
                return Err(Error::new(ErrorCode::NotFinite, format!("params.{p}"), message));
            }
            if v <= 0.0 {
                return Err(bad(p, format!("{} mm must be a positive number", Num(v))));
            }
            if v > 5000.0 {
                return Err(bad(p, format!("{} mm is beyond 5000 mm", Num(v))));
            }
        }
        if self.t > 20.0 {
            return Err(bad("t", format!("{} mm board is beyond 20 mm", Num(self.t))));
        }
        let least = 10.0 * (self.t + CLEARANCE);
        for (p, v) in [("L", self.l), ("W", self.w), ("H", self.h)] {
            if v < least {
                return Err(bad(
                    p,
                    format!(
                        "{} mm is too small for {} mm board: at least {} mm",
                        Num(v),
                        Num(self.t),
                        Num(least)
                    ),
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
    let mut b = Blank::new(format!("paper-tray {}x{}x{}", Num(s.l), Num(s.w), Num(s.h)), s.t);
    let flap = (s.w / 3.0).min(0.8 * h);
    walls(&mut b, s, true, flap, ["1", "2", "3", "4", "5", "6"]);
    b.panel("7", "liner", "front", [g, -2.0 * h + g, l - g, -h], [[g, -h], [l - g, -h]], 180.0);
    b.finish()
}

/// The tray, and with `lid` the lidded tray.
fn tray(s: Size, lid: bool) -> CartonSpec {
    let (l, w, h, t, g) = (s.l, s.w, s.h, s.t, CLEARANCE);
    let name = if lid { "lidded-tray" } else { "tray" };
    let mut b = Blank::new(format!("{name} {}x{}x{}", Num(s.l), Num(s.w), Num(s.h)), t);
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

/// FEFCO 0201, the regular slotted container, as the open blank: body panels A (L), B (W),
/// C (L, the base) and D (W) in a row along x, height H along y, and the glue flap on A's free
/// end. Glued, the body is a closed tube (a loop of creases, which a tree planner cannot fold);
/// open, the glue flap is a free flap that folds onto D's inside last of all, where glue would
/// hold it. Folded, the tube lies on C with its axis along y.
///
/// Board allowances, as real blanks have them: A is t + G shorter than C so the glue flap lands
/// inside D; the major flaps (on A and C, the L panels) hinge t + G further out than the minor
/// flaps (on B and D), so they close over the minors; flaps are W/2 − G deep (majors meet in the
/// middle with 2G to spare) and G narrower than their panel at each side (the slots).
fn fefco_0201(s: Size) -> CartonSpec {
    let (l, w, h, t, g) = (s.l, s.w, s.h, s.t, CLEARANCE);
    let mut b = Blank::new(format!("fefco-0201 {}x{}x{}", Num(s.l), Num(s.w), Num(s.h)), t);
    let glue = 30f64.min(0.4 * w);
    let depth = 0.5 * w - g;
    let up = t + g; // how much further the major flaps' creases sit
                    // x ranges: A | B | C | D, the glue flap left of A.
    let la = l - t - g;
    let (a0, a1) = (0.0, la);
    let (b0, b1) = (la, la + w);
    let (c0, c1) = (la + w, la + w + l);
    let (d0, d1) = (la + w + l, la + 2.0 * w + l);
    b.panels[0].outline = Blank::rect(c0, -up, c1, h + up);
    b.panel("B", "B", "base", [b0, 0.0, b1, h], [[b1, 0.0], [b1, h]], 90.0);
    b.panel("D", "D", "base", [d0, 0.0, d1, h], [[d0, 0.0], [d0, h]], 90.0);
    b.panel("A", "A", "B", [a0, -up, a1, h + up], [[a1, 0.0], [a1, h]], 90.0);
    b.panel("glue", "glue", "A", [-glue, g, 0.0, h - g], [[0.0, g], [0.0, h - g]], 90.0);
    for (panel, x0, x1, major) in
        [("base", c0, c1, true), ("B", b0, b1, false), ("D", d0, d1, false), ("A", a0, a1, true)]
    {
        let (x0, x1) = (x0 + g, x1 - g);
        let (top, bottom) = if major { (h + up, -up) } else { (h, 0.0) };
        let name = if panel == "base" { "C" } else { panel };
        b.panel(
            &format!("{name}-top"),
            &format!("{name}-top"),
            panel,
            [x0, top, x1, top + depth],
            [[x0, top], [x1, top]],
            90.0,
        );
        b.panel(
            &format!("{name}-bottom"),
            &format!("{name}-bottom"),
            panel,
            [x0, bottom - depth, x1, bottom],
            [[x0, bottom], [x1, bottom]],
            90.0,
        );
    }
    b.finish()
}

/// FEFCO 0427, the roll-end tuck-front mailer. The side walls roll over inward and trap the ears
/// of the front and back walls between their two layers. A single 180° crease would lay the inner
/// layer flat on the outer one (the pivot is on the inside face), leaving no room for an ear, so
/// the roll-over is a double score, as on real mailer blanks: outer wall, a top strip t + 2G wide,
/// inner wall, two 90° folds, 180° in all. The back wall is t + G taller than the others so the
/// lid closes over the strips; the lid stops short of the front wall so its tuck flap, folded first, swings
/// in behind it as the lid closes, and is narrower than the box so the tuck clears the inner walls.
fn fefco_0427(s: Size, dust: bool) -> CartonSpec {
    let (l, w, h, t, g) = (s.l, s.w, s.h, s.t, CLEARANCE);
    let name = if dust { "mailer" } else { "fefco-0427" };
    let mut b = Blank::new(format!("{name} {}x{}x{}", Num(s.l), Num(s.w), Num(s.h)), t);
    b.panels[0].outline = Blank::rect(0.0, 0.0, l, w);
    let strip = t + 2.0 * g;
    let inner = h - 2.0 * g;
    let ear = (0.4 * w).min(h);
    let hb = h + t + g;
    let (x0, x1) = (t + g, l - t - g);
    b.panel("front", "front", "base", [x0, -h, x1, 0.0], [[x0, 0.0], [x1, 0.0]], 90.0);
    b.panel("back", "back", "base", [x0, w, x1, w + hb], [[x0, w], [x1, w]], 90.0);
    b.panel("left", "left", "base", [-h, 0.0, 0.0, w], [[0.0, 0.0], [0.0, w]], 90.0);
    b.panel("right", "right", "base", [l, 0.0, l + h, w], [[l, 0.0], [l, w]], 90.0);
    b.panel("left-top", "left-top", "left", [-h - strip, 0.0, -h, w], [[-h, 0.0], [-h, w]], 90.0);
    b.panel(
        "right-top",
        "right-top",
        "right",
        [l + h, 0.0, l + h + strip, w],
        [[l + h, 0.0], [l + h, w]],
        90.0,
    );
    let (iy0, iy1) = (g, w - g);
    let xl = -h - strip;
    b.panel("left-inner", "left-inner", "left-top", [xl - inner, iy0, xl, iy1], [[xl, iy0], [xl, iy1]], 90.0);
    let xr = l + h + strip;
    b.panel(
        "right-inner",
        "right-inner",
        "right-top",
        [xr, iy0, xr + inner, iy1],
        [[xr, iy0], [xr, iy1]],
        90.0,
    );
    // Ears on the front and back walls' ends, below the strips and above the base.
    let (fy0, fy1) = (-h + g, -g);
    let (by0, by1) = (w + g, w + h - g);
    b.panel("front-left", "front-left", "front", [x0 - ear, fy0, x0, fy1], [[x0, fy0], [x0, fy1]], 90.0);
    b.panel("front-right", "front-right", "front", [x1, fy0, x1 + ear, fy1], [[x1, fy0], [x1, fy1]], 90.0);
    b.panel("back-left", "back-left", "back", [x0 - ear, by0, x0, by1], [[x0, by0], [x0, by1]], 90.0);
    b.panel("back-right", "back-right", "back", [x1, by0, x1 + ear, by1], [[x1, by0], [x1, by1]], 90.0);
    // The lid, inside the inner walls (x ≥ 2t + 3G), and its tuck flap; with dust flaps, which
    // hang down past the inner walls' inside faces (x = 3t + 2G), G inside those.
    let inset = if dust { 3.0 * t + 3.0 * g } else { 2.0 * t + 3.0 * g };
    let (lx0, lx1) = (inset, l - inset);
    let ly0 = w + hb;
    // A rigid tuck cannot flex past the front wall's top edge, so it must already hang from the
    // lid as the lid closes: its outer face stops where that arc (about the lid's hinge) clears
    // the front wall's top, t + G below the hinge.
    let tuck = (0.5 * h).min(40.0);
    let rise = hb - h;
    let gap = g + w - (w * w + rise * rise - tuck * tuck).max(0.0).sqrt();
    let ly1 = ly0 + w - t - gap.max(g);
    b.panel("lid", "lid", "back", [lx0, ly0, lx1, ly1], [[lx0, ly0], [lx1, ly0]], 90.0);
    b.panel(
        "tuck",
        "tuck",
        "lid",
        [lx0 + g, ly1, lx1 - g, ly1 + tuck],
        [[lx0 + g, ly1], [lx1 - g, ly1]],
        90.0,
    );
    if dust {
        // Dust flaps on the lid's sides, over its back half, that turn down inside the inner
        // walls: folded before the lid closes, they hang into the box as it does (folded after,
        // each would sweep through its side's rim).
        let (dy0, dy1) = (ly0 + g, ly0 + 0.5 * (ly1 - ly0));
        let drop = (0.5 * h).min(40.0);
        b.panel("dust-left", "dust-left", "lid", [lx0 - drop, dy0, lx0, dy1], [[lx0, dy0], [lx0, dy1]], 90.0);
        b.panel(
            "dust-right",
            "dust-right",
            "lid",
            [lx1, dy0, lx1 + drop, dy1],
            [[lx1, dy0], [lx1, dy1]],
            90.0,
        );
    }
    b.finish()
}

/// One half of a telescope box (the FEFCO 03xx trays): front and back walls full length, end
/// walls t + G shorter at each end, and on each end wall two corner flaps that fold inside the
/// front and back walls (the tray preset has them the other way round).
fn telescope_tray(s: Size) -> CartonSpec {
    let (l, w, h, t, g) = (s.l, s.w, s.h, s.t, CLEARANCE);
    let mut b = Blank::new(format!("telescope-tray {}x{}x{}", Num(s.l), Num(s.w), Num(s.h)), t);
    b.panels[0].outline = Blank::rect(0.0, 0.0, l, w);
    let flap = (0.4 * l).min(0.8 * h).min(0.45 * w);
    let (y0, y1) = (t + g, w - t - g);
    b.panel("front", "front", "base", [0.0, -h, l, 0.0], [[0.0, 0.0], [l, 0.0]], 90.0);
    b.panel("back", "back", "base", [0.0, w, l, w + h], [[0.0, w], [l, w]], 90.0);
    b.panel("left", "left", "base", [-h, y0, 0.0, y1], [[0.0, y0], [0.0, y1]], 90.0);
    b.panel("right", "right", "base", [l, y0, l + h, y1], [[l, y0], [l, y1]], 90.0);
    let (lx0, lx1) = (-h + g, -g);
    let (rx0, rx1) = (l + g, l + h - g);
    b.panel("left-front", "left-front", "left", [lx0, y0 - flap, lx1, y0], [[lx0, y0], [lx1, y0]], 90.0);
    b.panel("left-back", "left-back", "left", [lx0, y1, lx1, y1 + flap], [[lx0, y1], [lx1, y1]], 90.0);
    b.panel("right-front", "right-front", "right", [rx0, y0 - flap, rx1, y0], [[rx0, y0], [rx1, y0]], 90.0);
    b.panel("right-back", "right-back", "right", [rx0, y1, rx1, y1 + flap], [[rx0, y1], [rx1, y1]], 90.0);
    b.finish()
}

/// The larger cartons of the benchmark (`cartonfold bench`): regular polygon boxes whose walls
/// have a glue tab and a rolled rim, 4 creases a side (less the closing tab past four sides). [`preset`] builds them by name like
/// the styles; [`presets`] lists only the styles.
pub const BENCH_CARTONS: [PresetInfo; 8] = [
    PresetInfo {
        name: "twin-tray",
        description: "A two-compartment tray: two trays side by side, a double-wall divider between them, corner flaps inside the end walls and the divider (17 creases)",
        creases: 17,
        defaults: [200.0, 150.0, 60.0, 2.0],
    },
    PresetInfo {
        name: "mailer",
        description: "fefco-0427 with a dust flap on each side of the lid, folded before the lid closes (16 creases)",
        creases: 16,
        defaults: [250.0, 180.0, 80.0, 3.0],
    },
    PresetInfo {
        name: "square-box",
        description: "A square box of side L: four walls H high, a glue tab on each inside the next wall, rims rolled over inward trapping the tabs (16 creases; W is not used)",
        creases: 16,
        defaults: [200.0, 200.0, 80.0, 2.0],
    },
    PresetInfo {
        name: "pentagon-box",
        description: "The square box on a regular pentagon of side L, the last wall without a tab (19 creases; W is not used)",
        creases: 19,
        defaults: [160.0, 160.0, 70.0, 2.0],
    },
    PresetInfo {
        name: "hex-box",
        description: "The pentagon box on a regular hexagon (23 creases; W is not used)",
        creases: 23,
        defaults: [120.0, 120.0, 70.0, 2.0],
    },
    PresetInfo {
        name: "octagon-box",
        description: "The pentagon box on a regular octagon (31 creases; W is not used)",
        creases: 31,
        defaults: [100.0, 100.0, 70.0, 2.0],
    },
    PresetInfo {
        name: "header-display",
        description: "A counter display: back panel H high, side walls, a canopy with a header in front, four bins L wide rolled up from its foot (20 creases, three groups)",
        creases: 20,
        defaults: [90.0, 60.0, 400.0, 2.0],
    },
    PresetInfo {
        name: "shelf-display",
        description: "A counter display: eight shelves L wide along the foot of a back panel H high, each rolled up into a tube W deep (32 creases, eight groups)",
        creases: 32,
        defaults: [90.0, 60.0, 250.0, 2.0],
    },
];

/// Eight shelves of width `s.l` along the foot of a back panel `s.h` high, 12 mm apart. Each is
/// a strip rolled into a tube `s.w` deep: the shelf stands up (90°), a 30 mm front lip turns
/// over the back (90°), the tuck comes back down (90°, stopping 2G above the back) and a tab
/// turns onto the back (90°). The shelves are apart by more than they can reach, so each is a
/// group of its own (`crate::groups`) and the carton's count is exact though its 2³² folded sets
/// are never visited.
fn shelf_display(s: Size) -> CartonSpec {
    let mut b = Blank::new(format!("shelf-display {}x{}x{}", Num(s.l), Num(s.w), Num(s.h)), s.t);
    let length = foot_tubes(&mut b, "shelf", 8, s.l, s.w);
    b.panels[0].outline = Blank::rect(0.0, 0.0, length, s.h);
    b.finish()
}

/// `count` strips of width `w`, [`TUBE_GAP`] apart along the foot of the base from x = `TUBE_GAP`,
/// each rolled up into a tube `d` deep (see [`shelf_display`]): crease and panel ids `{first}k`,
/// `lipk`, `tuckk`, `tabk` for k = 1, 2, ... The length of the row, gaps at both ends included.
fn foot_tubes(b: &mut Blank, first: &str, count: usize, w: f64, d: f64) -> f64 {
    let (t, g, lip, gap) = (b.t, CLEARANCE, 30.0, TUBE_GAP);
    let tuck = d - 2.0 * t - 2.0 * g;
    let tab = lip - 2.0 * t - 2.0 * g;
    for k in 0..count {
        let x0 = gap + k as f64 * (w + gap);
        let x1 = x0 + w;
        let (i, c) = (x0 + t + g, x1 - t - g);
        let id = |part: &str| format!("{part}{}", k + 1);
        let (y1, y2, y3) = (-d, -d - lip, -d - lip - tuck);
        b.panel(&id(first), &id(first), "base", [x0, y1, x1, 0.0], [[x0, 0.0], [x1, 0.0]], 90.0);
        b.panel(&id("lip"), &id("lip"), &id(first), [x0, y2, x1, y1], [[x0, y1], [x1, y1]], 90.0);
        b.panel(&id("tuck"), &id("tuck"), &id("lip"), [i, y3, c, y2], [[i, y2], [c, y2]], 90.0);
        b.panel(&id("tab"), &id("tab"), &id("tuck"), [i, y3 - tab, c, y3], [[i, y3], [c, y3]], 90.0);
    }
    count as f64 * (w + gap) + gap
}

/// The space between the display's rolled tubes, and before the first and after the last (mm).
const TUBE_GAP: f64 = 12.0;

/// Two trays of `s.l` × `s.w` side by side. The divider rises from the first base's far edge
/// (90°) and comes back down on its outside (−180°), a double wall 2t thick; the second base
/// hangs from the divider's foot and turns onto the bench (90°). Each compartment has an end
/// wall (full width) and front and back walls t + G short of the end wall and the divider, with
/// corner flaps at both ends that fold inside them (90°).
fn twin_tray(s: Size) -> CartonSpec {
    let (l, w, h, t, g) = (s.l, s.w, s.h, s.t, CLEARANCE);
    let mut b = Blank::new(format!("twin-tray {}x{}x{}", Num(s.l), Num(s.w), Num(s.h)), t);
    b.panels[0].outline = Blank::rect(0.0, 0.0, l, w);
    let flap = (0.4 * w).min(0.8 * h);
    b.panel("left", "left", "base", [-h, 0.0, 0.0, w], [[0.0, 0.0], [0.0, w]], 90.0);
    b.panel("divider", "divider", "base", [l, 0.0, l + h, w], [[l, 0.0], [l, w]], 90.0);
    b.panel(
        "divider-back",
        "divider-back",
        "divider",
        [l + h, 0.0, l + 2.0 * h, w],
        [[l + h, 0.0], [l + h, w]],
        -180.0,
    );
    let x2 = l + 2.0 * h;
    b.panel("base2", "base2", "divider-back", [x2, 0.0, x2 + l, w], [[x2, 0.0], [x2, w]], 90.0);
    b.panel("right", "right", "base2", [x2 + l, 0.0, x2 + l + h, w], [[x2 + l, 0.0], [x2 + l, w]], 90.0);
    for (k, (x0, parent)) in [(0.0, "base"), (x2, "base2")].into_iter().enumerate() {
        let (fx0, fx1) = (x0 + t + g, x0 + l - t - g);
        let id = |part: &str| format!("{part}{}", k + 1);
        b.panel(&id("front"), &id("front"), parent, [fx0, -h, fx1, 0.0], [[fx0, 0.0], [fx1, 0.0]], 90.0);
        b.panel(&id("back"), &id("back"), parent, [fx0, w, fx1, w + h], [[fx0, w], [fx1, w]], 90.0);
        let (y0, y1) = (-h + g, -g);
        let front = id("front");
        b.panel(
            &id("front-a"),
            &id("front-a"),
            &front,
            [fx0 - flap, y0, fx0, y1],
            [[fx0, y0], [fx0, y1]],
            90.0,
        );
        b.panel(
            &id("front-b"),
            &id("front-b"),
            &front,
            [fx1, y0, fx1 + flap, y1],
            [[fx1, y0], [fx1, y1]],
            90.0,
        );
        let (y0, y1) = (w + g, w + h - g);
        let back = id("back");
        b.panel(&id("back-a"), &id("back-a"), &back, [fx0 - flap, y0, fx0, y1], [[fx0, y0], [fx0, y1]], 90.0);
        b.panel(&id("back-b"), &id("back-b"), &back, [fx1, y0, fx1 + flap, y1], [[fx1, y0], [fx1, y1]], 90.0);
    }
    b.finish()
}

/// Four bins of width `s.l`, rolled up from the foot of a back panel `s.h` high as the shelf
/// display's shelves are, between two side walls (90°) hinged on the back's side edges, and a
/// canopy (90°) along the back's top edge, t + G inside the side walls, whose far edge carries a
/// 60 mm header that turns down in front (90°). The side walls stand 20 mm deeper than the
/// bins; the canopy is as deep as the bins. The walls, the canopy and the two outer bins can
/// reach each other; the inner bins cannot reach anything, so the carton counts in three groups.
fn header_display(s: Size) -> CartonSpec {
    let (d, t, g, header) = (s.w, s.t, CLEARANCE, 60.0);
    let mut b = Blank::new(format!("header-display {}x{}x{}", Num(s.l), Num(s.w), Num(s.h)), t);
    let length = foot_tubes(&mut b, "bin", 4, s.l, d);
    b.panels[0].outline = Blank::rect(0.0, 0.0, length, s.h);
    let side = d + 20.0;
    b.panel("left", "left", "base", [-side, 0.0, 0.0, s.h], [[0.0, 0.0], [0.0, s.h]], 90.0);
    b.panel(
        "right",
        "right",
        "base",
        [length, 0.0, length + side, s.h],
        [[length, 0.0], [length, s.h]],
        90.0,
    );
    let (cx0, cx1) = (t + g, length - t - g);
    let top = s.h + d;
    b.panel("canopy", "canopy", "base", [cx0, s.h, cx1, top], [[cx0, s.h], [cx1, s.h]], 90.0);
    b.panel("header", "header", "canopy", [cx0, top, cx1, top + header], [[cx0, top], [cx1, top]], 90.0);
    b.finish()
}

/// A regular `n`-gon box of side `s.l` and wall height `s.h`: per side a wall (90°), a glue tab
/// on the wall's end (turning by the exterior angle θ = 360°/n to lie inside the next wall), a
/// rim strip t + 2G wide (90°) and an inner layer H − 2G high (90°): the roll-over leaves t + 2G
/// between the layers, where the neighbour's tab lies with G to spare on each side.
///
/// The tabs close the ring only on a square: turning by θ < 90°, the last wall's tab (or that
/// wall itself) sweeps through the first wall whatever the order — a real box flexes the board
/// there — so from five sides on the last wall has none, and stops at its corner.
///
/// Allowances: a wall stops e = (t + G)/sin θ short of the corner its tab turns at, so the
/// turned tab lies G inside the next wall; strips stop (t + 3G)/sin θ and inner layers
/// (2t + 3G)/sin θ short of either corner, so neighbouring rims clear each other and the tabs;
/// in the flat blank a tab is cut G clear of the next wall along a line parallel to it.
fn polygon_box(s: Size, n: usize, name: &str) -> CartonSpec {
    use std::f64::consts::PI;
    let (side, h, t, g) = (s.l, s.h, s.t, CLEARANCE);
    let mut b = Blank::new(format!("{name} {}x{}", Num(s.l), Num(s.h)), t);
    let theta = 2.0 * PI / n as f64;
    let (sin, cos) = (libm::sin(theta), libm::cos(theta));
    let r = side / (2.0 * libm::sin(PI / n as f64));
    let vertex = |k: usize| {
        let phi = theta * k as f64 - PI / 2.0 - PI / n as f64;
        glam::DVec2::new(r * libm::cos(phi), r * libm::sin(phi))
    };
    let round = |p: glam::DVec2| [libm::round(p.x * 1e6) / 1e6, libm::round(p.y * 1e6) / 1e6];
    b.panels[0].outline = (0..n).map(|k| round(vertex(k))).collect();
    let e = (t + g) / sin;
    let strip = t + 2.0 * g;
    let (cs, ci) = ((t + 3.0 * g) / sin, (2.0 * t + 3.0 * g) / sin);
    let tab = (0.25 * side).min(30.0);
    for k in 0..n {
        let v0 = vertex(k);
        let d = (vertex((k + 1) % n) - v0) / side;
        let out = glam::DVec2::new(d.y, -d.x);
        // (u along the edge from its first corner, w outward) to the blank's xy.
        let at = |u: f64, w: f64| round(v0 + d * u + out * w);
        let quad = |u0: f64, u1: f64, w0: f64, w1: f64| vec![at(u0, w0), at(u1, w0), at(u1, w1), at(u0, w1)];
        let id = |part: &str| format!("{part}{}", k + 1);
        let closing = k + 1 == n;
        let tabbed = !closing || n == 4;
        let end = if tabbed { side - e } else { side };
        let mut add = |part: &str, parent: &str, outline: Vec<[f64; 2]>, line: [[f64; 2]; 2], angle: f64| {
            b.panels.push(PanelSpec { id: id(part), outline });
            b.creases.push(CreaseSpec {
                id: id(part),
                parent: parent.to_owned(),
                child: id(part),
                line,
                initial: 0.0,
                final_angle: angle,
            });
        };
        add("wall", "base", quad(0.0, end, 0.0, h), [at(0.0, 0.0), at(end, 0.0)], 90.0);
        // The tab's far edge runs G clear of the next wall's side: u − side ≤ (w sin θ − G)/cos θ.
        let reach = |w: f64| if cos > 1e-9 { (side + (w * sin - g) / cos).min(end + tab) } else { end + tab };
        let (w0, w1) = (g, h - g);
        let mut outline = vec![at(end, w0), at(reach(w0), w0)];
        if reach(w1) > reach(w0) + 1e-9 && reach(w0) < end + tab {
            let w_cap = if cos > 1e-9 { ((end + tab - side) * cos + g) / sin } else { w0 };
            if w_cap > w0 && w_cap < w1 {
                outline.push(at(end + tab, w_cap));
            }
        }
        outline.extend([at(reach(w1), w1), at(end, w1)]);
        if tabbed {
            add("tab", &id("wall"), outline, [at(end, w0), at(end, w1)], 360.0 / n as f64);
        }
        add("strip", &id("wall"), quad(cs, end - cs, h, h + strip), [at(cs, h), at(end - cs, h)], 90.0);
        let top = h + strip;
        add(
            "inner",
            &id("strip"),
            quad(ci, end - ci, top, top + h - 2.0 * g),
            [at(ci, top), at(end - ci, top)],
            90.0,
        );
    }
    b.finish()
}
