#version 330
// The lit ball of sprite_circle.frag.glsl on a point sprite.
in float v_scale;
in vec4 v_color;

out vec4 f_color;

#include "ball_shading.glsl"

void main() {
    vec2 uv = vec2(gl_PointCoord.x * 2.0 - 1.0, 1.0 - gl_PointCoord.y * 2.0) * v_scale;
    float coverage = ball_coverage(uv);
    if (coverage <= 0.0) {
        discard;
    }
    f_color = shade_ball(uv, v_color, coverage);
}
