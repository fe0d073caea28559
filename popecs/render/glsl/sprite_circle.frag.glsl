#version 330
// A lit ball on a quad: diffuse + specular from a fixed upper-left light,
// a soft rim, antialiased edge (see ball_shading.glsl).
in vec2 v_uv;
in vec4 v_color;

out vec4 f_color;

#include "ball_shading.glsl"

void main() {
    float coverage = ball_coverage(v_uv);
    if (coverage <= 0.0) {
        discard;
    }
    f_color = shade_ball(v_uv, v_color, coverage);
}
