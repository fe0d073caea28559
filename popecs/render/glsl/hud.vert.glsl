#version 330
// A screen-space quad: u_rect is (left, top, width, height) in pixels, y down.
uniform vec4 u_rect;
uniform vec2 u_viewport;

in vec2 in_corner;            // [0, 1]^2, y down

out vec2 v_uv;

void main() {
    vec2 px = u_rect.xy + in_corner * u_rect.zw;
    vec2 ndc = vec2(px.x / u_viewport.x * 2.0 - 1.0, 1.0 - px.y / u_viewport.y * 2.0);
    v_uv = in_corner;
    gl_Position = vec4(ndc, 0.0, 1.0);
}
