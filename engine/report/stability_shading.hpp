#pragma once
// The shaded-quad cases' machinery (stability_render.cpp's GGX and light cases,
// stability_materials.cpp's material modules): a metallic-roughness quad rendered and held,
// pixel by pixel, to the shader's model evaluated in double.

#include <glm/glm.hpp>

#include "report/stability.hpp"
#include "scene/scene.hpp"

namespace texel::report {

struct QuadShading {
    float roughness = 0.5f, metallic = 0.0f;
    glm::vec3 base{0.8f, 0.6f, 0.4f};
    glm::vec3 emissive{0.0f};
    scene::Light light;
    // The material modules (glTF defaults: none of them compiled).
    float ior = 1.5f;
    float specular_factor = 1.0f;
    glm::vec3 specular_color{1.0f};
    float clearcoat = 0.0f, clearcoat_roughness = 0.0f;
    float anisotropy = 0.0f;  // along the quad's tangent (its generated tangents)
    // A thin film of this factor and no thickness: the model has no film, so a case holds
    // such a film to the bare surface.
    float iridescence_without_thickness = 0.0f;
};

// A metallic-roughness quad (y = 0, normal +y) filling an orthographic view from 3 above,
// one light, image-based lighting off (the constant ambient term): every pixel against
// the shader's model evaluated in double at the pixel centre's world point (V = eye -
// point, as the shader has it), the light's radiance and the result clamped to 65504 as
// the shader clamps them. Value: the largest relative error; the detail gives the expected
// and measured value at the centre.
Result<StabilityMeasure> shaded_quad_case(StabilityEnv& env, const QuadShading& q);

// A directional light from `towards` (towards the light) of `intensity`.
scene::Light directional(glm::vec3 towards, float intensity = 3.0f);

}  // namespace texel::report
