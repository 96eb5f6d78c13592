//! The spinner of the gallery's stages without a count known up front (the
//! shadow sections): the step it is on and the time the stage has taken.
//! Like the other bars it draws only where stderr is a terminal.

use indicatif::{ProgressBar, ProgressStyle};
use std::time::Duration;

/// A spinner headed `stage`; `set_message` names the step.
pub(super) fn spinner(stage: &str) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {prefix}: {wide_msg} {elapsed}")
            .expect("a valid template"),
    );
    bar.set_prefix(stage.to_string());
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

/// An `eval shadow` progress callback that shows its steps under `part`.
pub(super) fn steps<'a>(bar: &'a ProgressBar, part: &'a str) -> impl FnMut(&str) + 'a {
    move |m| bar.set_message(format!("{part}: {m}"))
}
