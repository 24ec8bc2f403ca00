#include "render/material_features.hpp"

namespace texel::render {
namespace {
struct FeatureName {
    FeatureMask bit;
    const char* name;
};
// The features other than the slots' (whose names are scene::kSlots'), in label order.
constexpr FeatureName kFeatures[] = {
    {kFeatureMipLevelView, "MIP_LEVEL_VIEW"},
    {kFeatureRipmap, "RIPMAP"},
    {kFeatureFootprint, "FOOTPRINT"},
    {kFeaturePbr, "PBR"},
    {kFeatureEmissive, "EMISSIVE"},
    {kFeatureVertexColor, "VERTEX_COLOR"},
    {kFeatureTextureTransform, "TEXTURE_TRANSFORM"},
    {kFeatureUv1, "UV1"},
    {kFeatureAlphaMask, "ALPHA_MASK"},
    {kFeatureAlphaBlend, "ALPHA_BLEND"},
    {kFeatureUnlit, "UNLIT"},
    {kFeatureEnvironment, "ENVIRONMENT"},
    {kFeatureHeight, "HEIGHT"},
    {kFeatureViewSurfaceUv, "VIEW_SURFACE_UV"},
    {kFeatureViewShadingNormal, "VIEW_SHADING_NORMAL"},
    {kFeatureViewFloor, "VIEW_FLOOR"},
    {kFeatureToksvig, "TOKSVIG"},
    {kFeatureDisplacement, "DISPLACEMENT"},
    {kFeatureTessFractional, "TESS_FRACTIONAL"},
    {kFeatureTessPhong, "TESS_PHONG"},
    {kFeatureTessPn, "TESS_PN"},
    {kFeatureTriplanar, "TRIPLANAR"},
    {kFeatureOcclusionFromMetallicRoughness, "OCCLUSION_FROM_METALLIC_ROUGHNESS"},
    {kFeatureTangentFrame, "TANGENT_FRAME"},
    {kFeatureParallaxShadows, "PARALLAX_SHADOWS"},
    {kFeatureIbl, "IBL"},
    {kFeatureParallaxDepth, "PARALLAX_DEPTH"},
    {kFeatureParallaxClip, "PARALLAX_CLIP"},
    {kFeatureHighlightCube, "HIGHLIGHT_CUBE"},
    {kFeatureSpotProjector, "SPOT_PROJECTOR"},
    {kFeatureOmniProjector, "OMNI_PROJECTOR"},
};

// Every feature's name, in label order: the slots' textures, the others, the material
// modules, the slot view.
template <class Fn>
void for_each_feature_name(const ShaderVariant& v, Fn&& fn) {
    for (const scene::TextureSlotInfo& s : scene::kSlots) {
        if (v.has(slot_texture_feature(s.slot))) {
            fn(std::string(s.texture_define));
        }
    }
    for (const FeatureName& f : kFeatures) {
        if (v.has(f.bit)) {
            fn(std::string(f.name));
        }
    }
    for (std::size_t i = 0; i < scene::kMaterialModuleCount; ++i) {
        if (v.has_module(i)) {
            fn(std::string(scene::kMaterialModules[i].define));
        }
    }
    if (v.view_slot < scene::kSlotCount) {
        fn(std::string("VIEW_") + scene::kSlots[v.view_slot].name);
    }
}

// The shader's names for SlotFilter values (shaders/include/texture_filter.glsl) and the
// suffix labels use.
constexpr const char* kFilterDefines[] = {"FILTER_HARDWARE", "FILTER_BICUBIC_BSPLINE",
                                          "FILTER_CATMULL_ROM", "FILTER_RIPMAP"};
constexpr const char* kFilterLabels[] = {"", "BICUBIC_BSPLINE", "CATMULL_ROM", "RIPMAP"};

// Adds a slot view (the slot's texture is then sampled even where shading would not read
// it) and each sampled slot's filter, from its texture's sampler.
ShaderVariant with_slot_filters(const scene::Scene& scene, const scene::Material& material,
                                ShaderVariant v, DebugView view) {
    const int view_slot = static_cast<int>(view) - static_cast<int>(DebugView::BaseColor);
    for (const scene::TextureSlotInfo& s : scene::kSlots) {
        const int tex = material.texture(s.slot);
        if (view_slot == static_cast<int>(s.slot)) {
            v.view_slot = static_cast<std::uint8_t>(s.slot);
            v.flags |= tex >= 0 ? slot_texture_feature(s.slot) : 0u;
        }
        if (!v.has(slot_texture_feature(s.slot)) || tex < 0) {
            continue;
        }
        const SlotFilter filter = sampler_slot_filter(scene.textures[tex].sampler);
        v.slot_filters[static_cast<std::size_t>(s.slot)] = filter;
        if (filter == SlotFilter::Ripmap) {
            v.flags |= kFeatureRipmap;
        }
        if (scene.textures[tex].sampler.shader_filter == scene::ShaderFilter::Footprint &&
            filter == SlotFilter::Hardware) {
            v.flags |= kFeatureFootprint;
        }
    }
    return v;
}

}  // namespace

SlotFilter sampler_slot_filter(const scene::Sampler& s) {
    if (s.ripmap != scene::RipMap::None) {
        return SlotFilter::Ripmap;
    }
    switch (s.shader_filter) {
        case scene::ShaderFilter::None:
            break;
        case scene::ShaderFilter::BicubicBSpline:
            return SlotFilter::BicubicBSpline;
        case scene::ShaderFilter::BicubicCatmullRom:
            return SlotFilter::CatmullRom;
        case scene::ShaderFilter::Footprint:
            break;  // a Hardware slot with a tap count (kFeatureFootprint)
    }
    return SlotFilter::Hardware;
}

namespace {

FeatureMask alpha_features(scene::AlphaMode mode) {
    switch (mode) {
        case scene::AlphaMode::Opaque:
            break;
        case scene::AlphaMode::Mask:
            return kFeatureAlphaMask;
        case scene::AlphaMode::Blend:
            return kFeatureAlphaBlend;
    }
    return 0;
}

// A transform or the second coordinate set on any texture the material reads.
// A slot of a material module the material does not use: never sampled.
bool unused_module_slot(const scene::Material& material, scene::TextureSlot slot) {
    for (const scene::MaterialModule& m : scene::kMaterialModules) {
        if ((m.slots & scene::slot_bit(slot)) && !m.used(material)) {
            return true;
        }
    }
    return false;
}

FeatureMask texcoord_features(const scene::Material& material) {
    FeatureMask f = 0;
    for (int slot = 0; slot < scene::kSlotCount; ++slot) {
        const auto s = static_cast<scene::TextureSlot>(slot);
        if (material.texture(s) >= 0 && !unused_module_slot(material, s)) {
            const scene::TexCoordMap& map = material.texcoords[slot];
            if (map.has_transform()) {
                f |= kFeatureTextureTransform;
            }
            if (map.set == 1) {
                f |= kFeatureUv1;  // kept only when the mesh has the set (instance_features)
            }
        }
    }
    return f;
}

// Unlit: base colour (texture, factor, vertex colour) and alpha only; the coordinate
// features only where the base colour texture uses them.
FeatureMask unlit_features(const scene::Material& material, FeatureMask f) {
    f |= kFeatureUnlit;
    if (material.base_color_texture >= 0) {
        f |= kFeatureBaseColorTexture;
    }
    if (!(f & kFeatureBaseColorTexture) || material.texcoords[scene::kSlotBaseColor].set != 1) {
        f &= ~kFeatureUv1;
    }
    if (!(f & kFeatureBaseColorTexture) ||
        !material.texcoords[scene::kSlotBaseColor].has_transform()) {
        f &= ~kFeatureTextureTransform;
    }
    return f;
}

// The occlusion slot reads what the metallic-roughness slot reads: the same texture (so the
// same sampler, filter and footprint) through the same coordinate set and transform.
bool occlusion_shares_metallic_roughness(const scene::Material& material) {
    const scene::TexCoordMap& o = material.texcoords[scene::kSlotOcclusion];
    const scene::TexCoordMap& m = material.texcoords[scene::kSlotMetallicRoughness];
    return material.occlusion_texture >= 0 &&
           material.occlusion_texture == material.metallic_roughness_texture && o.set == m.set &&
           o.offset == m.offset && o.rotation == m.rotation && o.scale == m.scale;
}

// Occlusion, emission, metallic-roughness shading, the normal map, the environment.
FeatureMask shading_features(const scene::Material& material, DebugView view) {
    FeatureMask f = 0;
    if (material.occlusion_texture >= 0) {
        f |= kFeatureOcclusionTexture;
    }
    if (material.emissive != glm::vec3(0.0f)) {
        f |= kFeatureEmissive;
        if (material.emissive_texture >= 0) {
            f |= kFeatureEmissiveTexture;
        }
    }
    if (material.shading == scene::Shading::MetallicRoughness) {
        f |= kFeaturePbr;
        if (material.metallic_roughness_texture >= 0) {
            f |= kFeatureMetallicRoughnessTexture;
        }
        if (occlusion_shares_metallic_roughness(material)) {
            f |= kFeatureOcclusionFromMetallicRoughness;
        }
    }
    if (material.normal_texture >= 0) {
        f |= kFeatureNormalMap;
        if (material.normal_toksvig) {
            f |= kFeatureToksvig;
        }
    }
    if (material.chrome > 0.0f && view == DebugView::None) {
        f |= kFeatureEnvironment;
    }
    return f;
}

// The material modules the material uses (scene::kMaterialModules), each with the
// textures of its slots that the material has.
void module_features(const scene::Material& material, ShaderVariant& v) {
    for (std::size_t i = 0; i < scene::kMaterialModuleCount; ++i) {
        const scene::MaterialModule& m = scene::kMaterialModules[i];
        if (!m.used(material)) {
            continue;
        }
        v.modules |= module_bit(i);
        if (m.tangents) {
            v.flags |= kFeatureTangentFrame;
        }
        for (int slot = 0; slot < scene::kSlotCount; ++slot) {
            const auto s = static_cast<scene::TextureSlot>(slot);
            if ((m.slots & scene::slot_bit(s)) && material.texture(s) >= 0) {
                v.flags |= slot_texture_feature(s);
            }
        }
    }
}

// Surface detail from the height map: its mode, parallax shadows and depth (clipped where
// the height texture clamps), displacement.
void surface_features(const scene::Scene& scene, const scene::Material& material,
                      ShaderVariant& v) {
    FeatureMask& f = v.flags;
    f |= kFeatureHeight;
    v.surface = material.surface;
    const bool parallax = material.surface >= scene::Surface::ParallaxOffset &&
                          material.surface <= scene::Surface::Relief;
    if (material.parallax_shadows && parallax) {
        f |= kFeatureParallaxShadows;
    }
    if (material.parallax_depth && parallax) {
        f |= kFeatureParallaxDepth;
        const scene::Sampler& hs = scene.textures[material.height_texture].sampler;
        auto clamped = [](scene::Wrap w) {
            return w == scene::Wrap::ClampToEdge || w == scene::Wrap::ClampToBorder;
        };
        if (clamped(hs.wrap_s) && clamped(hs.wrap_t)) {
            f |= kFeatureParallaxClip;
        }
    }
    if (material.surface == scene::Surface::Displacement) {
        f |= kFeatureDisplacement |
             (material.tess_fractional ? FeatureMask{kFeatureTessFractional} : FeatureMask{0});
        if (material.tess_surface == scene::TessSurface::Phong) {
            f |= kFeatureTessPhong;
        } else if (material.tess_surface == scene::TessSurface::Pn) {
            f |= kFeatureTessPn;
        }
        // The tessellation stages carry position, normal and set 0 only: no tangent frame
        // for the modules that read it.
        f &= ~(kTangentFeatures | kFeatureToksvig | kFeatureUv1);
        for (std::size_t i = 0; i < scene::kMaterialModuleCount; ++i) {
            if (scene::kMaterialModules[i].tangents) {
                v.modules &= ~module_bit(i);
                f &= ~FeatureMask{scene::kMaterialModules[i].slots};
            }
        }
    }
}

// Triplanar reads every sampled slot through the box's three projections (not TEXCOORD_1);
// a material that samples nothing is left as it is.
ShaderVariant with_triplanar(const scene::Scene& scene, ShaderVariant v) {
    FeatureMask sampled = 0;
    for (const scene::TextureSlotInfo& s : scene::kSlots) {
        sampled |= slot_texture_feature(s.slot);
    }
    if (scene.triplanar > 0.0f && (v.flags & sampled)) {
        // The clear coat's normal map has no triplanar frame: the coat takes the surface's.
        v.flags = (v.flags | kFeatureTriplanar) & ~(kFeatureUv1 | kFeatureClearcoatNormalTexture);
    }
    return v;
}

}  // namespace

ShaderVariant material_features(const scene::Scene& scene, const scene::Material& material,
                                DebugView view) {
    ShaderVariant v;
    FeatureMask& f = v.flags;
    if (view == DebugView::Floor) {
        // The geometry and raster state only: blended draws stay blended (sorted, no depth
        // writes), everything else is one constant.
        f = kFeatureViewFloor |
            (material.alpha_mode == scene::AlphaMode::Blend ? kFeatureAlphaBlend : FeatureMask{0});
        return v;
    }
    f = alpha_features(material.alpha_mode) | texcoord_features(material);
    if (material.unlit) {
        f = unlit_features(material, f);
        return with_triplanar(scene, with_slot_filters(scene, material, v, view));
    }
    f |= shading_features(material, view);
    if (view == DebugView::None) {
        module_features(material, v);
    }
    const bool surface_view = view == DebugView::SurfaceUv || view == DebugView::ShadingNormal;
    if (material.surface != scene::Surface::Flat && material.height_texture >= 0 &&
        (view == DebugView::None || surface_view)) {
        surface_features(scene, material, v);
    }
    if (view == DebugView::SurfaceUv) {
        f |= kFeatureViewSurfaceUv;
    } else if (view == DebugView::ShadingNormal) {
        f |= kFeatureViewShadingNormal;
    }
    if (material.base_color_texture >= 0) {
        f |= kFeatureBaseColorTexture;
        if (view == DebugView::MipLevel) {
            f |= kFeatureMipLevelView;
        }
    }
    return with_triplanar(scene, with_slot_filters(scene, material, v, view));
}

ShaderVariant instance_features(const scene::Scene& scene, const scene::Instance& instance,
                                DebugView view) {
    ShaderVariant v = material_features(scene, scene.materials[instance.material], view);
    FeatureMask& f = v.flags;
    const scene::Mesh& mesh = scene.meshes[instance.mesh];
    if (!mesh.colors.empty() && !(f & (kFeatureDisplacement | kFeatureViewFloor))) {
        f |= kFeatureVertexColor;
    }
    if (mesh.uv1.size() != mesh.vertices.size()) {
        f &= ~kFeatureUv1;
    }
    return v;
}

shader::Defines feature_defines(const ShaderVariant& variant) {
    shader::Defines d;
    for_each_feature_name(variant,
                          [&](const std::string& name) { d.emplace_back("HAVE_" + name, "1"); });
    for (const scene::TextureSlotInfo& s : scene::kSlots) {
        const auto filter = static_cast<std::uint32_t>(variant.filter(s.slot));
        if (filter != 0) {
            d.emplace_back(std::string(s.name) + "_FILTER", kFilterDefines[filter]);
        }
    }
    if (variant.has(kFeatureHeight)) {
        static constexpr const char* kSurfaceDefines[] = {"SURFACE_FLAT",
                                                          "SURFACE_BUMP",
                                                          "SURFACE_PARALLAX_OFFSET",
                                                          "SURFACE_PARALLAX_LIMITED",
                                                          "SURFACE_STEEP",
                                                          "SURFACE_OCCLUSION",
                                                          "SURFACE_RELIEF",
                                                          "SURFACE_DISPLACEMENT"};
        d.emplace_back("SURFACE", kSurfaceDefines[static_cast<int>(variant.surface) % 8]);
    }
    return d;
}

std::string feature_label(const ShaderVariant& variant) {
    std::string s;
    const auto add = [&](const std::string& name) {
        if (!s.empty()) {
            s += '|';
        }
        s += name;
    };
    for_each_feature_name(variant, add);
    for (const scene::TextureSlotInfo& slot : scene::kSlots) {
        const auto filter = static_cast<std::uint32_t>(variant.filter(slot.slot));
        if (filter != 0) {
            add(std::string(slot.name) + "_" + kFilterLabels[filter]);
        }
    }
    if (variant.has(kFeatureHeight)) {
        s += std::string("|SURFACE_") + scene::surface_name(variant.surface);
    }
    return s.empty() ? "none" : s;
}

std::vector<vk::DescriptorBinding> material_set_bindings(const ShaderVariant& variant) {
    std::vector<vk::DescriptorBinding> bindings;
    // Displacement reads the material block and the height in the tessellation stages.
    const VkShaderStageFlags tess =
        variant.has(kFeatureDisplacement)
            ? VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT
            : 0;
    for (const MaterialBuffer& b : kMaterialBuffers) {
        if (b.feature == 0 || variant.has(b.feature)) {
            bindings.push_back({b.binding, b.type,
                                b.binding == kMaterialUniformBinding ? b.stages | tess : b.stages});
        }
    }
    for (const scene::TextureSlotInfo& s : scene::kSlots) {
        if (variant.has(slot_texture_feature(s.slot))) {
            bindings.push_back({s.binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                VK_SHADER_STAGE_FRAGMENT_BIT});
        }
    }
    if (variant.has(kFeatureHeight)) {
        bindings.push_back({kHeightBinding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                            VK_SHADER_STAGE_FRAGMENT_BIT | tess});
    }
    return bindings;
}

}  // namespace texel::render
