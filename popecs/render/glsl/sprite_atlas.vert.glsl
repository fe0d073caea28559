#version 330
// Instanced flipbook sprites: a quad per instance showing one cell of a sprite sheet.
uniform mat4 u_mvp;
uniform vec2 u_grid;          // the sheet's columns and rows of cells
uniform vec2 u_shape;         // the quad's half extents per unit size (the cell's aspect, the longer side 1)
uniform vec2 u_inset;         // half a texel, in cell units: no sampling across into the next cell

in vec2 in_corner;            // [-1, 1]^2
in vec2 i_pos;
in float i_size;              // half the quad's longer side
in float i_rot;
in vec4 i_color;              // multiplies the texel
in float i_layer;             // the cell to show: left to right, then top to bottom

out vec2 v_uv;
out vec4 v_color;

void main() {
    float c = cos(i_rot);
    float s = sin(i_rot);
    vec2 local = in_corner * u_shape * i_size;
    vec2 world = i_pos + vec2(c * local.x - s * local.y, s * local.x + c * local.y);
    float cell = floor(i_layer + 0.5);
    float col = mod(cell, u_grid.x);
    float row = floor(cell / u_grid.x);
    vec2 inside = clamp(vec2(in_corner.x * 0.5 + 0.5, 0.5 - in_corner.y * 0.5), u_inset, 1.0 - u_inset);
    v_uv = (vec2(col, row) + inside) / u_grid;   // image top at +y
    v_color = i_color;
    gl_Position = u_mvp * vec4(world, 0.0, 1.0);
}
