#version 460
// The skybox: one triangle covering the view at the far plane (depth 1), drawn after the
// opaque surfaces with depth test LESS_OR_EQUAL and no depth writes, so it fills exactly
// the pixels nothing opaque covered.
void main() {
    vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}
