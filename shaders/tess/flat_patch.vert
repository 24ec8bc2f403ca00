#version 460
// The four corners of a flat quad patch in the xy-plane, [-1, 1]^2 at z = 0, from the
// vertex index alone (no vertex buffer).

layout(location = 0) out vec2 out_uv;

void main() {
    const vec2 uv = vec2(gl_VertexIndex & 1, gl_VertexIndex >> 1);
    out_uv = uv;
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
}
