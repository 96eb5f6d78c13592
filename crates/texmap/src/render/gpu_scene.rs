//! A scene on the GPU ([`GpuScene`]): meshes, materials and textures
//! uploaded once, and how its instances are drawn.

use super::pipelines::{material_bind_group, MaterialKind, MaterialLayouts};
use super::textures;
use super::uniforms::{mat4_cols, material_uniform, MaterialUniform, ObjectUniform, OBJECT_STRIDE};
use crate::gpu::vertex::GpuVertex;
use crate::gpu::GpuContext;
use crate::scene::{Camera, Light, Scene};
use crate::surface::SurfaceTechnique;
use crate::{Error, Result};
use glam::{Mat4, Vec3};
use std::collections::HashMap;
use std::sync::Arc;
use wgpu::util::DeviceExt;

/// The layouts a scene's bind groups are made for (a renderer's).
#[derive(Clone, Copy)]
pub(super) struct SceneLayouts<'a> {
    pub(super) object: &'a wgpu::BindGroupLayout,
    pub(super) materials: &'a MaterialLayouts,
}

pub(super) struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) index_count: u32,
    /// The indices in cluster order, for the shadow passes
    /// ([`crate::scene::clusters`]).
    pub(super) caster_indices: wgpu::Buffer,
    /// Each cluster's (first index, index count) and its box in the mesh's
    /// space.
    pub(super) clusters: Vec<((u32, u32), crate::scene::Aabb)>,
    /// A closed, outward-facing surface ([`crate::scene::closed`]).
    pub(super) closed: bool,
}

pub(super) struct GpuMaterial {
    pub(super) name: String,
    pub(super) uniform: wgpu::Buffer,
    pub(super) base: MaterialUniform,
    /// The bind group of techniques that read no baked map.
    pub(super) bind_group: wgpu::BindGroup,
    /// Base colour, normal and height views (bindings 1 to 3).
    pub(super) views: [wgpu::TextureView; 3],
    pub(super) baked: HashMap<String, wgpu::TextureView>,
    /// Bind groups with the baked maps of a technique, by technique name.
    pub(super) with_baked: std::sync::Mutex<HashMap<&'static str, wgpu::BindGroup>>,
    pub(super) double_sided: bool,
}

impl GpuMaterial {
    pub(super) fn kind(&self) -> MaterialKind {
        MaterialKind {
            double_sided: self.double_sided,
            normal_map: self.base.has_normal != 0,
        }
    }

    /// Whether this material has what `technique` requires, as one line
    /// naming the material, the map and the technique.
    pub(super) fn check_needs(&self, technique: SurfaceTechnique) -> Result<()> {
        use crate::surface::MapUse;
        let needs = &technique.descriptor().needs;
        let missing = |what: &str| {
            Err(Error::param(
                "material",
                format!(
                    "'{}' has no {what}, which surface technique '{}' needs",
                    self.name,
                    technique.name()
                ),
            ))
        };
        if needs.height_map == MapUse::Required && self.base.has_height == 0 {
            return missing("height map");
        }
        if needs.normal_map == MapUse::Required && self.base.has_normal == 0 {
            return missing("normal map");
        }
        for map in needs.baked_maps {
            if !self.baked.contains_key(map.name) {
                return missing(&format!("baked '{}' map", map.name));
            }
        }
        Ok(())
    }
}

pub(super) struct GpuInstance {
    pub(super) mesh: usize,
    pub(super) material: usize,
    /// World boxes of its mesh's clusters.
    pub(super) cluster_bounds: Vec<crate::scene::Aabb>,
    /// Its mesh is closed ([`GpuMesh::closed`]) and its transform keeps the
    /// winding (a mirror turns a closed mesh inside out): depth passes may
    /// cull its back faces.
    pub(super) closed: bool,
}

/// A scene's geometry and materials on the GPU.
pub struct GpuScene {
    /// Unique among the scenes of this process ([`Renderer::encode`] checks
    /// it drew the scene it prepared).
    pub(super) id: u64,
    pub(super) meshes: Vec<GpuMesh>,
    pub(super) materials: Vec<GpuMaterial>,
    pub(super) instances: Vec<GpuInstance>,
    /// Kept with the bind group that reads it.
    pub(super) _objects: wgpu::Buffer,
    pub(super) objects_bind_group: wgpu::BindGroup,
    /// The scene's lights, camera and ambient as imported (for defaults).
    pub lights: Vec<Light>,
    pub camera: Option<Camera>,
    pub ambient: Vec3,
    /// World bounds of all instances (shadow maps are fitted to them).
    pub bounds: crate::scene::Aabb,
    /// World bounds of each instance (splits focus on those they hold).
    pub instance_bounds: Vec<crate::scene::Aabb>,
    /// The largest height scale of a material with a height map: how far
    /// relief casters may be pushed from their geometry.
    pub(crate) max_height_scale: f32,
}

impl GpuScene {
    /// The distinct pipeline needs of the scene's materials (one plain
    /// kind for a scene without any, so that shaders are still built and
    /// checked).
    pub(super) fn material_kinds(&self) -> Vec<MaterialKind> {
        let mut kinds: Vec<MaterialKind> = Vec::new();
        for k in self.materials.iter().map(GpuMaterial::kind) {
            if !kinds.contains(&k) {
                kinds.push(k);
            }
        }
        if kinds.is_empty() {
            kinds.push(MaterialKind {
                double_sided: false,
                normal_map: false,
            });
        }
        kinds
    }

    /// Draws the casters `cull` keeps of meshes `sides` takes (no
    /// material), for depth-only passes whose bind group 1 is the object
    /// layout; returns the triangles drawn.
    pub(crate) fn draw_casters(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        cull: &crate::shadow::cull::CasterCull,
        sides: crate::shadow::cull::CasterSides,
    ) -> u64 {
        let mut triangles = 0;
        for (i, inst) in self.instances.iter().enumerate() {
            let mesh = &self.meshes[inst.mesh];
            if !sides.takes(inst.closed) {
                continue;
            }
            let boxes = mesh.clusters.iter().zip(&inst.cluster_bounds);
            let ranges = cull.ranges(boxes.map(|((range, _), b)| (*range, *b)));
            if ranges.is_empty() {
                continue;
            }
            pass.set_bind_group(
                1,
                &self.objects_bind_group,
                &[(i as u64 * OBJECT_STRIDE) as u32],
            );
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.caster_indices.slice(..), wgpu::IndexFormat::Uint32);
            for r in ranges {
                triangles += u64::from(r.len() as u32 / 3);
                pass.draw_indexed(r, 0, 0..1);
            }
        }
        triangles
    }

    /// Draws instance `i` with its object uniform (group 1) and, when
    /// given, a material bind group (group 2).
    pub(super) fn draw_instance(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        i: usize,
        material: Option<&wgpu::BindGroup>,
    ) {
        let mesh = &self.meshes[self.instances[i].mesh];
        pass.set_bind_group(
            1,
            &self.objects_bind_group,
            &[(i as u64 * OBJECT_STRIDE) as u32],
        );
        if let Some(bg) = material {
            pass.set_bind_group(2, bg, &[]);
        }
        pass.set_vertex_buffer(0, mesh.vertices.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
    }

    /// Fails, in one line, when a drawn material lacks a map `technique`
    /// requires (bake them with `surface::at_load` and upload again).
    pub fn check_needs(&self, technique: SurfaceTechnique) -> Result<()> {
        for inst in &self.instances {
            self.materials[inst.material].check_needs(technique)?;
        }
        Ok(())
    }

    /// Writes each material's uniform with the frame's overrides.
    /// Material `index`'s bind group for `technique`: the plain one, or one
    /// with the technique's baked maps at bindings
    /// [`FIRST_BAKED_BINDING`]… (made once per technique).
    pub(super) fn material_bind_group(
        &self,
        ctx: &GpuContext,
        layouts: &MaterialLayouts,
        index: usize,
        technique: SurfaceTechnique,
    ) -> wgpu::BindGroup {
        let m = &self.materials[index];
        let maps = technique.descriptor().needs.baked_maps;
        if maps.is_empty() {
            return m.bind_group.clone();
        }
        let mut groups = m.with_baked.lock().unwrap_or_else(|e| e.into_inner());
        groups
            .entry(technique.name())
            .or_insert_with(|| {
                let baked: Vec<&wgpu::TextureView> =
                    maps.iter().map(|b| &m.baked[b.name]).collect();
                material_bind_group(ctx, layouts, &m.name, &m.uniform, &m.views, &baked)
            })
            .clone()
    }

    /// Uploads every mesh (once per shared mesh), material and texture.
    pub(super) fn upload_with(
        ctx: &GpuContext,
        layouts: SceneLayouts<'_>,
        scene: &Scene,
    ) -> Result<Self> {
        let object_layout = layouts.object;
        let dev = &ctx.device;
        let mut mesh_index: HashMap<*const crate::scene::Mesh, usize> = HashMap::new();
        let mut meshes = Vec::new();
        let mut instances = Vec::new();
        for inst in &scene.instances {
            let key = Arc::as_ptr(&inst.mesh);
            let mi = match mesh_index.get(&key) {
                Some(&i) => i,
                None => {
                    meshes.push(upload_mesh(ctx, &inst.mesh)?);
                    mesh_index.insert(key, meshes.len() - 1);
                    meshes.len() - 1
                }
            };
            if inst.material >= scene.materials.len() {
                return Err(Error::param(
                    "scene",
                    format!(
                        "instance uses material {} of {}",
                        inst.material,
                        scene.materials.len()
                    ),
                ));
            }
            let cluster_bounds = meshes[mi]
                .clusters
                .iter()
                .map(|(_, b)| crate::scene::clusters::world_box(b, &inst.model_to_world))
                .collect();
            let keeps_winding = glam::Mat3::from_mat4(inst.model_to_world).determinant() > 0.0;
            instances.push(GpuInstance {
                mesh: mi,
                material: inst.material,
                cluster_bounds,
                closed: meshes[mi].closed && keeps_winding,
            });
        }
        let mut object_bytes =
            vec![0u8; (scene.instances.len().max(1) as u64 * OBJECT_STRIDE) as usize];
        for (i, inst) in scene.instances.iter().enumerate() {
            let m = inst.model_to_world;
            let n = Mat4::from_mat3(glam::Mat3::from_mat4(m).inverse().transpose());
            let material = scene.materials.get(inst.material).map(material_uniform);
            let relief = material.map_or([0.0; 2], |u| [u.height_scale, u.has_height as f32]);
            let u = ObjectUniform {
                model_to_world: mat4_cols(m),
                normal_to_world: mat4_cols(n),
                shadow_offset: [relief[0], relief[1], 0.0, 0.0],
            };
            let off = i * OBJECT_STRIDE as usize;
            object_bytes[off..off + std::mem::size_of::<ObjectUniform>()]
                .copy_from_slice(bytemuck::bytes_of(&u));
        }
        let objects = dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("object uniforms"),
            contents: &object_bytes,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let objects_bind_group = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("object bind group"),
            layout: object_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &objects,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<ObjectUniform>() as u64),
                }),
            }],
        });
        let mut cache = textures::TextureCache::default();
        let materials = scene
            .materials
            .iter()
            .map(|m| upload_material(ctx, layouts.materials, &mut cache, m))
            .collect::<Result<Vec<_>>>()?;
        ctx.check()?;
        static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        Ok(GpuScene {
            id: NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            meshes,
            materials,
            instances,
            _objects: objects,
            objects_bind_group,
            lights: scene.lights.clone(),
            camera: scene.camera,
            ambient: scene.ambient,
            bounds: scene.bounds(),
            instance_bounds: scene.instance_bounds(),
            max_height_scale: scene
                .materials
                .iter()
                .filter(|m| m.height_map.is_some())
                .map(|m| m.height_scale)
                .fold(0.0, f32::max),
        })
    }
}

pub(super) fn upload_mesh(ctx: &GpuContext, mesh: &crate::scene::Mesh) -> Result<GpuMesh> {
    mesh.validate()?;
    let mut owned;
    let n = mesh.positions.len();
    let mesh = if mesh.tangents.len() != n {
        owned = mesh.clone();
        owned.ensure_tangents();
        &owned
    } else {
        mesh
    };
    let fitted;
    let curvatures = if mesh.curvatures.len() == n {
        &mesh.curvatures
    } else {
        fitted = crate::scene::curvature::fit(mesh);
        &fitted
    };
    let vertices: Vec<GpuVertex> = (0..mesh.positions.len())
        .map(|i| GpuVertex {
            position: mesh.positions[i],
            normal: mesh.normals[i],
            uv: mesh.uvs[i],
            tangent: mesh.tangents[i],
            curvature: curvatures[i],
        })
        .collect();
    let label = "mesh";
    let vb = ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
    let index_buffer = |indices: &[u32], label: &str| {
        let indices = if indices.is_empty() {
            &[0u32, 0, 0][..]
        } else {
            indices
        };
        ctx.device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(indices),
                usage: wgpu::BufferUsages::INDEX,
            })
    };
    let clustered = crate::scene::clusters::cluster(mesh);
    Ok(GpuMesh {
        vertices: vb,
        indices: index_buffer(&mesh.indices, "mesh indices"),
        index_count: mesh.indices.len() as u32,
        caster_indices: index_buffer(&clustered.indices, "mesh caster indices"),
        clusters: clustered
            .clusters
            .iter()
            .map(|c| ((c.first, c.count), c.bounds))
            .collect(),
        closed: crate::scene::closed::is_closed(mesh),
    })
}

pub(super) fn upload_material(
    ctx: &GpuContext,
    layouts: &MaterialLayouts,
    cache: &mut textures::TextureCache,
    m: &crate::scene::Material,
) -> Result<GpuMaterial> {
    let max = ctx.max_texture_dim();
    let base = cache.rgba(
        ctx,
        m.base_color_texture.as_ref(),
        true,
        [255, 255, 255, 255],
        max,
    )?;
    let normal = cache.rgba(
        ctx,
        m.normal_texture.as_ref(),
        false,
        [128, 128, 255, 255],
        max,
    )?;
    let height = cache.height(ctx, m.height_map.as_ref(), max)?;
    let baked = m
        .baked
        .iter()
        .map(|(name, img)| Ok((name.clone(), cache.baked(ctx, img, max)?)))
        .collect::<Result<HashMap<_, _>>>()?;
    if !(m.height_scale.is_finite() && m.height_scale >= 0.0) {
        return Err(Error::param(
            "height scale",
            format!(
                "{} must be finite and >= 0 (material '{}')",
                m.height_scale, m.name
            ),
        ));
    }
    let uniform = material_uniform(m);
    let buf = ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&format!("material '{}' uniform", m.name)),
            contents: bytemuck::bytes_of(&uniform),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
    let views = [base, normal, height];
    let bind_group = material_bind_group(ctx, layouts, &m.name, &buf, &views, &[]);
    Ok(GpuMaterial {
        name: m.name.clone(),
        uniform: buf,
        base: uniform,
        bind_group,
        views,
        baked,
        with_baked: Default::default(),
        double_sided: m.double_sided,
    })
}
