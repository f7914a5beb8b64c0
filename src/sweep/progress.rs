//! Progress of a sweep on stderr: a bar with ETA on a terminal, plain lines otherwise.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// How a sweep reports progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// A bar if stderr is a terminal, else one plain line per finished run.
    Auto,
    /// One plain line per finished run on stderr.
    Lines,
    /// Nothing.
    Quiet,
}

/// Reports finished runs.
pub(crate) struct Reporter {
    mode: Mode,
    total: usize,
    done: usize,
    ran: usize,
    start: Instant,
}

enum Mode {
    Bar(ProgressBar),
    Lines,
    Quiet,
}

fn seconds(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{:.1}s", d.as_secs_f64())
    }
}

impl Reporter {
    /// A reporter for `total` runs of which `skipped` are already done (resumed).
    pub(crate) fn new(progress: Progress, total: usize, skipped: usize) -> Reporter {
        let mode = match progress {
            Progress::Quiet => Mode::Quiet,
            Progress::Auto if std::io::stderr().is_terminal() => {
                let bar =
                    ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
                bar.set_style(
                    ProgressStyle::with_template(
                        "{bar:30} {pos}/{len} runs {elapsed_precise} ETA {eta} {wide_msg}",
                    )
                    .expect("a valid template"),
                );
                bar.set_position(skipped as u64);
                bar.reset_eta();
                Mode::Bar(bar)
            }
            Progress::Auto | Progress::Lines => Mode::Lines,
        };
        if skipped > 0 && matches!(mode, Mode::Lines) {
            eprintln!("sweep: {skipped} of {total} runs already complete (resumed)");
        }
        Reporter {
            mode,
            total,
            done: skipped,
            ran: 0,
            start: Instant::now(),
        }
    }

    /// One run finished: `id`, its status, and its wall time.
    pub(crate) fn finished(&mut self, id: &str, status: &str, wall: Duration) {
        self.done += 1;
        self.ran += 1;
        let left = self.total - self.done;
        let eta = self.start.elapsed().mul_f64(left as f64 / self.ran as f64);
        match &self.mode {
            Mode::Bar(bar) => {
                bar.set_message(format!("{id}: {status}"));
                bar.inc(1);
            }
            Mode::Lines => eprintln!(
                "sweep: {}/{} {id}: {status} in {}, ETA {}",
                self.done,
                self.total,
                seconds(wall),
                seconds(eta)
            ),
            Mode::Quiet => {}
        }
    }

    /// The sweep is over.
    pub(crate) fn close(&self) {
        if let Mode::Bar(bar) = &self.mode {
            bar.finish_and_clear();
        }
    }
}
