// Punctual lights (KHR_lights_punctual): the direction towards light `i` from `world` and
// the radiance arriving from it. Point and spot lights fall off with the inverse square
// of the distance (kept finite at the light itself), windowed by the glTF-recommended
// range falloff; spot lights fade smoothly from the inner to the outer cone.
#ifndef TEXEL_LIGHTS_GLSL
#define TEXEL_LIGHTS_GLSL

vec3 light_radiance(int i, vec3 world, out vec3 l) {
    PunctualLight light = frame.lights[i];
    int type = int(light.position.w);
    if (type == kLightDirectional) {
        l = light.direction.xyz;
        return min(light.color.rgb, vec3(65504.0));
    }
    vec3 to_light = light.position.xyz - world;
    float dist2 = max(dot(to_light, to_light), 1e-8);
    l = to_light * inversesqrt(dist2);
    float attenuation = 1.0 / dist2;
    float range = light.direction.w;
    if (range > 0.0) {
        float r = dist2 / (range * range);  // (d / range)^2
        attenuation *= clamp(1.0 - r * r, 0.0, 1.0);
    }
    if (type == kLightSpot) {
        float t = clamp(dot(light.direction.xyz, l) * light.cone.x + light.cone.y, 0.0, 1.0);
        attenuation *= t * t;
    }
    // Clamped to the largest half: the shading terms that follow stay finite in float
    // even next to a light (1 / d^2 at d -> 0) or for absurd intensities.
    return min(light.color.rgb * attenuation, vec3(65504.0));
}

#endif
