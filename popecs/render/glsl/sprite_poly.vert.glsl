#version 330
// Instanced polygon mesh (regular n-gon or custom): mesh vertices in unit
// space are rotated, scaled by the instance size and moved to its position.
uniform mat4 u_mvp;

in vec2 in_pos;               // mesh vertex, unit radius
in float in_shade;            // 1 at the centre, darker at the rim (a bevel look)
in vec2 i_pos;
in float i_size;
in float i_rot;
in vec4 i_color;

out vec4 v_color;

void main() {
    float c = cos(i_rot);
    float s = sin(i_rot);
    vec2 local = in_pos * i_size;
    vec2 world = i_pos + vec2(c * local.x - s * local.y, s * local.x + c * local.y);
    v_color = vec4(i_color.rgb * in_shade, i_color.a);
    gl_Position = u_mvp * vec4(world, 0.0, 1.0);
}
