#version 330
// Instanced sprite parts (composite sprites and bubbles): one quad per part,
// its half extents grown by 1.5 pixels so the antialiased edge is never cut;
// the fragment shader cuts the shape (circle, ring, polygon, line) out of it.
uniform mat4 u_mvp;
uniform float u_pixel;        // world units per pixel

in vec2 in_corner;            // quad corner in [-1, 1]^2
in vec2 i_pos;                // the part's centre, world units
in vec2 i_half;               // half length (along its angle) and half width, world units
in float i_rot;               // the part's angle in the world
in vec4 i_color;
in float i_shape;             // 0 circle, 1 ring, 2 polygon, 3 line
in float i_width;             // ring / line thickness, world units
in float i_sides;             // polygon sides

out vec2 v_local;             // position in the part's own frame, world units
flat out vec2 v_half;
flat out vec4 v_color;
flat out int v_shape;
flat out float v_width;
flat out float v_sides;

void main() {
    vec2 grown = i_half + vec2(1.5 * u_pixel);
    v_local = in_corner * grown;
    float c = cos(i_rot);
    float s = sin(i_rot);
    vec2 world = i_pos + vec2(c * v_local.x - s * v_local.y, s * v_local.x + c * v_local.y);
    v_half = i_half;
    v_color = i_color;
    v_shape = int(i_shape + 0.5);
    v_width = i_width;
    v_sides = i_sides;
    gl_Position = u_mvp * vec4(world, 0.0, 1.0);
}
