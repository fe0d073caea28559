#version 330
// Instanced-free fast path for circles up to the point-size limit: one point
// sprite per circle (one vertex instead of a 4-vertex quad), sized in pixels.
uniform mat4 u_mvp;
uniform float u_pixel;        // world units per pixel

in vec2 i_pos;
in float i_size;              // radius in world units
in vec4 i_color;

out float v_scale;            // padded radius / radius: maps point coords to the disc
out vec4 v_color;

void main() {
    float r = i_size + 1.5 * u_pixel;
    v_scale = r / i_size;
    v_color = i_color;
    gl_PointSize = 2.0 * r / u_pixel;
    gl_Position = u_mvp * vec4(i_pos, 0.0, 1.0);
}
