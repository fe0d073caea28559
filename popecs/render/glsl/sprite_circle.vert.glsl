#version 330
// Instanced circle: a unit quad per instance, grown by one pixel so the
// antialiased edge is never clipped; the disc is shaded in the fragment shader.
uniform mat4 u_mvp;
uniform float u_pixel;        // world units per pixel

in vec2 in_corner;            // quad corner in [-1, 1]^2
in vec2 i_pos;
in float i_size;              // radius in world units
in vec4 i_color;

out vec2 v_uv;                // 1.0 at the disc's edge
out vec4 v_color;

void main() {
    float r = i_size + 1.5 * u_pixel;
    v_uv = in_corner * (r / i_size);
    v_color = i_color;
    gl_Position = u_mvp * vec4(i_pos + in_corner * r, 0.0, 1.0);
}
