//! The surface parameters as the shaders see them: one 32-bit word per
//! parameter of [`ALL_PARAMS`], in its order, packed from the descriptors,
//! and the WGSL struct `SurfaceParams` (module `texmap::surface_params`)
//! generated from the same list. A new parameter is declared once, in
//! `surface/params.rs`; neither the renderer nor any shared WGSL changes.
//!
//! A parameter's WGSL member is its name with dashes as underscores
//! (`min-steps` is `frame.surface.min_steps`): `u32` for integers and
//! switches (0 or 1), `f32` for numbers.

use super::descriptor::{ParamKind, ParamValue};
use super::params::{SurfaceParams, ALL_PARAMS};

/// Words in the block: room for every parameter, a multiple of four (WGSL
/// uniform structs round to 16 bytes). The frame uniform's layout depends
/// on it alone, not on how many parameters there are.
pub const PARAM_WORDS: usize = 16;

/// The packed block, as the frame uniform carries it.
pub type ParamBlock = [u32; PARAM_WORDS];

/// A parameter's WGSL member name.
pub fn member_name(param_name: &str) -> String {
    param_name.replace('-', "_")
}

/// Packs `p` in [`ALL_PARAMS`] order; unused words are zero.
pub fn pack(p: &SurfaceParams) -> ParamBlock {
    let mut block = [0; PARAM_WORDS];
    for (word, param) in block.iter_mut().zip(ALL_PARAMS) {
        *word = match (param.get)(p) {
            ParamValue::U32(v) => v,
            ParamValue::F32(v) => v.to_bits(),
            ParamValue::Bool(v) => v as u32,
        };
    }
    block
}

/// The WGSL module `texmap::surface_params`: the struct `SurfaceParams`,
/// a member for each parameter, padded to [`PARAM_WORDS`] words.
pub fn wgsl_module() -> String {
    let mut src = String::from(
        "#define_import_path texmap::surface_params\n\n\
         // Generated from surface::params::ALL_PARAMS (surface/param_block.rs).\n\
         struct SurfaceParams {\n",
    );
    for param in ALL_PARAMS {
        let ty = match param.kind {
            ParamKind::F32 { .. } => "f32",
            ParamKind::U32 { .. } | ParamKind::Bool => "u32",
        };
        src.push_str(&format!("    {}: {ty},\n", member_name(param.name)));
    }
    // Lettered, not numbered: naga_oil refuses names ending in `_<digits>`.
    for i in ALL_PARAMS.len()..PARAM_WORDS {
        src.push_str(&format!("    spare_{}: u32,\n", (b'a' + i as u8) as char));
    }
    src.push_str("}\n");
    src
}

/// The generated module, ready to add to a composition.
#[cfg(feature = "gpu")]
pub fn shader_module() -> crate::shader::Module {
    crate::shader::Module {
        file: "surface/param_block.rs (generated)".into(),
        source: wgsl_module(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_has_a_word() {
        assert!(ALL_PARAMS.len() <= PARAM_WORDS);
        assert_eq!(PARAM_WORDS % 4, 0);
    }

    /// naga's layout of the generated struct puts each parameter at the
    /// word `pack` writes it to.
    #[cfg(feature = "gpu")]
    #[test]
    fn the_generated_struct_matches_the_packing() {
        let probe = "#import texmap::surface_params::SurfaceParams\n\
                     @group(0) @binding(0) var<uniform> p: SurfaceParams;\n\
                     @compute @workgroup_size(1)\nfn probe() { let x = p.min_steps; }\n";
        let composed =
            crate::shader::compose_with("probe.wgsl", probe, &[], None, &[shader_module()])
                .unwrap();
        let (size, members) = composed.struct_layout("SurfaceParams").unwrap();
        assert_eq!(size as usize, 4 * PARAM_WORDS);
        for (i, param) in ALL_PARAMS.iter().enumerate() {
            let name = member_name(param.name);
            let offset = members.iter().find(|m| m.0 == name).map(|m| m.1);
            assert_eq!(offset, Some(4 * i as u32), "{name}");
        }
    }

    #[test]
    fn packing_follows_the_parameters() {
        let p = SurfaceParams {
            max_steps: 50,
            self_shadow: false,
            shadow_softness: 0.25,
            ..SurfaceParams::default()
        };
        let block = pack(&p);
        let at = |name: &str| ALL_PARAMS.iter().position(|q| q.name == name).unwrap();
        assert_eq!(block[at("max-steps")], 50);
        assert_eq!(block[at("self-shadow")], 0);
        assert_eq!(block[at("depth-write")], 1);
        assert_eq!(f32::from_bits(block[at("softness")]), 0.25);
        assert!(block[ALL_PARAMS.len()..].iter().all(|&w| w == 0));
    }
}
