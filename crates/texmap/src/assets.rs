//! The real test data beside the project (`TEXMAP_ASSETS`), and what a test
//! does when it is missing.
//!
//! On a developer's machine without the folder an asset-gated test skips,
//! printing one line. With `TEXMAP_REQUIRE_ASSETS=1` (`.ci/run` sets it
//! whenever `../shared/assets` exists) it fails instead, so that a run
//! whose assets went missing cannot pass every such test by skipping it.
//! Every asset-gated test finds the folder through [`dir`].

use std::ffi::OsStr;
use std::path::PathBuf;

/// Whether missing assets must fail tests: `TEXMAP_REQUIRE_ASSETS` is `1`.
pub fn required() -> bool {
    required_by(std::env::var_os("TEXMAP_REQUIRE_ASSETS").as_deref())
}

fn required_by(require: Option<&OsStr>) -> bool {
    require.is_some_and(|v| v == "1")
}

/// The folder `TEXMAP_ASSETS` names, or `None` after printing `skipped
/// {what}: …` where it is unset or not a folder; panics instead where
/// [`required`].
#[track_caller]
pub fn dir(what: &str) -> Option<PathBuf> {
    let why = match std::env::var_os("TEXMAP_ASSETS").map(PathBuf::from) {
        Some(p) if p.is_dir() => return Some(p),
        Some(p) => format!("TEXMAP_ASSETS folder {} missing", p.display()),
        None => "TEXMAP_ASSETS not set".to_string(),
    };
    if required() {
        panic!("{what}: {why}; TEXMAP_REQUIRE_ASSETS=1 requires the assets, so this fails instead of skipping");
    }
    println!("skipped {what}: {why}");
    None
}

#[cfg(test)]
mod tests {
    use super::required_by;
    use std::ffi::OsStr;

    #[test]
    fn only_require_assets_1_makes_missing_assets_fatal() {
        assert!(!required_by(None));
        assert!(!required_by(Some(OsStr::new("0"))));
        assert!(!required_by(Some(OsStr::new(""))));
        assert!(required_by(Some(OsStr::new("1"))));
    }
}
