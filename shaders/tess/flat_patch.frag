#version 460
// The patch coloured by its parametric coordinates (red = u, green = v).

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(in_uv, 0.25, 1.0);
}
