#version 460
// The environment seen along each view ray (any projection: an orthographic camera's rays
// are parallel, so it sees one direction everywhere). The cube is filtered seamlessly and
// read at the level of the pixel's footprint.
#include <frame.glsl>

layout(set = 1, binding = 0) uniform samplerCube environment;

layout(location = 0) out vec4 out_color;

void main() {
    vec3 d = view_ray(gl_FragCoord.xy);
    out_color = vec4(min(texture(environment, d).rgb, vec3(65504.0)), 1.0);
}
