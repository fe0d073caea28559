#version 330
// Instanced, animated MD2: every frame's positions and normals live in one
// float texture; each instance picks two frames and a blend, and this shader
// interpolates. Model space is Quake's (x forward, y left, z up); the world
// is x right, y up, z toward the viewer, so the model stands upright facing
// +x at heading 0 and -x at heading pi.
uniform mat4 u_mvp;
uniform sampler2D u_frames;   // RGBA32F; texel (frame * u_nverts + v) * 2 (+1 for the normal)
uniform int u_nverts;
uniform int u_width;          // texels per row of u_frames
uniform vec3 u_offset;        // model-space offset added before scaling (centres the model)

in vec2 in_uv;
in vec3 i_pos;
in float i_yaw;
in float i_scale;
in vec2 i_frames;             // frame_a, frame_b (whole numbers stored as floats)
in float i_blend;

out vec2 v_uv;
out vec3 v_normal;

vec3 fetch(int texel) {
    return texelFetch(u_frames, ivec2(texel % u_width, texel / u_width), 0).xyz;
}

vec3 model_to_world(vec3 m, float c, float s) {
    vec3 r = vec3(c * m.x - s * m.y, s * m.x + c * m.y, m.z);  // heading: yaw about model z
    return vec3(r.x, r.z, -r.y);                                // z-up model -> y-up world
}

void main() {
    int base_a = int(i_frames.x + 0.5) * u_nverts + gl_VertexID;
    int base_b = int(i_frames.y + 0.5) * u_nverts + gl_VertexID;
    vec3 p = mix(fetch(base_a * 2), fetch(base_b * 2), i_blend) + u_offset;
    vec3 na = fetch(base_a * 2 + 1);
    vec3 n = mix(na, fetch(base_b * 2 + 1), i_blend);
    n = dot(n, n) > 1e-8 ? normalize(n) : na;
    float c = cos(i_yaw);
    float s = sin(i_yaw);
    v_uv = in_uv;
    v_normal = model_to_world(n, c, s);
    gl_Position = u_mvp * vec4(i_pos + model_to_world(p, c, s) * i_scale, 1.0);
}
