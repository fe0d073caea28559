// Shared by the circle fragment shaders: a lit ball from its disc coordinate.
// uv is 1.0 at the disc's edge. Callers discard where ball_coverage() is 0
// before shading, which lets llvmpipe skip whole blocks outside the disc.
const vec3 LIGHT = normalize(vec3(-0.45, 0.55, 0.70));

float ball_coverage(vec2 uv) {
    float d = length(uv);
    return clamp((1.0 - d) / max(fwidth(d), 1e-4) + 0.5, 0.0, 1.0);
}

vec4 shade_ball(vec2 uv, vec4 color, float coverage) {
    float d = length(uv);
    vec2 p = uv / max(d, 1.0);                   // stay on the sphere in the AA fringe
    vec3 n = vec3(p, sqrt(max(0.0, 1.0 - dot(p, p))));
    float diffuse = max(dot(n, LIGHT), 0.0);
    float s1 = max(dot(reflect(-LIGHT, n), vec3(0.0, 0.0, 1.0)), 0.0);
    float s4 = (s1 * s1) * (s1 * s1);
    float s8 = s4 * s4;
    float spec = s8 * s8 * s8 * s4;              // s1^28 without pow()
    float k = 1.0 - n.z;
    float rim = k * k * k;
    vec3 rgb = color.rgb * (0.25 + 0.75 * diffuse) + vec3(0.55) * spec + color.rgb * 0.35 * rim;
    return vec4(rgb, color.a * coverage);
}
