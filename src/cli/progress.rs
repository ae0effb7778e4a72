//! Progress bars on stderr for long runs, drawn only on a terminal.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar of `len` steps described by `what`; hidden with `quiet` or when stderr is not a
/// terminal (so scripts and tests see no escape codes).
pub fn progress(len: u64, what: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(s) = ProgressStyle::with_template(&format!(
        "{{msg:32}} [{{bar:30}}] {{pos}}/{{len}} {what}, {{eta}}"
    )) {
        pb.set_style(s.progress_chars("=> "));
    }
    pb
}
