//! Progress on standard error for long jobs (`sweep`, later `fly` and `robustness`): an
//! indicatif bar with cases done, elapsed time and rate, shown only when standard error
//! is a terminal and the user did not ask for quiet. Results never go to standard error,
//! so a bar never mixes with them.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A progress handle; a hidden one does nothing. Cheap to share across threads
/// (`inc` takes `&self`).
#[derive(Debug, Clone)]
pub struct Progress {
    bar: Option<ProgressBar>,
}

/// The bar's layout: bar, cases done of the total, elapsed, rate.
const TEMPLATE: &str = "{bar:40.cyan/blue} {pos}/{len} cases  {elapsed_precise} elapsed  {rate}";

/// A progress handle for `total` cases: a bar on standard error when it is a terminal and
/// `quiet` is false, else a hidden handle.
pub fn progress(total: u64, quiet: bool) -> Progress {
    progress_in(total, quiet, "cases")
}

/// [`progress`] counting `unit` (e.g. "cycles" for `ascent fly`).
pub fn progress_in(total: u64, quiet: bool, unit: &'static str) -> Progress {
    if quiet || !std::io::stderr().is_terminal() {
        return Progress { bar: None };
    }
    Progress {
        bar: Some(styled(total, ProgressDrawTarget::stderr(), unit)),
    }
}

fn styled(total: u64, target: ProgressDrawTarget, unit: &'static str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), target);
    let template = TEMPLATE.replace("cases", unit);
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.with_key(
            "rate",
            move |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.1} {unit}/s", s.per_sec());
            },
        ));
    }
    bar
}

impl Progress {
    /// A handle that never draws.
    pub fn hidden() -> Self {
        Self { bar: None }
    }
    /// Whether a bar is drawn.
    pub fn is_visible(&self) -> bool {
        self.bar.is_some()
    }
    /// One more case done.
    pub fn inc(&self) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }
    /// Finish and clear the bar (it leaves no line behind).
    /// Change the total (when it is only known once the work has started).
    pub fn set_length(&self, total: u64) {
        if let Some(b) = &self.bar {
            b.set_length(total);
        }
    }
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quiet_is_hidden_and_inert() {
        let p = progress(10, true);
        assert!(!p.is_visible());
        p.inc();
        p.finish();
        assert!(!Progress::hidden().is_visible());
    }

    #[test]
    fn counts_cases_from_several_threads() {
        assert!(ProgressStyle::with_template(TEMPLATE).is_ok());
        let p = Progress {
            bar: Some(styled(8, ProgressDrawTarget::hidden(), "cases")),
        };
        std::thread::scope(|s| {
            for _ in 0..4 {
                s.spawn(|| {
                    p.inc();
                    p.inc();
                });
            }
        });
        let bar = p.bar.as_ref().map(|b| (b.position(), b.length()));
        assert_eq!(bar, Some((8, Some(8))));
        p.finish();
    }
}
