#pragma once
// A draw's shader variant: feature flags (each a HAVE_* define), each texture slot's
// filter and the surface mode, so a scene compiles exactly the variants its materials use.

#include <vulkan/vulkan.h>

#include <array>
#include <compare>
#include <cstdint>
#include <string>
#include <vector>

#include "render/debug_view.hpp"
#include "scene/material_modules.hpp"
#include "scene/scene.hpp"
#include "shader/shader_compiler.hpp"
#include "vk/descriptors.hpp"

namespace texel::render {

// One bit per feature; the slot filters and the surface are ShaderVariant's own fields.
using FeatureMask = std::uint64_t;

// Room for this many texture slots in a variant (scene::kSlots): each slot has a texture
// flag (bit slot); a debug view of one slot is ShaderVariant::view_slot.
inline constexpr std::size_t kVariantSlots = 18;
static_assert(scene::kSlotCount <= kVariantSlots,
              "a ShaderVariant holds every texture slot: raise kVariantSlots");
// The slot is sampled (HAVE_<kSlots texture_define>; set 1 at its kSlots binding).
constexpr FeatureMask slot_texture_feature(scene::TextureSlot slot) {
    return 1ull << static_cast<unsigned>(slot);
}
inline constexpr unsigned kFirstFeature = kVariantSlots;
// One bit per material module (scene::kMaterialModules row i: bit i; HAVE_<its define>).
using ModuleMask = std::uint32_t;
static_assert(scene::kMaterialModuleCount <= 32, "a ModuleMask holds every material module");
constexpr ModuleMask module_bit(std::size_t row) {
    return 1u << static_cast<unsigned>(row);
}
// ShaderVariant::view_slot when no slot is viewed.
inline constexpr std::uint8_t kNoViewSlot = 0xff;

enum MaterialFeature : std::uint64_t {
    kFeatureBaseColorTexture = slot_texture_feature(scene::kSlotBaseColor),
    kFeatureMetallicRoughnessTexture = slot_texture_feature(scene::kSlotMetallicRoughness),
    kFeatureNormalMap = slot_texture_feature(scene::kSlotNormal),  // reads the tangent stream
    kFeatureOcclusionTexture = slot_texture_feature(scene::kSlotOcclusion),
    kFeatureEmissiveTexture = slot_texture_feature(scene::kSlotEmissive),
    // The clear coat's normal map reads the tangent stream too.
    kFeatureClearcoatNormalTexture = slot_texture_feature(scene::kSlotClearcoatNormal),
    // Some slot reads with the footprint filter (its Hardware slots with a tap count in the
    // material block, Material::footprint_taps; the others keep the sampler).
    kFeatureFootprint = 1ull << (kFirstFeature + 0),
    // The material mirrors the environment (Material::chrome > 0); the lookup method is a
    // define of its own (ENV_CUBE, ENV_PROXY, ENV_SPHERE, ENV_PARABOLOID; set 2, binding 0).
    kFeatureEnvironment = 1ull << (kFirstFeature + 1),
    kFeatureMipLevelView = 1ull << (kFirstFeature + 2),  // debug: colour by the mip level
    // Some slot reads a rip-map atlas (set 1, binding 2 = level tables).
    kFeatureRipmap = 1ull << (kFirstFeature + 3),
    kFeaturePbr = 1ull << (kFirstFeature + 4),               // metallic-roughness shading
    kFeatureEmissive = 1ull << (kFirstFeature + 5),          // a non-zero emissive factor
    kFeatureVertexColor = 1ull << (kFirstFeature + 6),       // COLOR_0: vertex stream 2
    kFeatureTextureTransform = 1ull << (kFirstFeature + 7),  // a KHR_texture_transform
    kFeatureUv1 = 1ull << (kFirstFeature + 8),               // some slot reads TEXCOORD_1: stream 3
    kFeatureAlphaMask = 1ull << (kFirstFeature + 9),         // discard below the cutoff
    kFeatureAlphaBlend = 1ull << (kFirstFeature + 10),       // blended, no depth writes, drawn last
    kFeatureUnlit = 1ull << (kFirstFeature + 11),            // KHR_materials_unlit
    // A height texture (scene::Material::height_texture, set 1 binding 7) shapes the surface
    // as Material::surface says (the SURFACE define; shaders/include/surface.glsl).
    kFeatureHeight = 1ull << (kFirstFeature + 12),
    // Debug: output the coordinates the surface mode settled on (rg) / the shading normal
    // (world space, signed; in the linear HDR image), unshaded.
    kFeatureViewSurfaceUv = 1ull << (kFirstFeature + 13),
    kFeatureViewShadingNormal = 1ull << (kFirstFeature + 14),
    // The normal map's averaged length widens the specular lobe (Material::normal_toksvig).
    kFeatureToksvig = 1ull << (kFirstFeature + 15),
    // Tessellated displacement (scene::Surface::Displacement): tess/displace.* stages, the
    // displacement-weight vertex stream (binding 4, location 6); fractional odd spacing.
    kFeatureDisplacement = 1ull << (kFirstFeature + 16),
    kFeatureTessFractional = 1ull << (kFirstFeature + 17),
    // Parallax modes: the height field shadows itself (Material::parallax_shadows).
    kFeatureParallaxShadows = 1ull << (kFirstFeature + 18),
    // Image-based lighting replaces the ambient term of a lit metallic-roughness material
    // (RenderSettings::ibl; set 3, shaders/include/ibl.glsl). Added per render, not by the
    // material.
    kFeatureIbl = 1ull << (kFirstFeature + 19),
    // Per-pixel displacement (Material::parallax_depth): gl_FragDepth from the parallax hit;
    // PARALLAX_CLIP: discard rays that leave the clamped height texture's square.
    kFeatureParallaxDepth = 1ull << (kFirstFeature + 20),
    kFeatureParallaxClip = 1ull << (kFirstFeature + 21),
    // Lights from set 4 (shaders/include/projectors.glsl), added per render to lit draws:
    // the light cube maps replace the loop over the frame's lights (RenderSettings::
    // highlights); the slide and omni projectors (scene::Scene::projectors) add a light each.
    kFeatureHighlightCube = 1ull << (kFirstFeature + 22),
    kFeatureSpotProjector = 1ull << (kFirstFeature + 23),
    kFeatureOmniProjector = 1ull << (kFirstFeature + 24),
    // Debug: the floor view (DebugView::Floor): a constant colour, nothing sampled or lit.
    kFeatureViewFloor = 1ull << (kFirstFeature + 25),
    // Displacement's curved surfaces (scene::TessSurface): Phong tessellation, PN triangles.
    kFeatureTessPhong = 1ull << (kFirstFeature + 26),
    kFeatureTessPn = 1ull << (kFirstFeature + 27),
    // Blended box mapping (scene::Scene::triplanar): every slot read from the three axis
    // projections of the mesh's box (lit.vert passes the box coordinates).
    kFeatureTriplanar = 1ull << (kFirstFeature + 28),
    // Occlusion is the red channel of the metallic-roughness read: both slots name the same
    // texture through the same coordinates (an ORM-packed glTF), so it is read once.
    kFeatureOcclusionFromMetallicRoughness = 1ull << (kFirstFeature + 29),
    // A used material module reads the tangent frame (scene::MaterialModule::tangents).
    kFeatureTangentFrame = 1ull << (kFirstFeature + 30),
    // A new feature takes the next bit; past bit 63 it does not compile (the shift overflows).
};
inline constexpr FeatureMask kLightSetFeatures =
    kFeatureHighlightCube | kFeatureSpotProjector | kFeatureOmniProjector;
// Debug views replace shading: they take no image-based light (nor does a slot view,
// ShaderVariant::view_slot).
inline constexpr FeatureMask kViewFeatures =
    kFeatureMipLevelView | kFeatureViewSurfaceUv | kFeatureViewShadingNormal | kFeatureViewFloor;
inline constexpr std::uint32_t kDisplacementWeightBinding = 4;
inline constexpr std::uint32_t kHeightBinding = 7;

// How a texture slot is filtered in the shader, on top of its sampler
// (shaders/include/texture_filter.glsl):
//   Hardware: the sampler alone (nearest, bilinear, the GL mipmap modes, anisotropy).
//   BicubicBSpline, CatmullRom: bicubic from bilinear taps of level 0 where the texture is
//     magnified; where it is minified, the sampler's own filter (trilinear).
//   Ripmap: the texture is a rip-map atlas with wrap gutters; the level pair comes from
//     the footprint along s and t.
enum class SlotFilter : std::uint8_t {
    Hardware = 0,
    BicubicBSpline = 1,
    CatmullRom = 2,
    Ripmap = 3
};

// What selects a scene pipeline's shaders: the feature flags, the material modules, each
// slot's filter, the surface mode (meaningful with kFeatureHeight) and the slot a debug
// view shows (HAVE_VIEW_<kSlots name>). Plain and padding-free, so it is hashed and
// compared as bytes in a PipelineKey; a slot beyond the capacity does not compile.
struct ShaderVariant {
    FeatureMask flags = 0;
    ModuleMask modules = 0;
    std::array<SlotFilter, kVariantSlots> slot_filters{};
    scene::Surface surface = scene::Surface::Flat;
    std::uint8_t view_slot = kNoViewSlot;

    constexpr bool has(FeatureMask f) const { return (flags & f) != 0; }
    constexpr bool has_module(std::size_t row) const { return (modules & module_bit(row)) != 0; }
    constexpr bool views() const { return has(kViewFeatures) || view_slot != kNoViewSlot; }
    constexpr SlotFilter filter(scene::TextureSlot slot) const {
        return slot_filters[static_cast<std::size_t>(slot)];
    }
    auto operator<=>(const ShaderVariant&) const = default;
};
static_assert(sizeof(ShaderVariant) == 32 &&
                  std::has_unique_object_representations_v<ShaderVariant>,
              "ShaderVariant is hashed as bytes: no padding");
// A draw that the frame's lights light: shaded, not unlit.
constexpr bool takes_lights(const ShaderVariant& v) {
    return !v.has(kFeatureUnlit) && !v.views();
}
// A draw that image-based lighting would light: lit metallic-roughness, shaded.
constexpr bool takes_ibl(const ShaderVariant& v) {
    return v.has(kFeaturePbr) && !v.has(kFeatureUnlit) && !v.views();
}

// The slot filter a texture's sampler asks for.
SlotFilter sampler_slot_filter(const scene::Sampler& sampler);

// The material textures are scene::kSlots: each slot's texture is sampled in the fragment
// stage at its kSlots binding of set 1 (shaders/include/material.glsl and the generated
// material_slots.glsl) when the variant has its slot_texture_feature.
// Buffers of the material set; feature 0: every material has it.
struct MaterialBuffer {
    FeatureMask feature;
    std::uint32_t binding;
    VkDescriptorType type;
    VkShaderStageFlags stages;
};
inline constexpr std::uint32_t kMaterialUniformBinding = 0;
inline constexpr std::uint32_t kRipmapTableBinding = 2;
inline constexpr MaterialBuffer kMaterialBuffers[] = {
    {0, kMaterialUniformBinding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_FRAGMENT_BIT},
    {kFeatureRipmap, kRipmapTableBinding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
     VK_SHADER_STAGE_FRAGMENT_BIT},
};
// The material set's bindings for a draw with `features`.
std::vector<vk::DescriptorBinding> material_set_bindings(const ShaderVariant& variant);
// Set 0 of every scene pipeline: the view's frame block at a dynamic offset.
inline constexpr vk::DescriptorBinding kFrameBindings[] = {
    {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC,
     VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT}};

// The features that change the vertex shader and the vertex input (the streams read).
inline constexpr FeatureMask kTangentFeatures =
    kFeatureNormalMap | kFeatureClearcoatNormalTexture | kFeatureTangentFrame;
inline constexpr FeatureMask kVertexFeatures =
    kTangentFeatures | kFeatureVertexColor | kFeatureUv1 | kFeatureTriplanar;
// The variant of the vertex shader a draw with `v` uses: its vertex features alone.
constexpr ShaderVariant vertex_variant(const ShaderVariant& v) {
    ShaderVariant out;
    out.flags = v.flags & kVertexFeatures;
    return out;
}

ShaderVariant material_features(const scene::Scene& scene, const scene::Material& material,
                                DebugView view = DebugView::None);
// The material's features with those the mesh decides: vertex colour when it has COLOR_0,
// the second coordinate set only when it has TEXCOORD_1 (otherwise set 0 is read).
ShaderVariant instance_features(const scene::Scene& scene, const scene::Instance& instance,
                                DebugView view = DebugView::None);
// HAVE_* = 1 for each bit, and SLOT_FILTER = FILTER_* for each slot filter other than
// Hardware (e.g. BASE_COLOR_FILTER = FILTER_RIPMAP).
shader::Defines feature_defines(const ShaderVariant& variant);
// "BASE_COLOR_TEXTURE|...|BASE_COLOR_RIPMAP" or "none".
std::string feature_label(const ShaderVariant& variant);

}  // namespace texel::render
