#version 460
// Bilinear interpolation of the quad's corners (0: (0,0), 1: (1,0), 2: (0,1), 3: (1,1)).

layout(quads, equal_spacing, ccw) in;

layout(location = 0) in vec2 in_uv[];
layout(location = 0) out vec2 out_uv;

layout(push_constant, std430) uniform Patch {
    mat4 view_proj;
    float level;
} patch_params;

void main() {
    const vec2 f = gl_TessCoord.xy;
    const vec4 p = mix(mix(gl_in[0].gl_Position, gl_in[1].gl_Position, f.x),
                       mix(gl_in[2].gl_Position, gl_in[3].gl_Position, f.x), f.y);
    out_uv = mix(mix(in_uv[0], in_uv[1], f.x), mix(in_uv[2], in_uv[3], f.x), f.y);
    gl_Position = patch_params.view_proj * p;
}
