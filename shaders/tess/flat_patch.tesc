#version 460
// Every edge and the interior of the quad at one level (push constant).

layout(vertices = 4) out;

layout(location = 0) in vec2 in_uv[];
layout(location = 0) out vec2 out_uv[];

layout(push_constant, std430) uniform Patch {
    mat4 view_proj;
    float level;
} patch_params;

void main() {
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    out_uv[gl_InvocationID] = in_uv[gl_InvocationID];
    if (gl_InvocationID == 0) {
        const float level = patch_params.level;
        gl_TessLevelOuter[0] = level;
        gl_TessLevelOuter[1] = level;
        gl_TessLevelOuter[2] = level;
        gl_TessLevelOuter[3] = level;
        gl_TessLevelInner[0] = level;
        gl_TessLevelInner[1] = level;
    }
}
