#version 330
uniform sampler2DArray u_textures;

in vec3 v_uvw;
in vec4 v_color;

out vec4 f_color;

void main() {
    vec4 texel = texture(u_textures, v_uvw);
    if (texel.a * v_color.a < 0.01) {
        discard;
    }
    f_color = texel * v_color;
}
