// Sprite part shapes as signed distances (negative inside), antialiased over one pixel; filled shapes
// darken a little toward their rim (the bevel look of the polygon sprites). Shared by the quad and point paths.
const float PART_PI = 3.14159265358979;

vec4 part_color(vec2 p, vec2 half_size, vec4 color, int shape, float width, float sides, float pixel) {
    float r = half_size.x;
    float dist;
    float shade = 1.0;
    if (shape == 1) {                        // ring: hollow, its outer edge at r
        dist = abs(length(p) - (r - 0.5 * width)) - 0.5 * width;
    } else if (shape == 2) {                 // regular polygon, circumradius r, a vertex along +x
        float half_angle = PART_PI / sides;
        float sector = mod(atan(p.y, p.x), 2.0 * half_angle) - half_angle;  // angle from the nearest edge's normal
        dist = length(p) * cos(sector) - r * cos(half_angle);
        shade = 1.0 - 0.25 * clamp(length(p) / r, 0.0, 1.0);
    } else if (shape == 3) {                 // line: a bar of half length half_size.x, half width half_size.y
        vec2 q = abs(p) - half_size;
        dist = length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
    } else {                                 // circle
        dist = length(p) - r;
        shade = 1.0 - 0.25 * clamp(length(p) / r, 0.0, 1.0);
    }
    float coverage = clamp(0.5 - dist / pixel, 0.0, 1.0);
    if (coverage <= 0.0) {
        discard;
    }
    return vec4(color.rgb * shade, color.a * coverage);
}
