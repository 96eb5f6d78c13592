#define_import_path texmap::shared

// Structs, constants and the vertex transform every texmap shader shares.
// Each uniform struct mirrors a Rust struct; `shader::tests` checks that
// their sizes and offsets agree.

// What a shadow map's light is (`ShadowParams.light.w`).
const SHADOW_LIGHT_DIRECTIONAL: u32 = 0u;
const SHADOW_LIGHT_SPOT: u32 = 1u;
const SHADOW_LIGHT_POINT: u32 = 2u;

// One instance (group 1, dynamic offset), for every pass.
struct Object {
    model_to_world: mat4x4<f32>,
    // Inverse-transpose of model_to_world's upper 3x3, in a 4x4.
    normal_to_world: mat4x4<f32>,
    // x: the depth of the object's relief (its material's height scale, in
    // world units), y: 1 where its material has a height map. Shadow passes
    // push such casters along their normals to the bottom of their relief
    // for displacing techniques (`LightView.caster`).
    shadow_offset: vec4<f32>,
}

// A shadow filter's parameters (`shadow::filters::FilterBlock`), packed
// by its descriptor; each filter's WGSL says what its members hold.
struct FilterParams {
    a: vec4<f32>,
    b: vec4<f32>,
}

// One view of a shadow pass.
struct LightView {
    world_to_clip: mat4x4<f32>,
    // Perspective lights: position and 1 / far (w = 0: directional).
    light: vec4<f32>,
    // x: 1 where casters with a height map are pushed to the bottom of their
    // relief (the frame's technique displaces); y: the frame's height scale
    // for every material (negative: each material's own).
    caster: vec4<f32>,
}

// The one vertex layout (`render::vertex::GpuVertex`).
struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) tangent: vec4<f32>,
    // Quadric (a, b) of curved relief mapping, 1 / model units.
    @location(4) curvature: vec2<f32>,
}

fn world_position(o: Object, v: VertexIn) -> vec3<f32> {
    return (o.model_to_world * vec4(v.position, 1.0)).xyz;
}

fn world_normal(o: Object, v: VertexIn) -> vec3<f32> {
    return (o.normal_to_world * vec4(v.normal, 0.0)).xyz;
}

// A shadow caster's vertex: pushed along its normal by the object's shadow
// offset.
fn caster_position(o: Object, v: VertexIn, caster: vec4<f32>) -> vec3<f32> {
    let n = normalize(world_normal(o, v) + vec3(1e-12));
    return world_position(o, v) + n * caster_offset(o, caster);
}

// How far a caster is pushed along its normal (`LightView.caster`).
fn caster_offset(o: Object, caster: vec4<f32>) -> f32 {
    if caster.x == 0.0 || o.shadow_offset.y == 0.0 {
        return 0.0;
    }
    return -select(o.shadow_offset.x, caster.y, caster.y >= 0.0);
}
