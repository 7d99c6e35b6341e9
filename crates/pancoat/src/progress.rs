//! How the study's stages tell their caller how far they are: a
//! [`Progress`] receives stage starts, advances, notes and warnings. The
//! command line draws bars from them; a library user may log them, show
//! them, or pass [`Silent`].

/// Receives the progress of a study's stages. Every method has a default
/// that does nothing, so an implementation picks what it shows.
pub trait Progress {
    /// A stage begins (`fill/settle`, `rotate`, `coating`); `total` is its
    /// units of work (frames) when known.
    fn stage(&mut self, _name: &str, _total: Option<u64>) {}

    /// `done` units of the current stage are finished; `status` says where
    /// the stage stands in words (simulated time, steps per second).
    fn advance(&mut self, _done: u64, _status: &str) {}

    /// The current stage has ended.
    fn finish(&mut self) {}

    /// A line of information (the set-up, the time estimate, files written).
    fn note(&mut self, _line: &str) {}

    /// A line the user must see even when notes are silenced (a bed that did
    /// not settle, a nozzle inside the bed).
    fn warn(&mut self, _line: &str) {}

    /// Whether the caller wants the work stopped (Ctrl-C in Python). The
    /// rotation checks it after every frame, with a checkpoint written first
    /// so that `pancoat resume` goes on from there, and the coating after
    /// every frame; both then return [`Cancelled`].
    fn cancelled(&mut self) -> bool {
        false
    }
}

/// The error of work stopped because [`Progress::cancelled`] said so.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stopped by the user")
    }
}

impl std::error::Error for Cancelled {}

/// Shows nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
