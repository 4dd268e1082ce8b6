//! Crease ids → a validated folding order, for the export and the FOLD frames alike.

use crate::error::{Error, ErrorCode};
use crate::model::{Carton, CreaseId};

/// Reads crease ids into a valid folding order of every folded crease.
///
/// # Errors
/// Names the offending entry of `order`.
pub fn parse_order(carton: &Carton, order: &[String]) -> Result<Vec<CreaseId>, Error> {
    let mut out = Vec::with_capacity(order.len());
    let mut seen = 0u64;
    for (i, id) in order.iter().enumerate() {
        let c = carton.crease_by_id(id).ok_or_else(|| {
            Error::new(ErrorCode::BadOrder, format!("order[{i}]"), format!("unknown crease \"{id}\""))
        })?;
        if !carton.creases[c.index()].is_folded() {
            return Err(Error::new(
                ErrorCode::BadOrder,
                format!("order[{i}]"),
                format!("crease \"{id}\" does not move (initial = final)"),
            ));
        }
        if seen & c.bit() != 0 {
            return Err(Error::new(
                ErrorCode::BadOrder,
                format!("order[{i}]"),
                format!("crease \"{id}\" is listed twice"),
            ));
        }
        seen |= c.bit();
        out.push(c);
    }
    if seen != carton.full_mask() {
        let missing: Vec<&str> = carton
            .folded_creases()
            .filter(|c| seen & c.bit() == 0)
            .map(|c| carton.creases[c.index()].id.as_str())
            .collect();
        return Err(Error::new(
            ErrorCode::BadOrder,
            "order",
            format!("missing creases: {}", missing.join(", ")),
        ));
    }
    Ok(out)
}
