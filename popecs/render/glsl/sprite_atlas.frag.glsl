#version 330
uniform sampler2D u_sheet;

in vec2 v_uv;
in vec4 v_color;

out vec4 f_color;

void main() {
    vec4 texel = texture(u_sheet, v_uv);
    if (texel.a * v_color.a < 0.01) {
        discard;
    }
    f_color = texel * v_color;
}
