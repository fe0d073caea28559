#version 330
// One circle per draw call from uniforms: the per-entity baseline path.
uniform mat4 u_mvp;
uniform float u_pixel;
uniform vec2 u_pos;
uniform float u_size;
uniform vec4 u_color;

in vec2 in_corner;

out vec2 v_uv;
out vec4 v_color;

void main() {
    float r = u_size + 1.5 * u_pixel;
    v_uv = in_corner * (r / u_size);
    v_color = u_color;
    gl_Position = u_mvp * vec4(u_pos + in_corner * r, 0.0, 1.0);
}
