//! Buffers and accessors: loading a file's buffers (GLB chunk, `data:`,
//! `file:` and relative URIs) and reading accessors out of them by hand
//! (not with the gltf crate's reader, which asserts on malformed input),
//! with every range checked.

use gltf::accessor::{DataType, Dimensions};
use std::path::{Path, PathBuf};

/// Accessors without a buffer view (all zeros, maybe sparse) may not ask for
/// more than this many bytes.
const MAX_ZERO_ACCESSOR_BYTES: usize = 1 << 30;

pub(super) fn load_buffers(
    doc: &gltf::Document,
    base: &Path,
    mut blob: Option<Vec<u8>>,
) -> std::result::Result<Vec<Vec<u8>>, String> {
    let mut out = Vec::new();
    for buffer in doc.buffers() {
        let i = buffer.index();
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                format!("buffer {i} refers to a GLB binary chunk that is missing")
            })?,
            gltf::buffer::Source::Uri(uri) => {
                read_uri(uri, base).map_err(|e| format!("buffer {i}: {e}"))?
            }
        };
        if data.len() < buffer.length() {
            return Err(format!(
                "buffer {i} has {} bytes but declares {}",
                data.len(),
                buffer.length()
            ));
        }
        out.push(data);
    }
    Ok(out)
}

/// Reads a `data:` URI, a `file:` URI or a path relative to `base`.
pub(super) fn read_uri(uri: &str, base: &Path) -> std::result::Result<Vec<u8>, String> {
    if uri.starts_with("data:") {
        if !uri.contains(";base64,") {
            return Err("data URI is not base64".into());
        }
        return gltf::buffer::Data::from_source(gltf::buffer::Source::Uri(uri), None)
            .map(|d| d.0)
            .map_err(|e| format!("bad data URI: {e}"));
    }
    let file: PathBuf = if let Some(rest) = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))
    {
        PathBuf::from(percent_decode(rest)?)
    } else if uri.contains(':') {
        let scheme = uri.split(':').next().unwrap_or_default();
        return Err(format!("unsupported URI scheme {scheme:?}"));
    } else {
        base.join(percent_decode(uri)?)
    };
    std::fs::read(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))
}

/// Decodes `%XX` escapes of a relative URI.
pub(super) fn percent_decode(s: &str) -> std::result::Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if b[i] == b'%' && i + 2 < b.len() {
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8(out).map_err(|_| format!("URI {s:?} is not UTF-8 after decoding"))
}

/// Byte range of a buffer view.
pub(super) fn view_bytes<'b>(
    view: &gltf::buffer::View,
    buffers: &'b [Vec<u8>],
) -> std::result::Result<&'b [u8], String> {
    let b = view.buffer().index();
    let buf = buffers
        .get(b)
        .ok_or_else(|| format!("buffer view {} refers to missing buffer {b}", view.index()))?;
    let start = view.offset();
    let end = start.checked_add(view.length());
    end.and_then(|end| buf.get(start..end)).ok_or_else(|| {
        format!(
            "buffer view {} (offset {start}, length {}) exceeds buffer {b} ({} bytes)",
            view.index(),
            view.length(),
            buf.len()
        )
    })
}

/// `count` elements of `elem` bytes at `offset`, `stride` apart, tightly packed.
fn gather(data: &[u8], offset: usize, stride: usize, elem: usize, count: usize) -> Option<Vec<u8>> {
    if count == 0 {
        return Some(Vec::new());
    }
    let end = stride
        .checked_mul(count - 1)?
        .checked_add(offset)?
        .checked_add(elem)?;
    if end > data.len() {
        return None;
    }
    if stride == elem {
        return Some(data[offset..end].to_vec());
    }
    let mut out = Vec::with_capacity(count * elem);
    for k in 0..count {
        let s = offset + k * stride;
        out.extend_from_slice(&data[s..s + elem]);
    }
    Some(out)
}

/// An accessor's elements, tightly packed, with sparse substitution applied.
fn accessor_bytes(
    acc: &gltf::Accessor,
    buffers: &[Vec<u8>],
) -> std::result::Result<Vec<u8>, String> {
    let i = acc.index();
    let count = acc.count();
    let elem = acc.size();
    if count == 0 {
        return Err(format!("accessor {i} is empty"));
    }
    let total = count
        .checked_mul(elem)
        .ok_or_else(|| format!("accessor {i} is too large"))?;
    let mut out = match acc.view() {
        Some(view) => {
            let data = view_bytes(&view, buffers)?;
            let stride = view.stride().unwrap_or(elem);
            if stride < elem {
                return Err(format!(
                    "accessor {i}: byte stride {stride} is below its element size {elem}"
                ));
            }
            gather(data, acc.offset(), stride, elem, count).ok_or_else(|| {
                format!(
                    "accessor {i} ({count} x {elem} bytes at offset {}, stride {stride}) reads past buffer view {} ({} bytes)",
                    acc.offset(),
                    view.index(),
                    data.len()
                )
            })?
        }
        None if total <= MAX_ZERO_ACCESSOR_BYTES => vec![0u8; total],
        None => return Err(format!("accessor {i} without a buffer view is too large")),
    };
    if let Some(sparse) = acc.sparse() {
        let n = sparse.count();
        let ind = sparse.indices();
        let isize = match ind.index_type() {
            gltf::accessor::sparse::IndexType::U8 => 1,
            gltf::accessor::sparse::IndexType::U16 => 2,
            gltf::accessor::sparse::IndexType::U32 => 4,
        };
        let bad = || format!("accessor {i}: sparse data reads past its buffer view");
        let idx = gather(
            view_bytes(&ind.view(), buffers)?,
            ind.offset(),
            isize,
            isize,
            n,
        )
        .ok_or_else(bad)?;
        let vals = sparse.values();
        let val = gather(
            view_bytes(&vals.view(), buffers)?,
            vals.offset(),
            elem,
            elem,
            n,
        )
        .ok_or_else(bad)?;
        for k in 0..n {
            let at = match isize {
                1 => idx[k] as usize,
                2 => u16::from_le_bytes([idx[2 * k], idx[2 * k + 1]]) as usize,
                _ => {
                    u32::from_le_bytes([idx[4 * k], idx[4 * k + 1], idx[4 * k + 2], idx[4 * k + 3]])
                        as usize
                }
            };
            if at >= count {
                return Err(format!(
                    "accessor {i}: sparse index {at} out of range for {count} elements"
                ));
            }
            out[at * elem..(at + 1) * elem].copy_from_slice(&val[k * elem..(k + 1) * elem]);
        }
    }
    Ok(out)
}

/// One component as f32, with glTF's normalisation of integer types.
fn component(b: &[u8], ty: DataType, normalized: bool) -> f32 {
    match ty {
        DataType::I8 => {
            let v = b[0] as i8 as f32;
            if normalized {
                (v / 127.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::U8 => {
            let v = b[0] as f32;
            if normalized {
                v / 255.0
            } else {
                v
            }
        }
        DataType::I16 => {
            let v = i16::from_le_bytes([b[0], b[1]]) as f32;
            if normalized {
                (v / 32767.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::U16 => {
            let v = u16::from_le_bytes([b[0], b[1]]) as f32;
            if normalized {
                v / 65535.0
            } else {
                v
            }
        }
        DataType::U32 => {
            let v = u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32;
            if normalized {
                v / u32::MAX as f32
            } else {
                v
            }
        }
        DataType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
    }
}

/// Reads a VECn accessor as f32 arrays, rejecting non-finite values.
pub(super) fn read_floats<const N: usize>(
    acc: &gltf::Accessor,
    buffers: &[Vec<u8>],
    what: &str,
) -> std::result::Result<Vec<[f32; N]>, String> {
    let dims = acc.dimensions();
    if dims.multiplicity() != N
        || matches!(dims, Dimensions::Mat2 | Dimensions::Mat3 | Dimensions::Mat4)
    {
        return Err(format!(
            "{what} accessor {} is {dims:?}, expected {N} components",
            acc.index()
        ));
    }
    let ty = acc.data_type();
    let cs = ty.size();
    let normalized = acc.normalized();
    let data = accessor_bytes(acc, buffers)?;
    let out: Vec<[f32; N]> = data
        .chunks_exact(cs * N)
        .map(|e| std::array::from_fn(|c| component(&e[c * cs..], ty, normalized)))
        .collect();
    if out.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format!(
            "{what} accessor {} holds non-finite values",
            acc.index()
        ));
    }
    Ok(out)
}

pub(super) fn read_indices(
    acc: &gltf::Accessor,
    buffers: &[Vec<u8>],
) -> std::result::Result<Vec<u32>, String> {
    let i = acc.index();
    if acc.dimensions() != Dimensions::Scalar {
        return Err(format!("index accessor {i} is not SCALAR"));
    }
    let ty = acc.data_type();
    let data = accessor_bytes(acc, buffers)?;
    Ok(match ty {
        DataType::U8 => data.iter().map(|&v| v as u32).collect(),
        DataType::U16 => data
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes([c[0], c[1]]) as u32)
            .collect(),
        DataType::U32 => data
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
        other => return Err(format!("index accessor {i} has component type {other:?}")),
    })
}
