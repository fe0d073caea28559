#version 330
// Sprite parts as point sprites (one vertex per part instead of a 4-corner quad), for batches whose
// largest part fits the driver's point-size limit: the point is the square around the part's
// bounding circle, grown by 1.5 pixels; the fragment shader turns point coordinates into the part's frame.
uniform mat4 u_mvp;
uniform float u_pixel;        // world units per pixel

in vec2 i_pos;
in vec2 i_half;
in float i_rot;
in vec4 i_color;
in float i_shape;
in float i_width;
in float i_sides;

flat out float v_reach;       // half the point's side, world units
flat out vec2 v_half;
flat out vec4 v_color;
flat out int v_shape;
flat out float v_width;
flat out float v_sides;
flat out vec2 v_axis;         // cos and sin of the part's angle

void main() {
    int shape = int(i_shape + 0.5);
    float bound = shape == 3 ? length(i_half) : i_half.x;   // a bar's corner; a round shape's radius
    v_reach = bound + 1.5 * u_pixel;
    v_half = i_half;
    v_color = i_color;
    v_shape = shape;
    v_width = i_width;
    v_sides = i_sides;
    v_axis = vec2(cos(i_rot), sin(i_rot));
    gl_PointSize = 2.0 * v_reach / u_pixel;
    gl_Position = u_mvp * vec4(i_pos, 0.0, 1.0);
}
