//! Helpers shared by the CLI's integration tests.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

#[path = "../../../texmap/tests/common/temp_dir.rs"]
mod temp_dir;
pub use temp_dir::TempDir;

/// A 0700 `XDG_RUNTIME_DIR` for every run (one fixed directory, so that test
/// runs leave no trail of them).
pub fn xdg_runtime_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join("texmap-cli-test-xdg");
        std::fs::create_dir_all(&d).unwrap();
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&d, std::fs::Permissions::from_mode(0o700));
        }
        d
    })
}
