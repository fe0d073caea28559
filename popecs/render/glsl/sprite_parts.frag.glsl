#version 330
// Sprite parts as signed distances: negative inside the shape, antialiased over one pixel.
// Filled shapes darken a little toward their rim (the bevel look of the polygon sprites).
uniform float u_pixel;

in vec2 v_local;
flat in vec2 v_half;
flat in vec4 v_color;
flat in int v_shape;
flat in float v_width;
flat in float v_sides;

out vec4 f_color;

const float PI = 3.14159265358979;

void main() {
    float r = v_half.x;
    float dist;
    float shade = 1.0;
    if (v_shape == 1) {                      // ring: hollow, its outer edge at r
        dist = abs(length(v_local) - (r - 0.5 * v_width)) - 0.5 * v_width;
    } else if (v_shape == 2) {               // regular polygon, circumradius r, a vertex along +x
        float half_angle = PI / v_sides;
        float a = atan(v_local.y, v_local.x);
        float sector = mod(a, 2.0 * half_angle) - half_angle;  // angle from the nearest edge's normal
        dist = length(v_local) * cos(sector) - r * cos(half_angle);
        shade = 1.0 - 0.25 * clamp(length(v_local) / r, 0.0, 1.0);
    } else if (v_shape == 3) {               // line: a bar of half length v_half.x, half width v_half.y
        vec2 q = abs(v_local) - v_half;
        dist = length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
    } else {                                 // circle
        dist = length(v_local) - r;
        shade = 1.0 - 0.25 * clamp(length(v_local) / r, 0.0, 1.0);
    }
    float coverage = clamp(0.5 - dist / u_pixel, 0.0, 1.0);
    if (coverage <= 0.0) {
        discard;
    }
    f_color = vec4(v_color.rgb * shade, v_color.a * coverage);
}
