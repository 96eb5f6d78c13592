//! Golden-image comparison for tests.
//!
//! [`check`] compares a render with `tests/golden/<name>.png` using FLIP.
//! A missing reference fails; `TEXMAP_UPDATE_GOLDEN=1` writes or replaces
//! references on purpose. On failure the actual image and the FLIP error map
//! are written beside the reference (`<name>.actual.png`, `<name>.diff.png`)
//! and their paths are in the error.

use std::path::{Path, PathBuf};

/// The mean FLIP a golden render may differ by. The goldens were rendered
/// on several machines of one kind (lavapipe, Mesa 22.3.6, different CPUs
/// under it); against renders on another, the largest difference measured
/// was 0.0069 (`shadow-city-point-pcf`), most read 0.0005 to 0.0021, and
/// Vulkan against GL at most 0.0006. A golden that needs more on some
/// platform gets its own tolerance beside its test, with the reason.
pub const TOLERANCE: f32 = 0.01;

/// Environment variable that makes [`check`] write references.
pub const UPDATE_ENV: &str = "TEXMAP_UPDATE_GOLDEN";

/// Outcome of a passing comparison.
#[derive(Debug)]
pub struct GoldenPass {
    pub mean_flip: f32,
    pub updated: bool,
}

/// Compares `actual` with the reference `dir/name.png`; passes when the mean
/// FLIP error is at most `threshold`.
pub fn check(
    dir: &Path,
    name: &str,
    actual: &image::RgbaImage,
    threshold: f32,
) -> Result<GoldenPass, String> {
    let reference_path = dir.join(format!("{name}.png"));
    let actual_path = dir.join(format!("{name}.actual.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    if std::env::var_os(UPDATE_ENV).is_some_and(|v| v != "0") {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        crate::image_io::save_png_atomic(&reference_path, actual).map_err(|e| e.to_string())?;
        let _ = std::fs::remove_file(&actual_path);
        let _ = std::fs::remove_file(&diff_path);
        return Ok(GoldenPass {
            mean_flip: 0.0,
            updated: true,
        });
    }
    let write_actual = || {
        let _ = std::fs::create_dir_all(dir);
        let _ = crate::image_io::save_png_atomic(&actual_path, actual);
    };
    if !reference_path.exists() {
        write_actual();
        return Err(format!(
            "golden image {} is missing; the render is at {} (set {UPDATE_ENV}=1 to create references)",
            reference_path.display(),
            actual_path.display()
        ));
    }
    let reference = crate::image_io::load_rgba(&reference_path).map_err(|e| e.to_string())?;
    let result = match crate::reference::flip(&reference, actual) {
        Ok(r) => r,
        Err(e) => {
            write_actual();
            return Err(format!(
                "{name}: {e}; the render is at {}",
                actual_path.display()
            ));
        }
    };
    if result.mean > threshold {
        write_actual();
        let _ = crate::image_io::save_png_atomic(&diff_path, &result.error_image);
        return Err(format!(
            "{name}: mean FLIP {:.4} exceeds {threshold:.4}; actual {}, difference {}",
            result.mean,
            actual_path.display(),
            diff_path.display()
        ));
    }
    let _ = std::fs::remove_file(&actual_path);
    let _ = std::fs::remove_file(&diff_path);
    Ok(GoldenPass {
        mean_flip: result.mean,
        updated: false,
    })
}

/// The crate's golden directory (`crates/texmap/tests/golden`).
pub fn default_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("golden")
}
