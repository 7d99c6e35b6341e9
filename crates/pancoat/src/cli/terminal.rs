//! Progress on stderr: indicatif bars on a terminal; plain lines at a fixed
//! interval when stderr is a file or a pipe (a log a person or a job
//! scheduler reads, as LIGGGHTS' thermo output), so a long stage is never
//! silent for minutes.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use pancoat::progress::Progress;

/// Seconds between two plain progress lines.
const PLAIN_LINE_INTERVAL: Duration = Duration::from_secs(10);

/// How progress is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// Nothing but warnings (`--quiet`).
    Quiet,
    /// Bars redrawn in place.
    Bars,
    /// A line every [`PLAIN_LINE_INTERVAL`].
    Lines,
}

/// The command line's [`Progress`].
#[derive(Debug)]
pub struct Terminal {
    mode: Mode,
    bar: Option<ProgressBar>,
    stage: String,
    total: Option<u64>,
    stage_started: Instant,
    last_line: Instant,
}

impl Terminal {
    /// Progress on stderr; `quiet` shows warnings only.
    pub fn new(quiet: bool) -> Self {
        let mode = if quiet {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            Mode::Bars
        } else {
            Mode::Lines
        };
        Terminal {
            mode,
            bar: None,
            stage: String::new(),
            total: None,
            stage_started: Instant::now(),
            last_line: Instant::now(),
        }
    }

    fn bar(name: &str, total: Option<u64>) -> ProgressBar {
        let template = match total {
            Some(_) => "{prefix:>11} [{bar:30}] {pos}/{len} {msg} ETA {eta}",
            None => "{prefix:>11} {spinner} {msg}",
        };
        let bar = ProgressBar::with_draw_target(total, ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(template) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(name.to_string());
        bar
    }

    /// The plain line of `done` units: stage, count, status, ETA.
    fn line(&self, done: u64, status: &str) -> String {
        let elapsed_s = self.stage_started.elapsed().as_secs_f64();
        let mut line = format!("{}: ", self.stage);
        match self.total {
            Some(total) if total > 0 => {
                line.push_str(&format!("{done}/{total}"));
                if done > 0 {
                    let eta_s = elapsed_s / done as f64 * total.saturating_sub(done) as f64;
                    line.push_str(&format!(", ETA {eta_s:.0} s"));
                }
            }
            _ => line.push_str(&format!("{elapsed_s:.0} s")),
        }
        if !status.is_empty() {
            line.push_str(", ");
            line.push_str(status);
        }
        line
    }

    fn print(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.suspend(|| eprintln!("{line}")),
            None => eprintln!("{line}"),
        }
    }
}

impl Progress for Terminal {
    fn stage(&mut self, name: &str, total: Option<u64>) {
        self.finish();
        self.stage = name.to_string();
        self.total = total;
        self.stage_started = Instant::now();
        self.last_line = Instant::now();
        match self.mode {
            Mode::Bars => self.bar = Some(Self::bar(name, total)),
            Mode::Lines => eprintln!("{name}: started"),
            Mode::Quiet => {}
        }
    }

    fn advance(&mut self, done: u64, status: &str) {
        match self.mode {
            Mode::Bars => {
                if let Some(bar) = &self.bar {
                    match self.total {
                        Some(_) => bar.set_position(done),
                        None => bar.tick(),
                    }
                    bar.set_message(status.to_string());
                }
            }
            Mode::Lines => {
                if self.last_line.elapsed() >= PLAIN_LINE_INTERVAL {
                    self.last_line = Instant::now();
                    eprintln!("{}", self.line(done, status));
                }
            }
            Mode::Quiet => {}
        }
    }

    fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
        if self.mode == Mode::Lines && !self.stage.is_empty() {
            let elapsed_s = self.stage_started.elapsed().as_secs_f64();
            eprintln!("{}: done in {elapsed_s:.1} s", self.stage);
        }
        self.stage.clear();
    }

    fn note(&mut self, line: &str) {
        if self.mode != Mode::Quiet {
            self.print(line);
        }
    }

    fn warn(&mut self, line: &str) {
        self.print(line);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_say_the_stage_count_and_eta() {
        let mut terminal = Terminal::new(true);
        terminal.stage("rotate", Some(100));
        terminal.stage_started = Instant::now() - Duration::from_secs(20);
        let line = terminal.line(25, "t = 3.00 / 12 s");
        assert!(line.starts_with("rotate: 25/100, ETA 6"), "{line}");
        assert!(line.ends_with(", t = 3.00 / 12 s"), "{line}");
        terminal.stage("fill/settle", None);
        assert!(terminal.line(0, "").starts_with("fill/settle: 0 s"));
    }
}
