#version 330
// One MD2 instance whose pose was interpolated on the CPU: the baseline path.
uniform mat4 u_mvp;
uniform vec3 u_pos;
uniform float u_yaw;
uniform float u_scale;
uniform vec3 u_offset;

in vec3 in_pos;
in vec3 in_normal;
in vec2 in_uv;

out vec2 v_uv;
out vec3 v_normal;

vec3 model_to_world(vec3 m, float c, float s) {
    vec3 r = vec3(c * m.x - s * m.y, s * m.x + c * m.y, m.z);
    return vec3(r.x, r.z, -r.y);
}

void main() {
    float c = cos(u_yaw);
    float s = sin(u_yaw);
    v_uv = in_uv;
    v_normal = model_to_world(in_normal, c, s);
    gl_Position = u_mvp * vec4(u_pos + model_to_world(in_pos + u_offset, c, s) * u_scale, 1.0);
}
