//! Ranking: lexicographic over a user-ordered list of criteria, each ascending.
//!
//! Every cost is a sum over the folds of a sequence of a per-fold term (Eq. 11, 13, 15). Each
//! term is rounded to 10⁻⁶ (mm, mm³) and kept as an integer, so sums are exact, identical on
//! every platform and independent of summation order; equal costs are then ordered by the list
//! of crease ids, compared element by element as strings.

use std::cmp::Ordering;
use std::fmt;

/// One ranking criterion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Criterion {
    /// C_vol: Σ V(S_t), the bounding-box volume before each fold (Eq. 11).
    Volume,
    /// C_dim: Σ MaxDim(S_t), the bounding box's longest side before each fold (Eq. 13).
    MaxDim,
    /// C_aerial: the number of aerial folds (Eq. 15).
    AerialFolds,
    /// Ours: the number of folds the cell's robot cannot execute (a tool body collision, or a
    /// TCP outside the wrist-centre envelope on the arc or at its approach and retreat).
    OutOfReach,
}

impl Criterion {
    /// Every criterion, in the order metrics are reported.
    pub const ALL: [Criterion; 4] =
        [Criterion::Volume, Criterion::MaxDim, Criterion::AerialFolds, Criterion::OutOfReach];

    /// The criterion's name on the wire (`volume`, `maxDim`, `aerialFolds`, `outOfReach`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Volume => "volume",
            Self::MaxDim => "maxDim",
            Self::AerialFolds => "aerialFolds",
            Self::OutOfReach => "outOfReach",
        }
    }

    /// Parses a criterion name; `aerial` is accepted for `aerialFolds`.
    #[must_use]
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "volume" => Some(Self::Volume),
            "maxDim" => Some(Self::MaxDim),
            "aerial" | "aerialFolds" => Some(Self::AerialFolds),
            "outOfReach" => Some(Self::OutOfReach),
            _ => None,
        }
    }

    /// The paper's case-study ranking: aerial folds, then MaxDim.
    #[must_use]
    pub fn paper_default() -> Vec<Self> {
        vec![Self::AerialFolds, Self::MaxDim]
    }
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Parses a comma-separated criteria list such as `aerial,maxDim`.
///
/// # Errors
/// Returns the first unknown or repeated name.
pub fn parse_criteria(list: &str) -> Result<Vec<Criterion>, String> {
    let mut out = Vec::new();
    for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let c = Criterion::parse(name).ok_or_else(|| {
            format!("unknown criterion \"{name}\" (expected volume, maxDim, aerial or outOfReach)")
        })?;
        if out.contains(&c) {
            return Err(format!("criterion \"{name}\" is listed twice"));
        }
        out.push(c);
    }
    if out.is_empty() {
        return Err("at least one criterion is needed".to_owned());
    }
    Ok(out)
}

/// Rounds a cost term to the integer number of 10⁻⁶ units.
#[must_use]
pub fn quantize(value: f64) -> i128 {
    let q = libm::round(value * 1e6);
    // The same integer: on wasm32 a float-to-i128 conversion is a call, to i64 one instruction.
    if q.abs() < 9.0e18 {
        i128::from(q as i64)
    } else {
        q as i128
    }
}

/// The figures of one fold or a sum of them: [volume, maxDim] quantized, [aerial, outOfReach]
/// counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Terms(pub [i128; 4]);

impl Terms {
    /// The sum of two term vectors.
    #[must_use]
    pub fn plus(self, o: Terms) -> Terms {
        Terms([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2], self.0[3] + o.0[3]])
    }

    /// The value of `c`.
    #[must_use]
    pub fn get(self, c: Criterion) -> i128 {
        match c {
            Criterion::Volume => self.0[0],
            Criterion::MaxDim => self.0[1],
            Criterion::AerialFolds => self.0[2],
            Criterion::OutOfReach => self.0[3],
        }
    }

    /// Compares two sums lexicographically over `criteria`.
    #[must_use]
    pub fn cmp_by(self, o: Terms, criteria: &[Criterion]) -> Ordering {
        criteria.iter().map(|&c| self.get(c).cmp(&o.get(c))).find(|o| o.is_ne()).unwrap_or(Ordering::Equal)
    }
}
