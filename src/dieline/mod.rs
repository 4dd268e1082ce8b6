//! Dielines in and out: FOLD, CF2 and DXF files read into the carton model, and a carton's blank
//! written back as each.

pub(crate) mod arrangement;
pub mod cf2;
pub mod dxf;
pub mod fold;
mod lines;

use glam::DVec2;

use crate::error::{Error, ErrorCode};
use crate::model::Carton;

pub use arrangement::{arrange, Tolerances};
pub use lines::{
    unit_factor, Dieline, FileUnit, Format, ImportOptions, Role, DEFAULT_CREASE_OFFSET, DEFAULT_SNAP,
    DEFAULT_THICKNESS, MAX_FILE_BYTES, MAX_NEAR_PAIRS,
};

/// A spec error as an import error: a dieline whose panels cross themselves has a bad shape, a
/// loop of panels is a closed loop, and any other refusal is a value out of range.
pub(crate) fn spec_as_import(e: Error) -> Error {
    let code = match e.code {
        ErrorCode::SelfCrossing => ErrorCode::BadShape,
        ErrorCode::TooMany => ErrorCode::TooMany,
        ErrorCode::NotATree => ErrorCode::ClosedLoop,
        _ => ErrorCode::OutOfRange,
    };
    Error::new(code, e.path, e.message)
}

/// An imported carton and what the reader had to skip or guess.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The validated carton (its spec is `carton.spec`).
    pub carton: Carton,
    /// What was skipped or guessed, in words.
    pub warnings: Vec<String>,
}

/// Reads a FOLD, CF2 or DXF text into a carton spec.
///
/// # Errors
/// Returns an [`Error`] naming the line, entity, panel or option at fault.
pub fn import(text: &str, format: Format, options: &ImportOptions) -> Result<Imported, Error> {
    if text.len() > MAX_FILE_BYTES {
        return Err(Error::new(
            ErrorCode::TooMany,
            "",
            format!("the file is {} bytes; at most {MAX_FILE_BYTES} are read", text.len()),
        ));
    }
    let dieline = match format {
        Format::Fold => fold::read(text)?,
        Format::Cf2 => cf2::read(text, options)?,
        Format::Dxf => dxf::read(text, options)?,
    };
    build(dieline, options)
}

/// The factor (mm per drawing unit) the options ask for, if any.
fn asked_scale(options: &ImportOptions) -> Result<Option<(f64, String)>, Error> {
    match (&options.unit, options.scale) {
        (Some(_), Some(_)) => {
            Err(Error::new(ErrorCode::BadOption, "options.scale", "give unit or scale, not both"))
        }
        (Some(u), None) => unit_factor(u).map(|f| Some((f, u.clone()))).ok_or_else(|| {
            Error::new(
                ErrorCode::Unit,
                "options.unit",
                format!("\"{u}\" is not a length unit (mm, cm, m, in, ft, pt)"),
            )
        }),
        (None, Some(k)) if k.is_finite() && k > 0.0 && k <= 1e6 => Ok(Some((k, format!("{k} mm per unit")))),
        (None, Some(k)) => Err(Error::new(
            ErrorCode::of_value(k),
            "options.scale",
            format!("{k} mm per unit must be in (0, 1e6]"),
        )),
        (None, None) => Ok(None),
    }
}

/// Builds the carton of a dieline (step 2 onwards of the module's recipe).
///
/// # Errors
/// Returns an [`Error`] naming the line, panel or option at fault.
pub fn build(mut dieline: Dieline, options: &ImportOptions) -> Result<Imported, Error> {
    let mut warnings = std::mem::take(&mut dieline.warnings);
    // Units first: everything after is in mm.
    let factor = match (asked_scale(options)?, &dieline.unit) {
        (Some((k, name)), FileUnit::Named(f)) => {
            warnings.push(format!("the file names its unit (1 unit = {f} mm); read with {name} as asked"));
            k / f
        }
        (Some((k, _)), _) => k,
        (None, FileUnit::Missing) => {
            return Err(Error::new(
                ErrorCode::Unit,
                "options.unit",
                "the file gives no length unit (FOLD frame_unit): say what its coordinates are in \
                 (unit: mm, cm, in …, or scale: mm per drawing unit; CLI --unit / --scale)",
            ))
        }
        (None, _) => 1.0,
    };
    if factor != 1.0 {
        for s in &mut dieline.segments {
            s.a *= factor;
            s.b *= factor;
        }
        for f in &mut dieline.faces {
            f.point *= factor;
        }
    }
    let (lo, hi) = dieline
        .segments
        .iter()
        .fold((DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)), |(lo, hi), s| {
            (lo.min(s.a).min(s.b), hi.max(s.a).max(s.b))
        });
    let size = if lo.x <= hi.x { (hi - lo).max_element() } else { 0.0 };
    let snap = match options.snap {
        Some(snap) => snap,
        None => DEFAULT_SNAP.min(size / 2000.0).max(1e-6),
    };
    if !snap.is_finite() || !(1e-6..=10.0).contains(&snap) {
        return Err(Error::new(
            ErrorCode::of_value(snap),
            "options.snap",
            format!("{snap} mm must be in [1e-6, 10]"),
        ));
    }
    let crease_offset = options.crease_offset.unwrap_or(DEFAULT_CREASE_OFFSET);
    if !crease_offset.is_finite() || !(0.0..=20.0).contains(&crease_offset) {
        return Err(Error::new(
            ErrorCode::of_value(crease_offset),
            "options.creaseOffset",
            format!("{crease_offset} mm must be in [0, 20]"),
        ));
    }
    let thickness = match options.thickness.or(dieline.thickness) {
        Some(t) => t,
        None => {
            warnings.push(format!(
                "the file gives no board thickness: planned with {DEFAULT_THICKNESS} mm (set thickness to the real board)"
            ));
            DEFAULT_THICKNESS
        }
    };
    if !thickness.is_finite() || thickness <= 0.0 || thickness > 100.0 {
        return Err(Error::new(
            ErrorCode::of_value(thickness),
            "options.thickness",
            format!("{thickness} mm must be in (0, 100]"),
        ));
    }
    for (id, a) in &options.angles {
        if !a.is_finite() || a.abs() > 180.0 {
            return Err(Error::new(
                ErrorCode::of_value(*a),
                format!("options.angles.{id}"),
                format!("{a}° is not an angle in [-180, 180]"),
            ));
        }
    }
    if options.flip {
        for s in &mut dieline.segments {
            s.a.x = -s.a.x;
            s.b.x = -s.b.x;
            s.angle = s.angle.map(|a| -a);
        }
        for f in &mut dieline.faces {
            f.point.x = -f.point.x;
        }
    }
    let tol = Tolerances { snap, crease_offset: crease_offset.max(snap) };
    let left_out = std::mem::take(&mut dieline.left_out);
    let folded_form = dieline.folded_form.take();
    // A refusal also names what the reader left out, and a frame that calls itself a folded form
    // (it may still be a flat crease pattern: some files are labelled so) says so when it fails.
    let explain = |mut e: Error| {
        if !left_out.is_empty() {
            e.message = format!("{} (also: {})", e.message, left_out.join("; "));
        }
        match &folded_form {
            Some(at) => Error::new(
                ErrorCode::Unsupported,
                at.clone(),
                format!(
                    "the frame is a folded form (frame_classes names foldedForm), and as a crease pattern: \
                     {e}; import the flat crease pattern, not a folded form"
                ),
            ),
            None => e,
        }
    };
    warnings.extend(left_out.iter().cloned());
    if let Some(at) = &folded_form {
        warnings
            .push(format!("{at} names the frame a folded form, but it lies flat: read as a crease pattern"));
    }
    let mut arrangement = arrange(&dieline, tol).map_err(explain)?;
    // Asked to, creases drawn off the panel edge at both ends (by a slot end, a shoulder notch)
    // move onto it; each move may uncover another, a few rounds at most.
    let rounds = if options.snap_offset_creases { 8 } else { 0 };
    for _ in 0..rounds {
        let steps = arrangement.crease_steps(tol, &dieline);
        if steps.is_empty() {
            break;
        }
        for (segments, delta) in steps {
            warnings.push(format!(
                "the crease {} sits {:.2} mm off the panel edge at both ends (a slot end or shoulder notch): \
                 moved onto the edge",
                dieline.segments[segments[0]].source,
                delta.length()
            ));
            for k in segments {
                dieline.segments[k].a += delta;
                dieline.segments[k].b += delta;
            }
        }
        arrangement = arrange(&dieline, tol).map_err(explain)?;
    }
    warnings.extend(arrangement.warnings.iter().cloned());
    // Validation (at most 64 creases among the rest) is the model's, errors mapped by code.
    let spec = arrangement.carton(&dieline, options, thickness, &mut warnings).map_err(explain)?;
    let carton = Carton::from_spec(spec).map_err(|e| explain(spec_as_import(e)))?;
    // A non-convex panel (an L-shaped flap, a locking tab) is one rigid body of the model's
    // convex pieces.
    for p in carton.panels.iter().filter(|p| p.pieces.len() > 1) {
        let at = crate::geometry::reflex(&p.outline)
            .map_or(String::new(), |k| format!("at {}, ", arrangement::at(p.outline[k])));
        warnings.push(format!(
            "panel {} is not convex ({at}{:.0} mm²): planned as one rigid body of {} convex pieces",
            p.id,
            0.5 * crate::geometry::area2(&p.outline),
            p.pieces.len()
        ));
    }
    Ok(Imported { carton, warnings })
}

/// The carton's blank as `format` text (FOLD: the crease pattern alone).
#[must_use]
pub fn write(carton: &Carton, format: Format) -> String {
    match format {
        Format::Fold => fold::write(carton),
        Format::Cf2 => cf2::write(&carton.spec),
        Format::Dxf => dxf::write(&carton.spec),
    }
}
