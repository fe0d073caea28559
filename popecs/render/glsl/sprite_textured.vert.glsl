#version 330
// Instanced textured quad: per-instance layer of a texture array.
uniform mat4 u_mvp;

in vec2 in_corner;            // [-1, 1]^2
in vec2 i_pos;
in float i_size;              // half the quad's side
in float i_rot;
in vec4 i_color;              // multiplies the texel
in float i_layer;

out vec3 v_uvw;
out vec4 v_color;

void main() {
    float c = cos(i_rot);
    float s = sin(i_rot);
    vec2 local = in_corner * i_size;
    vec2 world = i_pos + vec2(c * local.x - s * local.y, s * local.x + c * local.y);
    v_uvw = vec3(in_corner.x * 0.5 + 0.5, 0.5 - in_corner.y * 0.5, i_layer);  // image top at +y
    v_color = i_color;
    gl_Position = u_mvp * vec4(world, 0.0, 1.0);
}
