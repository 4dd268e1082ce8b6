//! The one error shape: a code, the path of the field at fault, and a message.

use std::fmt;

/// What kind of mistake an [`Error`] reports; its kebab-case name is the JS error's `.code`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorCode {
    /// The text is not JSON or does not parse, or a field has the wrong type, is missing or
    /// unknown.
    Syntax,
    /// The `format` tag is not the one expected.
    Format,
    /// A number is NaN or infinite.
    NotFinite,
    /// A number is outside its allowed range.
    OutOfRange,
    /// An outline or crease has no extent.
    Degenerate,
    /// An outline crosses itself.
    SelfCrossing,
    /// An id is empty or used twice.
    BadId,
    /// A reference names nothing that exists: a panel, a crease, a preset.
    UnknownId,
    /// A crease segment does not lie on its panel's outline.
    NotOnOutline,
    /// The creases do not form a tree rooted at the base.
    NotATree,
    /// More of something than the planner takes: creases, lines, characters, folded sets, work.
    TooMany,
    /// A CF2 record or FOLD value this reader does not know.
    UnknownRecord,
    /// A unit that is not a length.
    Unit,
    /// The cut contour does not close: a cut ends without meeting another line.
    OpenOutline,
    /// A crease ends inside a panel, or lies on the outer contour.
    DanglingCrease,
    /// A crease closes a loop of panels.
    ClosedLoop,
    /// A crease bends between two panels, or an outline crosses itself (in a dieline).
    BadShape,
    /// The lines make more than one piece, or a hole.
    Disconnected,
    /// Nothing to build: no lines, or no panel.
    Empty,
    /// An option names something that does not exist, or two options contradict each other.
    BadOption,
    /// Something this version does not support (a curved crease, a 3D file).
    Unsupported,
    /// An order names an unknown crease, repeats one, misses one or lists one that does not move.
    BadOrder,
    /// A fold of the order makes the carton collide (with itself, the table or a fixture).
    Collision,
    /// A fold is not verified safe for the robot and no draft was asked for.
    Unsafe,
    /// The cell cannot be used for this.
    BadCell,
    /// A JS argument of the wrong type (a number where a string is expected).
    BadArgument,
    /// The planner failed where it should not (a value it cannot serialize).
    Internal,
}

impl ErrorCode {
    /// The code's stable kebab-case name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Syntax => "syntax",
            Self::Format => "format",
            Self::NotFinite => "not-finite",
            Self::OutOfRange => "out-of-range",
            Self::Degenerate => "degenerate",
            Self::SelfCrossing => "self-crossing",
            Self::BadId => "bad-id",
            Self::UnknownId => "unknown-id",
            Self::NotOnOutline => "not-on-outline",
            Self::NotATree => "not-a-tree",
            Self::TooMany => "too-many",
            Self::UnknownRecord => "unknown-record",
            Self::Unit => "unit",
            Self::OpenOutline => "open-outline",
            Self::DanglingCrease => "dangling-crease",
            Self::ClosedLoop => "closed-loop",
            Self::BadShape => "bad-shape",
            Self::Disconnected => "disconnected",
            Self::Empty => "empty",
            Self::BadOption => "bad-option",
            Self::Unsupported => "unsupported",
            Self::BadOrder => "bad-order",
            Self::Collision => "collision",
            Self::Unsafe => "unsafe",
            Self::BadCell => "bad-cell",
            Self::BadArgument => "bad-argument",
            Self::Internal => "internal",
        }
    }
}

impl ErrorCode {
    /// The code of a number refused for its value: `not-finite` for NaN and infinities,
    /// `out-of-range` for any other.
    #[must_use]
    pub fn of_value(x: f64) -> Self {
        if x.is_finite() {
            Self::OutOfRange
        } else {
            Self::NotFinite
        }
    }
}

impl fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An input the planner refuses (a spec, options, an order, a preset, a dieline, an export) or a
/// result it cannot make.
#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    /// What kind of mistake it is.
    pub code: ErrorCode,
    /// Where: a field's path (`creases[3].parent`, `options.contactTolerance`, `order[2]`) or a
    /// place in a file (`line 12`, `LINE #5 (handle 2A)`); empty for the whole input.
    pub path: String,
    /// What is wrong, in words.
    pub message: String,
}

impl Error {
    /// An error of `code` at `path`.
    pub fn new(code: ErrorCode, path: impl Into<String>, message: impl Into<String>) -> Self {
        Self { code, path: path.into(), message: message.into() }
    }

    /// The same error with its path under `prefix` (`options` + `contactTolerance` →
    /// `options.contactTolerance`).
    #[must_use]
    pub fn under(mut self, prefix: &str) -> Self {
        self.path = if self.path.is_empty() { prefix.to_owned() } else { format!("{prefix}.{}", self.path) };
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for Error {}
