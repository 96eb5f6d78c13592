//! What a GPU test does when it finds no adapter.
//!
//! On a developer's machine without a driver it skips, printing one line.
//! In CI (`CI` set to any non-empty value) or with `TEXMAP_REQUIRE_GPU=1` it
//! fails instead, so that a machine whose drivers went missing cannot pass
//! every GPU test by skipping it. Every test that skips for lack of an
//! adapter goes through [`no_adapter`].

/// Whether a missing adapter must fail tests: `CI` is set and not empty, or
/// `TEXMAP_REQUIRE_GPU` is `1`.
pub fn adapter_required() -> bool {
    required_by(
        std::env::var_os("CI").as_deref(),
        std::env::var_os("TEXMAP_REQUIRE_GPU").as_deref(),
    )
}

fn required_by(ci: Option<&std::ffi::OsStr>, require_gpu: Option<&std::ffi::OsStr>) -> bool {
    ci.is_some_and(|v| !v.is_empty()) || require_gpu.is_some_and(|v| v == "1")
}

/// Reports that `what` (a test, or a part of one) found no adapter because
/// of `why`: panics where [`adapter_required`], else prints
/// `skipped {what}: no GPU adapter ({why})` and returns, and the caller
/// returns from the test.
#[track_caller]
pub fn no_adapter(what: &str, why: &str) {
    if adapter_required() {
        panic!(
            "{what}: no GPU adapter ({why}); CI or TEXMAP_REQUIRE_GPU=1 requires one, \
             so this fails instead of skipping"
        );
    }
    println!("skipped {what}: no GPU adapter ({why})");
}

#[cfg(test)]
mod tests {
    use super::required_by;
    use std::ffi::OsStr;

    #[test]
    fn ci_or_require_gpu_make_a_missing_adapter_fatal() {
        let s = |v: &'static str| Some(OsStr::new(v));
        assert!(!required_by(None, None));
        assert!(!required_by(s(""), None));
        assert!(required_by(s("true"), None));
        assert!(required_by(s("1"), None));
        assert!(required_by(None, s("1")));
        assert!(!required_by(None, s("0")));
        assert!(!required_by(s(""), s("")));
    }
}
