#version 330
// A lit ball: sphere normal from the disc coordinate, diffuse + specular
// highlight from a fixed upper-left light, a soft rim, antialiased edge.
in vec2 v_uv;
in vec4 v_color;

out vec4 f_color;

const vec3 LIGHT = normalize(vec3(-0.45, 0.55, 0.70));

void main() {
    float d = length(v_uv);
    float fw = max(fwidth(d), 1e-4);
    float coverage = clamp((1.0 - d) / fw + 0.5, 0.0, 1.0);
    if (coverage <= 0.0) {
        discard;
    }
    vec2 p = v_uv / max(d, 1.0);                 // stay on the sphere in the AA fringe
    vec3 n = vec3(p, sqrt(max(0.0, 1.0 - dot(p, p))));
    float diffuse = max(dot(n, LIGHT), 0.0);
    float spec = pow(max(dot(reflect(-LIGHT, n), vec3(0.0, 0.0, 1.0)), 0.0), 28.0);
    float rim = pow(1.0 - n.z, 3.0);
    vec3 rgb = v_color.rgb * (0.25 + 0.75 * diffuse) + vec3(0.55) * spec + v_color.rgb * 0.35 * rim;
    f_color = vec4(rgb, v_color.a * coverage);
}
