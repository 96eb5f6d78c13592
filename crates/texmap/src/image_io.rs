//! Validated image loading and atomic output.
//!
//! Loading: every decoder error, an unreadable or missing file, a truncated
//! file, a zero-sized image or an image over [`MAX_IMAGE_DIM`] texels per side
//! is reported as a one-line [`Error`]; the decoder runs under
//! [`image::Limits`] so a forged header cannot make it allocate gigabytes.
//! The format is guessed from the file's contents, falling back on its
//! extension (TGA has no signature, so a `.tga` name is needed for it).
//!
//! Output: [`write_atomic`] writes to a temporary file next to the target,
//! fsyncs it and renames it over the target, so readers never see a partly
//! written file and a failed write leaves an existing target untouched.

use crate::error::{Error, Result};
use crate::maps::{HeightConvention, HeightMap, RgbaImage};
use image::{DynamicImage, ImageBuffer, ImageError, ImageReader, Luma};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Largest accepted width or height of a decoded image, in texels.
pub const MAX_IMAGE_DIM: u32 = 16384;
/// Largest allocation a decoder may make for one image, in bytes.
pub const MAX_DECODE_ALLOC: u64 = 2 << 30;

/// Makes an error message fit on one line.
fn one_line(s: impl std::fmt::Display) -> String {
    s.to_string()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// Describes a decoder error in one line.
fn describe(err: ImageError) -> String {
    match err {
        ImageError::IoError(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => {
            "truncated or corrupt image data (unexpected end of file)".to_string()
        }
        ImageError::IoError(e) => one_line(format_args!("read error: {e}")),
        ImageError::Decoding(e) => one_line(format_args!("truncated or corrupt image data: {e}")),
        ImageError::Limits(e) => one_line(format_args!(
            "image refused: {e} (limits: {MAX_IMAGE_DIM}x{MAX_IMAGE_DIM} texels, {} MiB decoded)",
            MAX_DECODE_ALLOC >> 20
        )),
        ImageError::Unsupported(e) => one_line(format_args!(
            "unsupported image ({e}); expected PNG, JPEG, TGA or OpenEXR"
        )),
        other => one_line(other),
    }
}

fn open_reader(path: &Path) -> Result<ImageReader<std::io::BufReader<std::fs::File>>> {
    // Opening a directory succeeds on some platforms and fails only on read.
    if path.is_dir() {
        return Err(Error::image(path, "is a directory, not an image file"));
    }
    let reader = ImageReader::open(path).map_err(|e| Error::io(path, e))?;
    let mut reader = reader
        .with_guessed_format()
        .map_err(|e| Error::io(path, e))?;
    if reader.format().is_none() {
        return Err(Error::image(
            path,
            "unrecognised image format (expected PNG, JPEG, TGA or OpenEXR)",
        ));
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_DIM);
    limits.max_image_height = Some(MAX_IMAGE_DIM);
    limits.max_alloc = Some(MAX_DECODE_ALLOC);
    reader.limits(limits);
    Ok(reader)
}

/// Decodes `path` into whatever pixel type it stores, after checking its
/// header for a zero or oversized extent.
fn decode(path: &Path) -> Result<DynamicImage> {
    // Header pass: gives a clear message with the extent before any pixel
    // buffer is allocated.
    let mut header = open_reader(path)?;
    let mut header_limits = image::Limits::default();
    header_limits.max_alloc = Some(MAX_DECODE_ALLOC);
    header.limits(header_limits);
    let (w, h) = header
        .into_dimensions()
        .map_err(|e| Error::image(path, describe(e)))?;
    check_extent(path, w, h)?;

    let img = open_reader(path)?
        .decode()
        .map_err(|e| Error::image(path, describe(e)))?;
    check_extent(path, img.width(), img.height())?;
    Ok(img)
}

fn check_extent(path: &Path, w: u32, h: u32) -> Result<()> {
    if w == 0 || h == 0 {
        return Err(Error::image(path, format!("image has zero size ({w}x{h})")));
    }
    if w > MAX_IMAGE_DIM || h > MAX_IMAGE_DIM {
        return Err(Error::image(
            path,
            format!("image is {w}x{h}, over the limit of {MAX_IMAGE_DIM} texels per side"),
        ));
    }
    Ok(())
}

/// Loads an image as 8-bit RGBA (grey is replicated, a missing alpha is 255,
/// 16-bit and float channels are converted, floats clamped to [0, 1]).
pub fn load_rgba(path: &Path) -> Result<RgbaImage> {
    Ok(decode(path)?.into_rgba8())
}

/// First channel of every texel of `buf` (a raw, interleaved sample buffer
/// with `channels` samples per texel), mapped to f32 by `f`.
fn first_channel<S: Copy>(buf: &[S], channels: usize, f: impl Fn(S) -> f32) -> Vec<f32> {
    buf.chunks_exact(channels).map(|t| f(t[0])).collect()
}

/// Loads a height map, returning values in [0, 1] with white = high.
///
/// Accepts 8- and 16-bit grey, grey-alpha, RGB and RGBA (PNG, JPEG, TGA) and
/// float OpenEXR. Grey images use their grey channel; colour images use the
/// **red** channel (the way height maps are authored: grey stored as RGB, or a
/// height packed in R). Alpha is ignored. 16-bit maps keep their full
/// precision (value / 65535).
///
/// Float maps: NaN or infinite texels are refused (the error counts them);
/// a map with values outside [0, 1] is rescaled so that its min..max maps to
/// 0..1 (with a warning); a constant map is clamped to [0, 1] instead.
///
/// `convention` says how the file runs: with [`HeightConvention::Depth`]
/// (white = deep) the result is `1 - value`. Any extent up to
/// [`MAX_IMAGE_DIM`] is allowed, square or not, power of two or not.
pub fn load_height_map(path: &Path, convention: HeightConvention) -> Result<HeightMap> {
    let img = decode(path)?;
    let (width, height) = (img.width(), img.height());
    let u8f = |s: u8| s as f32 / 255.0;
    let u16f = |s: u16| s as f32 / 65535.0;
    let id = |s: f32| s;
    let (mut values, is_float) = match &img {
        DynamicImage::ImageLuma8(b) => (first_channel(b.as_raw(), 1, u8f), false),
        DynamicImage::ImageLumaA8(b) => (first_channel(b.as_raw(), 2, u8f), false),
        DynamicImage::ImageRgb8(b) => (first_channel(b.as_raw(), 3, u8f), false),
        DynamicImage::ImageRgba8(b) => (first_channel(b.as_raw(), 4, u8f), false),
        DynamicImage::ImageLuma16(b) => (first_channel(b.as_raw(), 1, u16f), false),
        DynamicImage::ImageLumaA16(b) => (first_channel(b.as_raw(), 2, u16f), false),
        DynamicImage::ImageRgb16(b) => (first_channel(b.as_raw(), 3, u16f), false),
        DynamicImage::ImageRgba16(b) => (first_channel(b.as_raw(), 4, u16f), false),
        DynamicImage::ImageRgb32F(b) => (first_channel(b.as_raw(), 3, id), true),
        DynamicImage::ImageRgba32F(b) => (first_channel(b.as_raw(), 4, id), true),
        // Pixel types added to `image` later: go through RGBA f32.
        other => (first_channel(other.to_rgba32f().as_raw(), 4, id), true),
    };
    drop(img);

    if is_float {
        normalise_float_heights(path, &mut values)?;
    }
    if convention == HeightConvention::Depth {
        for v in &mut values {
            *v = 1.0 - *v;
        }
    }
    Ok(HeightMap::new(width, height, values))
}

/// Refuses non-finite values and brings float heights into [0, 1].
fn normalise_float_heights(path: &Path, values: &mut [f32]) -> Result<()> {
    let bad = values.iter().filter(|v| !v.is_finite()).count();
    if bad > 0 {
        return Err(Error::image(
            path,
            format!(
                "height map has {bad} NaN or infinite texel{} (of {})",
                if bad == 1 { "" } else { "s" },
                values.len()
            ),
        ));
    }
    let (min, max) = values
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if min >= 0.0 && max <= 1.0 {
        return Ok(());
    }
    if max > min {
        log::warn!(
            "{}: float height map spans {min}..{max}, outside [0, 1]; rescaling it to 0..1",
            path.display()
        );
        let inv = 1.0 / (max as f64 - min as f64);
        for v in values.iter_mut() {
            *v = (((*v as f64 - min as f64) * inv) as f32).clamp(0.0, 1.0);
        }
    } else {
        log::warn!(
            "{}: constant float height map of value {min}, outside [0, 1]; clamping it",
            path.display()
        );
        for v in values.iter_mut() {
            *v = v.clamp(0.0, 1.0);
        }
    }
    Ok(())
}

/// Checks a texture extent against the device's `max_texture_dimension_2d`.
pub fn check_texture_size(width: u32, height: u32, max_dim: u32) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::param(
            "texture size",
            format!("{width}x{height} has a zero side"),
        ));
    }
    if width > max_dim || height > max_dim {
        return Err(Error::param(
            "texture size",
            format!(
                "{width}x{height} exceeds the device limit of {max_dim} texels per side \
                 (downsize the image, or use a device with a larger max_texture_dimension_2d)"
            ),
        ));
    }
    Ok(())
}

/// Returns `img` unchanged when both sides are within `max_dim`; otherwise
/// downsizes it (keeping its aspect ratio, each side at least 1) so that its
/// longer side is `max_dim`, and logs a warning.
pub fn fit_to_max(img: RgbaImage, max_dim: u32) -> RgbaImage {
    let max_dim = max_dim.max(1);
    let (w, h) = img.dimensions();
    if w <= max_dim && h <= max_dim {
        return img;
    }
    let scale = max_dim as f64 / w.max(h) as f64;
    let nw = ((w as f64 * scale).round() as u32).clamp(1, max_dim);
    let nh = ((h as f64 * scale).round() as u32).clamp(1, max_dim);
    log::warn!(
        "image of {w}x{h} exceeds the texture limit of {max_dim}; downsizing it to {nw}x{nh}"
    );
    image::imageops::resize(&img, nw, nh, image::imageops::FilterType::Triangle)
}

/// Creates `path` and its missing parents as directories.
pub fn ensure_dir(path: &Path) -> Result<()> {
    std::fs::create_dir_all(path).map_err(|e| Error::io(path, e))
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Removes the temporary file unless disarmed.
struct TempGuard<'a>(Option<&'a Path>);

impl Drop for TempGuard<'_> {
    fn drop(&mut self) {
        if let Some(p) = self.0 {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// Writes `bytes` to `path` atomically: into `.{filename}.tmp-{pid}-{n}` in
/// the same directory, fsynced, then renamed over `path`. On any failure the
/// temporary file is removed and an existing `path` is left as it was. The
/// parent directory must exist (see [`ensure_dir`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let file_name = path.file_name().ok_or_else(|| {
        Error::param(
            "output path",
            format!("{} has no file name", path.display()),
        )
    })?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!("parent directory {} does not exist", parent.display()),
            ),
        ));
    }
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(file_name);
    temp_name.push(format!(".tmp-{}-{n}", std::process::id()));
    let temp: PathBuf = parent.join(temp_name);

    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temp)
        .map_err(|e| Error::io(&temp, e))?;
    let mut guard = TempGuard(Some(&temp));
    file.write_all(bytes).map_err(|e| Error::io(&temp, e))?;
    file.sync_all().map_err(|e| Error::io(&temp, e))?;
    drop(file);
    std::fs::rename(&temp, path).map_err(|e| Error::io(path, e))?;
    guard.0 = None;

    // Make the rename itself durable where directories can be synced.
    #[cfg(unix)]
    if let Ok(dir) = std::fs::File::open(parent) {
        let _ = dir.sync_all();
    }
    Ok(())
}

/// Encodes an image buffer as PNG in memory.
fn encode_png<P>(path: &Path, img: &ImageBuffer<P, Vec<P::Subpixel>>) -> Result<Vec<u8>>
where
    P: image::PixelWithColorType,
    [P::Subpixel]: image::EncodableLayout,
{
    let mut buf = Vec::new();
    img.write_with_encoder(image::codecs::png::PngEncoder::new(&mut buf))
        .map_err(|e| Error::image(path, one_line(format_args!("cannot encode PNG: {e}"))))?;
    Ok(buf)
}

/// Encodes `img` as an 8-bit RGBA PNG and writes it with [`write_atomic`].
pub fn save_png_atomic(path: &Path, img: &RgbaImage) -> Result<()> {
    write_atomic(path, &encode_png(path, img)?)
}

/// Encodes `img` as a 16-bit RGBA PNG and writes it with [`write_atomic`].
pub fn save_png16_atomic(path: &Path, img: &ImageBuffer<image::Rgba<u16>, Vec<u16>>) -> Result<()> {
    write_atomic(path, &encode_png(path, img)?)
}

/// Saves a height map as a 16-bit grey PNG with [`write_atomic`].
pub fn save_height_map_png_atomic(path: &Path, h: &HeightMap) -> Result<()> {
    write_atomic(path, &encode_png(path, &height_map_to_image(h))?)
}

/// A height map as a 16-bit grey image (values clamped to [0, 1], white =
/// high), for saving.
pub fn height_map_to_image(h: &HeightMap) -> ImageBuffer<Luma<u16>, Vec<u16>> {
    let raw = h
        .values
        .iter()
        .map(|v| {
            let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
            (v * 65535.0).round() as u16
        })
        .collect();
    ImageBuffer::from_raw(h.width, h.height, raw).expect("height map size matches its values")
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgb, Rgb32FImage, Rgba};

    /// A fresh, empty directory under the system temp dir.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(tag: &str) -> Self {
            static N: AtomicU64 = AtomicU64::new(0);
            let n = N.fetch_add(1, Ordering::Relaxed);
            let p = std::env::temp_dir()
                .join(format!("texmap-image_io-{tag}-{}-{n}", std::process::id()));
            let _ = std::fs::remove_dir_all(&p);
            std::fs::create_dir_all(&p).unwrap();
            TempDir(p)
        }
        fn path(&self, name: &str) -> PathBuf {
            self.0.join(name)
        }
        fn entries(&self) -> Vec<String> {
            let mut v: Vec<String> = std::fs::read_dir(&self.0)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            v.sort();
            v
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn assert_one_line(e: &Error) {
        let s = e.to_string();
        assert!(!s.contains('\n'), "multi-line error: {s:?}");
        assert!(!s.is_empty());
    }

    fn sample_png() -> Vec<u8> {
        let img = RgbaImage::from_fn(64, 48, |x, y| Rgba([(x * 4) as u8, (y * 5) as u8, 7, 255]));
        encode_png(Path::new("mem.png"), &img).unwrap()
    }

    #[test]
    fn missing_file_is_an_io_error() {
        let d = TempDir::new("missing");
        let e = load_rgba(&d.path("nope.png")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }), "{e}");
        assert!(e.to_string().contains("nope.png"), "{e}");
        assert_one_line(&e);
        let e = load_height_map(&d.path("nope.png"), HeightConvention::Height).unwrap_err();
        assert!(matches!(e, Error::Io { .. }), "{e}");
    }

    #[test]
    fn directory_is_refused() {
        let d = TempDir::new("dir");
        let e = load_rgba(&d.0).unwrap_err();
        assert_one_line(&e);
    }

    #[test]
    fn garbage_bytes_are_refused() {
        let d = TempDir::new("garbage");
        for name in ["garbage.bin", "garbage.png", "garbage.tga", "garbage.exr"] {
            let p = d.path(name);
            std::fs::write(&p, b"this is certainly not an image file, just some text\n").unwrap();
            let e = load_rgba(&p).unwrap_err();
            assert!(matches!(e, Error::Image { .. }), "{name}: {e}");
            assert_one_line(&e);
        }
        let p = d.path("empty.png");
        std::fs::write(&p, b"").unwrap();
        assert_one_line(&load_rgba(&p).unwrap_err());
    }

    #[test]
    fn truncated_png_is_refused() {
        let d = TempDir::new("trunc");
        let png = sample_png();
        let p = d.path("ok.png");
        std::fs::write(&p, &png).unwrap();
        assert_eq!(load_rgba(&p).unwrap().dimensions(), (64, 48));

        let p = d.path("half.png");
        std::fs::write(&p, &png[..png.len() / 2]).unwrap();
        let e = load_rgba(&p).unwrap_err();
        assert!(matches!(e, Error::Image { .. }), "{e}");
        assert_one_line(&e);
        let e = load_height_map(&p, HeightConvention::Height).unwrap_err();
        assert_one_line(&e);
    }

    #[test]
    fn huge_header_is_refused_without_allocating() {
        // A valid PNG signature and IHDR claiming 100000 x 100000 texels.
        let d = TempDir::new("huge");
        let mut png = sample_png();
        // IHDR data starts at byte 16: width (4 bytes BE), height (4 bytes BE).
        png[16..20].copy_from_slice(&100_000u32.to_be_bytes());
        png[20..24].copy_from_slice(&100_000u32.to_be_bytes());
        // Fix the IHDR CRC (over type + data, bytes 12..29).
        let crc = crc32(&png[12..29]);
        png[29..33].copy_from_slice(&crc.to_be_bytes());
        let p = d.path("huge.png");
        std::fs::write(&p, &png).unwrap();
        let e = load_rgba(&p).unwrap_err();
        assert_one_line(&e);
        assert!(e.to_string().contains("100000"), "{e}");
    }

    fn crc32(data: &[u8]) -> u32 {
        let mut crc = 0xFFFF_FFFFu32;
        for &b in data {
            crc ^= b as u32;
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }

    #[test]
    fn sixteen_bit_png_keeps_precision() {
        let d = TempDir::new("16bit");
        let img = ImageBuffer::<Luma<u16>, Vec<u16>>::from_fn(5, 3, |x, y| {
            Luma([30000 + (y * 5 + x) as u16])
        });
        let p = d.path("h16.png");
        std::fs::write(&p, encode_png(&p, &img).unwrap()).unwrap();
        let h = load_height_map(&p, HeightConvention::Height).unwrap();
        assert_eq!((h.width, h.height), (5, 3));
        for (i, &v) in h.values.iter().enumerate() {
            assert_eq!(v, (30000 + i as u16) as f32 / 65535.0);
        }
        for w in h.values.windows(2) {
            assert!(w[1] > w[0], "adjacent 16-bit values merged: {w:?}");
        }
        // Round trip through the 16-bit saver.
        let p2 = d.path("h16-out.png");
        save_height_map_png_atomic(&p2, &h).unwrap();
        assert_eq!(load_height_map(&p2, HeightConvention::Height).unwrap(), h);
        assert_eq!(height_map_to_image(&h), img);
    }

    #[test]
    fn colour_map_uses_red_channel_and_depth_inverts() {
        let d = TempDir::new("red");
        let img = RgbaImage::from_fn(3, 2, |x, y| Rgba([(x * 100 + y) as u8, 9, 200, 17]));
        let p = d.path("c.png");
        save_png_atomic(&p, &img).unwrap();
        let h = load_height_map(&p, HeightConvention::Height).unwrap();
        let dep = load_height_map(&p, HeightConvention::Depth).unwrap();
        for y in 0..2u32 {
            for x in 0..3u32 {
                let i = (y * 3 + x) as usize;
                let want = (x * 100 + y) as f32 / 255.0;
                assert_eq!(h.values[i], want);
                assert!((dep.values[i] - (1.0 - want)).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn non_square_grey_map_loads() {
        let d = TempDir::new("nsq");
        let img = image::GrayImage::from_fn(7, 3, |x, _| Luma([(x * 30) as u8]));
        let p = d.path("g.png");
        img.save(&p).unwrap();
        let h = load_height_map(&p, HeightConvention::Height).unwrap();
        assert_eq!((h.width, h.height), (7, 3));
        assert_eq!(h.values[6], 180.0 / 255.0);
    }

    fn write_exr(p: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> f32) {
        let img = Rgb32FImage::from_fn(w, h, |x, y| {
            let v = f(x, y);
            Rgb([v, 0.25, 0.5])
        });
        DynamicImage::ImageRgb32F(img).save(p).unwrap();
    }

    #[test]
    fn exr_with_nan_is_refused() {
        let d = TempDir::new("nan");
        let p = d.path("nan.exr");
        write_exr(&p, 4, 4, |x, y| match (x, y) {
            (1, 1) | (2, 3) => f32::NAN,
            (3, 0) => f32::INFINITY,
            _ => 0.5,
        });
        let e = load_height_map(&p, HeightConvention::Height).unwrap_err();
        assert_one_line(&e);
        assert!(e.to_string().contains("3 NaN or infinite"), "{e}");
    }

    #[test]
    fn exr_in_range_is_kept_and_out_of_range_is_rescaled() {
        let d = TempDir::new("exr");
        let p = d.path("ok.exr");
        write_exr(&p, 4, 2, |x, y| (x + 4 * y) as f32 / 8.0);
        let h = load_height_map(&p, HeightConvention::Height).unwrap();
        for (i, &v) in h.values.iter().enumerate() {
            assert_eq!(v, i as f32 / 8.0);
        }

        let p = d.path("wide.exr");
        write_exr(&p, 4, 1, |x, _| -2.0 + 2.0 * x as f32); // -2, 0, 2, 4
        let h = load_height_map(&p, HeightConvention::Height).unwrap();
        let want = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
        for (v, w) in h.values.iter().zip(want) {
            assert!((v - w).abs() < 1e-6, "{:?}", h.values);
        }
        let dep = load_height_map(&p, HeightConvention::Depth).unwrap();
        assert!((dep.values[0] - 1.0).abs() < 1e-6 && dep.values[3].abs() < 1e-6);

        let p = d.path("const.exr");
        write_exr(&p, 2, 2, |_, _| 7.0);
        let h = load_height_map(&p, HeightConvention::Height).unwrap();
        assert!(h.values.iter().all(|&v| v == 1.0));
    }

    #[test]
    fn texture_size_checks() {
        assert!(check_texture_size(8192, 8192, 8192).is_ok());
        assert!(check_texture_size(1, 8192, 8192).is_ok());
        let e = check_texture_size(8193, 16, 8192).unwrap_err();
        assert!(e.to_string().contains("8193x16"), "{e}");
        assert!(e.to_string().contains("8192"), "{e}");
        assert!(check_texture_size(0, 16, 8192).is_err());
    }

    #[test]
    fn fit_to_max_downsizes_keeping_aspect() {
        let img = RgbaImage::from_pixel(400, 100, Rgba([10, 20, 30, 255]));
        let same = fit_to_max(img.clone(), 400);
        assert_eq!(same.dimensions(), (400, 100));
        let small = fit_to_max(img, 200);
        assert_eq!(small.dimensions(), (200, 50));
        assert_eq!(*small.get_pixel(100, 25), Rgba([10, 20, 30, 255]));
        let thin = fit_to_max(RgbaImage::new(1000, 1), 10);
        assert_eq!(thin.dimensions(), (10, 1));
    }

    #[test]
    fn write_atomic_replaces_and_leaves_no_temp() {
        let d = TempDir::new("atomic");
        let p = d.path("out.bin");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        assert_eq!(d.entries(), vec!["out.bin".to_string()]);

        let png = d.path("img.png");
        let img = RgbaImage::from_fn(5, 4, |x, y| Rgba([x as u8, y as u8, 3, 200]));
        save_png_atomic(&png, &img).unwrap();
        assert_eq!(load_rgba(&png).unwrap(), img);
        assert_eq!(
            d.entries(),
            vec!["img.png".to_string(), "out.bin".to_string()]
        );
    }

    #[test]
    fn write_atomic_failures_leave_target_and_no_temp() {
        let d = TempDir::new("atomic-fail");
        // Missing parent directory: an error naming it, nothing created.
        let missing = d.path("no-such-dir").join("out.png");
        let e = write_atomic(&missing, b"x").unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
        assert_one_line(&e);
        assert!(d.entries().is_empty());

        // Target is a directory with contents: untouched, no temp left.
        let target = d.path("target");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), b"keep").unwrap();
        let e = write_atomic(&target, b"x").unwrap_err();
        assert_one_line(&e);
        assert_eq!(d.entries(), vec!["target".to_string()]);
        assert_eq!(std::fs::read(target.join("keep")).unwrap(), b"keep");

        // An encode failure (zero-sized image) leaves an existing file as is.
        let p = d.path("kept.png");
        std::fs::write(&p, b"old").unwrap();
        let _ = save_png_atomic(&p, &RgbaImage::new(0, 0));
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(
            d.entries(),
            vec!["kept.png".to_string(), "target".to_string()]
        );

        // ensure_dir makes the missing parent; then the write succeeds.
        ensure_dir(missing.parent().unwrap()).unwrap();
        write_atomic(&missing, b"x").unwrap();
        assert_eq!(std::fs::read(&missing).unwrap(), b"x");
    }

    #[test]
    fn zero_size_image_is_refused() {
        // PNG with a 0-width IHDR.
        let d = TempDir::new("zero");
        let mut png = sample_png();
        png[16..20].copy_from_slice(&0u32.to_be_bytes());
        let crc = crc32(&png[12..29]);
        png[29..33].copy_from_slice(&crc.to_be_bytes());
        let p = d.path("zero.png");
        std::fs::write(&p, &png).unwrap();
        let e = load_rgba(&p).unwrap_err();
        assert_one_line(&e);
    }
}
