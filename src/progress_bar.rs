//! A terminal progress bar (indicatif) behind the library's `Progress` hook:
//! simulated time, steps per second and ETA.

use guideway::run_control::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// Resolution of the bar: the total is split into this many ticks.
const TICKS: u64 = 1000;

#[derive(Default)]
pub struct Bar {
    bar: Option<ProgressBar>,
    total: f64,
}

impl Progress for Bar {
    fn start(&mut self, label: &str, total: f64) {
        let bar = ProgressBar::new(TICKS);
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% {per_sec} eta {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_message(label.to_string());
        self.total = total.max(f64::MIN_POSITIVE);
        self.bar = Some(bar);
    }
    fn update(&mut self, done: f64) {
        if let Some(b) = &self.bar {
            b.set_position(((done / self.total) * TICKS as f64).clamp(0.0, TICKS as f64) as u64);
        }
    }
    fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}
