//! The bodies a fold check tests (panels, fixtures, the table) and the collision it reports.

use crate::model::{Carton, CreaseId, PanelId};

/// A body the check knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Body {
    /// A panel of the carton.
    Panel(PanelId),
    /// A fixture of the cell (index into `carton.fixtures`).
    Fixture(u16),
    /// The workbench surface z = 0.
    Table,
}

impl Body {
    /// The body's user-facing name: the panel or fixture id, or `table`.
    #[must_use]
    pub fn name(self, carton: &Carton) -> String {
        match self {
            Body::Panel(p) => carton.panels[p.index()].id.clone(),
            Body::Fixture(f) => carton.fixtures[usize::from(f)].id.clone(),
            Body::Table => "table".to_owned(),
        }
    }
}

/// Why a fold fails: the first contact along its sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoldCollision {
    /// The crease being folded.
    pub crease: CreaseId,
    /// The moving panel that collides.
    pub moving: PanelId,
    /// What it collides with.
    pub other: Body,
    /// The crease angle (degrees) at which the penetration first exceeds the tolerance.
    pub angle: f64,
}
