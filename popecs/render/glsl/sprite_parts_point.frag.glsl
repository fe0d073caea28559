#version 330
// The shapes of sprite_parts.frag.glsl on a point sprite.
uniform float u_pixel;

flat in float v_reach;
flat in vec2 v_half;
flat in vec4 v_color;
flat in int v_shape;
flat in float v_width;
flat in float v_sides;
flat in vec2 v_axis;

out vec4 f_color;

#include "sprite_part_shapes.glsl"

void main() {
    vec2 world = vec2(gl_PointCoord.x * 2.0 - 1.0, 1.0 - gl_PointCoord.y * 2.0) * v_reach;  // y up
    vec2 local = vec2(dot(world, v_axis), dot(world, vec2(-v_axis.y, v_axis.x)));        // turned back
    f_color = part_color(local, v_half, v_color, v_shape, v_width, v_sides, u_pixel);
}
