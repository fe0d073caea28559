#version 330
// Skin texel, times the instance's tint, lit by one directional light plus ambient (the MD2 lighting).
uniform sampler2D u_skin;
uniform vec3 u_light;         // unit vector toward the light, world space

in vec2 v_uv;
in vec3 v_normal;
flat in vec3 v_tint;

out vec4 f_color;

void main() {
    vec3 albedo = texture(u_skin, v_uv).rgb * v_tint;
    float diffuse = max(dot(normalize(v_normal), u_light), 0.0);
    f_color = vec4(albedo * (0.4 + 0.6 * diffuse), 1.0);
}
