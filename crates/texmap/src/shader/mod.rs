//! WGSL composition. Shared structs, constants and functions live in WGSL
//! modules with an import path (`texmap::shared`, `texmap::split_moments`,
//! `texmap::shadow_bindings`; a caller adds its own, such as the shadow
//! lookup and its filter), composed by naga_oil (the composer Bevy's
//! renderer is built on, here on the same naga as wgpu 30). Every shader is
//! composed and validated by naga on the CPU before it reaches a device, so
//! `cargo test` checks every variant without a GPU.

use crate::{Error, Result};
use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderDefValue, ShaderLanguage,
    ShaderType,
};
use std::collections::HashMap;

/// The importable modules every shader can use, in dependency order.
const MODULES: &[(&str, &str)] = &[
    ("shader/shared.wgsl", include_str!("shared.wgsl")),
    ("shadow/split.wgsl", include_str!("../shadow/split.wgsl")),
    (
        "shadow/bindings.wgsl",
        include_str!("../shadow/bindings.wgsl"),
    ),
];

/// A module a caller adds to [`MODULES`] for one composition (it starts
/// with `#define_import_path`).
#[derive(Clone, Debug)]
pub struct Module {
    /// Its file, for messages.
    pub file: String,
    pub source: String,
}

/// A composed shader: naga's module, ready for the device or validation.
#[derive(Clone)]
pub struct Composed {
    pub module: naga::Module,
    pub label: String,
}

/// Composes `source` (its own file name `path`, for messages) with every
/// shared module; `defs` are naga_oil shader defs: `NAME` (`#ifdef NAME`)
/// or `NAME=VALUE`, an unsigned integer (`#{NAME}` in the source).
pub fn compose(path: &str, source: &str, defs: &[&str]) -> Result<Composed> {
    compose_from(path, source, defs, None)
}

/// Reads `file` (a path under the crate's `src/`, such as
/// `render/forward.wgsl`) from `dir` when given, else `built_in`: shader
/// hot reload points `dir` at the source tree.
pub fn source(dir: Option<&std::path::Path>, file: &str, built_in: &str) -> Result<String> {
    match dir {
        None => Ok(built_in.to_string()),
        Some(d) => {
            let p = d.join(file);
            std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))
        }
    }
}

/// [`compose`] with the shared modules read from `dir` (see [`source`]).
pub fn compose_from(
    path: &str,
    source_text: &str,
    defs: &[&str],
    dir: Option<&std::path::Path>,
) -> Result<Composed> {
    compose_with(path, source_text, defs, dir, &[])
}

/// [`compose_from`] with `extra` modules added after the shared ones, in
/// their order.
pub fn compose_with(
    path: &str,
    source_text: &str,
    defs: &[&str],
    dir: Option<&std::path::Path>,
    extra: &[Module],
) -> Result<Composed> {
    let source = source_text;
    let mut composer = Composer::default();
    let mut modules = Vec::new();
    for (file, built_in) in MODULES {
        modules.push((file.to_string(), self::source(dir, file, built_in)?));
    }
    modules.extend(extra.iter().map(|m| (m.file.clone(), m.source.clone())));
    for (file, src) in &modules {
        let (file, src) = (file.as_str(), src.as_str());
        let added = composer
            .add_composable_module(ComposableModuleDescriptor {
                source: src,
                file_path: file,
                language: ShaderLanguage::Wgsl,
                ..Default::default()
            })
            .map(|_| ());
        if let Err(e) = added {
            let msg = e.emit_to_string(&composer);
            return Err(Error::Gpu(format!("shader {file}: {msg}")));
        }
    }
    let mut shader_defs = HashMap::new();
    for d in defs {
        let (name, value) = match d.split_once('=') {
            None => (*d, ShaderDefValue::Bool(true)),
            Some((name, v)) => {
                let v = v
                    .parse()
                    .map_err(|_| Error::Gpu(format!("shader {path}: def {d} is not NAME=u32")))?;
                (name, ShaderDefValue::UInt(v))
            }
        };
        shader_defs.insert(name.to_string(), value);
    }
    let module = composer
        .make_naga_module(NagaModuleDescriptor {
            source,
            file_path: path,
            shader_type: ShaderType::Wgsl,
            shader_defs,
            ..Default::default()
        })
        .map_err(|e| Error::Gpu(format!("shader {path}: {}", e.emit_to_string(&composer))))?;
    Ok(Composed {
        module,
        label: format!("{path} {defs:?}"),
    })
}

impl Composed {
    /// Validates the module with naga as a device would, with every check on.
    pub fn validate(&self) -> std::result::Result<naga::valid::ModuleInfo, String> {
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&self.module)
        .map_err(|e| format!("{}: {e:?}", self.label))
    }

    /// The device's shader module.
    pub fn create(self, device: &wgpu::Device) -> wgpu::ShaderModule {
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&self.label),
            source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(self.module)),
        })
    }

    /// The layout naga computed for the struct named `name` (naga_oil
    /// decorates imported names, so the undecorated prefix is matched):
    /// (size, [(member, offset)]).
    pub fn struct_layout(&self, name: &str) -> Option<(u32, Vec<(String, u32)>)> {
        self.module.types.iter().find_map(|(_, ty)| {
            let n = ty.name.as_deref()?;
            let plain = n.split("X_naga_oil").next().unwrap_or(n);
            match &ty.inner {
                naga::TypeInner::Struct { members, span } if plain == name => Some((
                    *span,
                    members
                        .iter()
                        .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                        .collect(),
                )),
                _ => None,
            }
        })
    }

    /// The value of the u32 constant `name` (imported or not).
    pub fn u32_constant(&self, name: &str) -> Option<u32> {
        self.module.constants.iter().find_map(|(_, c)| {
            let n = c.name.as_deref()?;
            if n.split("X_naga_oil").next() != Some(name) {
                return None;
            }
            match self.module.global_expressions[c.init] {
                naga::Expression::Literal(naga::Literal::U32(v)) => Some(v),
                _ => None,
            }
        })
    }
}

/// A built-in shader, which `cargo test` composes and validates on the CPU
/// (`every_*_shader_validates_with_naga`): failing here is a bug in texmap,
/// not in its input.
pub fn builtin(composed: Result<Composed>) -> Composed {
    composed.unwrap_or_else(|e| panic!("built-in shader does not compose: {e}"))
}

/// The values of the u32 constants `names` of the shared module `module`,
/// as naga reads them (for tests that check Rust mirrors of them).
#[cfg(test)]
pub(crate) fn shared_u32_constants(module: &str, names: &[&str]) -> Result<Vec<Option<u32>>> {
    let probe = format!(
        "#import {module}::{{{}}}\n@compute @workgroup_size(1)\nfn probe() {{\n    var v = array<u32, {}>({});\n    v[0] = v[1];\n}}\n",
        names.join(", "),
        names.len(),
        names.join(", ")
    );
    let composed = compose("probe.wgsl", &probe, &[])?;
    Ok(names.iter().map(|n| composed.u32_constant(n)).collect())
}

/// Asserts that the WGSL struct `$wgsl` of a composed module has the size
/// of the Rust type and each listed field at the Rust field's offset.
#[cfg(test)]
macro_rules! assert_layout {
    ($composed:expr, $wgsl:literal, $rust:ty, [$($field:ident),* $(,)?]) => {{
        let (size, members) = $composed
            .struct_layout($wgsl)
            .unwrap_or_else(|| panic!("no struct {} in {}", $wgsl, $composed.label));
        assert_eq!(size as usize, std::mem::size_of::<$rust>(), "size of {}", $wgsl);
        $(
            let offset = members
                .iter()
                .find(|m| m.0 == stringify!($field))
                .unwrap_or_else(|| panic!("{} has no member {}", $wgsl, stringify!($field)))
                .1;
            assert_eq!(
                offset as usize,
                std::mem::offset_of!($rust, $field),
                "{}.{}",
                $wgsl,
                stringify!($field)
            );
        )*
    }};
}
#[cfg(test)]
pub(crate) use assert_layout;
