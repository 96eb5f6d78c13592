// The shadow pass: depth from the light, nothing else.

#import texmap::shared::{Object, LightView, VertexIn, caster_position}

@group(0) @binding(0) var<uniform> light: LightView;
@group(1) @binding(0) var<uniform> object: Object;

@vertex
fn vs_depth(v: VertexIn) -> @builtin(position) vec4<f32> {
    return light.world_to_clip * vec4(caster_position(object, v, light.caster), 1.0);
}
