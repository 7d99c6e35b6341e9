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
}

/// Shows nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
