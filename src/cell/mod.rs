//! The robot cell: its spec, the GoFa arm as data, its kinematics, and what it can reach.

pub mod arm;
pub mod ik;
mod paper;
pub mod reach;
pub mod spec;

pub use arm::{Variant, VARIANTS};
pub use paper::paper_cell;
pub use spec::*;
