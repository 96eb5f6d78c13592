//! Shared test helpers: a temporary directory ([`TempDir`]), and for GPU
//! tests one context per test binary, used by one test at a time so that
//! recorded GPU errors belong to the test that made them.
#![allow(dead_code)]

mod temp_dir;
#[allow(unused_imports)] // Only the tests that write files use it.
pub use temp_dir::TempDir;

use std::sync::{Mutex, MutexGuard, OnceLock};
use texmap::gpu::{BackendChoice, GpuContext};

static GPU: OnceLock<Result<GpuContext, String>> = OnceLock::new();
static LOCK: Mutex<()> = Mutex::new(());

/// The shared context and a guard, or `None` when there is no adapter
/// (after one "skipped" line; in CI a failure, see
/// [`texmap::gpu::require::no_adapter`]).
pub fn gpu() -> Option<(&'static GpuContext, MutexGuard<'static, ()>)> {
    let guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let ctx = GPU.get_or_init(|| match GpuContext::new(BackendChoice::Auto) {
        Ok(ctx) => Ok(ctx),
        Err(texmap::Error::NoAdapter(why)) => Err(why),
        Err(e) => panic!("opening the GPU failed: {e}"),
    });
    match ctx {
        Ok(ctx) => {
            ctx.check()
                .expect("a GPU error was left over from an earlier test");
            Some((ctx, guard))
        }
        Err(why) => {
            let test = std::thread::current();
            texmap::gpu::require::no_adapter(test.name().unwrap_or("GPU test"), why);
            None
        }
    }
}

/// The assets folder from `TEXMAP_ASSETS`, or `None` after printing one
/// line (a failure with `TEXMAP_REQUIRE_ASSETS=1`, see [`texmap::assets`]).
pub fn assets() -> Option<std::path::PathBuf> {
    let test = std::thread::current();
    texmap::assets::dir(test.name().unwrap_or("asset test"))
}
