//! Progress bars on stderr (indicatif hides them when stderr is not a terminal): the binary's
//! [`Progress`] observer. Nested tasks stack; the innermost bar moves.

use std::sync::Mutex;

use doublet::progress::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// Draws a bar per task.
#[derive(Default)]
pub struct Bars {
    stack: Mutex<Vec<ProgressBar>>,
}

impl Bars {
    fn with_top(&self, f: impl FnOnce(&ProgressBar)) {
        if let Some(bar) = self.stack.lock().ok().as_deref().and_then(|s| s.last()) {
            f(bar);
        }
    }
}

impl Progress for Bars {
    fn start(&self, message: &str, len: u64, unit: &str) {
        let template =
            format!("{{msg}} [{{bar:30}}] {{pos}}/{{len}} {unit}, {{elapsed}}, eta {{eta}}");
        let bar = ProgressBar::new(len).with_style(
            ProgressStyle::with_template(&template)
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_message(message.to_string());
        if let Ok(mut stack) = self.stack.lock() {
            stack.push(bar);
        }
    }

    fn advance(&self, steps: u64) {
        self.with_top(|bar| bar.inc(steps));
    }

    fn finish(&self) {
        if let Some(bar) = self.stack.lock().ok().and_then(|mut s| s.pop()) {
            bar.finish_and_clear();
        }
    }

    fn stage(&self, message: &str) {
        eprintln!("{message}");
    }
}
