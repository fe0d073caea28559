#version 330
// Sprite parts on quads: the shape is cut out by its signed distance (sprite_part_shapes.glsl).
uniform float u_pixel;

in vec2 v_local;
flat in vec2 v_half;
flat in vec4 v_color;
flat in int v_shape;
flat in float v_width;
flat in float v_sides;

out vec4 f_color;

#include "sprite_part_shapes.glsl"

void main() {
    f_color = part_color(v_local, v_half, v_color, v_shape, v_width, v_sides, u_pixel);
}
