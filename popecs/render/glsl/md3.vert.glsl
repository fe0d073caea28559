#version 330
// Instanced, animated MD3 surface: every frame's positions and normals of all
// the model's surfaces live in one float texture (texel (frame * u_nverts +
// u_base + vertex) * 2, +1 for the normal); each instance brings two frames,
// a blend and its placement (an origin and three columns: the world images of
// the model's x, y and z axes, scale included), computed on the CPU from the
// player's interpolated tags; and a tint.
uniform mat4 u_mvp;
uniform sampler2D u_frames;
uniform int u_nverts;         // vertices per frame, all surfaces of the model together
uniform int u_base;           // this surface's first vertex in a frame
uniform int u_width;          // texels per row of u_frames

in vec2 in_uv;
in vec3 i_origin;
in vec3 i_ax;
in vec3 i_ay;
in vec3 i_az;
in vec2 i_frames;             // frame_a, frame_b (whole numbers stored as floats)
in float i_blend;
in vec4 i_tint;               // multiplies the skin (the sprite's colour; white: the skin as it is)

out vec2 v_uv;
out vec3 v_normal;
flat out vec3 v_tint;

vec3 fetch(int texel) {
    return texelFetch(u_frames, ivec2(texel % u_width, texel / u_width), 0).xyz;
}

void main() {
    int base_a = int(i_frames.x + 0.5) * u_nverts + u_base + gl_VertexID;
    int base_b = int(i_frames.y + 0.5) * u_nverts + u_base + gl_VertexID;
    vec3 p = mix(fetch(base_a * 2), fetch(base_b * 2), i_blend);
    vec3 na = fetch(base_a * 2 + 1);
    vec3 n = mix(na, fetch(base_b * 2 + 1), i_blend);
    n = dot(n, n) > 1e-8 ? normalize(n) : na;
    mat3 place = mat3(i_ax, i_ay, i_az);
    v_uv = in_uv;
    v_tint = i_tint.rgb;
    v_normal = place * n;     // uniform scale: the direction is right, the fragment shader normalises
    gl_Position = u_mvp * vec4(i_origin + place * p, 1.0);
}
