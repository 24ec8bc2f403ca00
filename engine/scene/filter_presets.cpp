#include "scene/filter_presets.hpp"

namespace texel::scene {
namespace {

Sampler make(Filter mag, Filter min, MipFilter mip, float anisotropy = 1.0f) {
    Sampler s;
    s.mag = mag;
    s.min = min;
    s.mip = mip;
    s.max_anisotropy = anisotropy;
    return s;
}

}  // namespace

std::vector<FilterPreset> minification_presets() {
    using F = Filter;
    using M = MipFilter;
    std::vector<FilterPreset> p = {
        {"point", make(F::Nearest, F::Nearest, M::None)},
        {"bilinear", make(F::Linear, F::Linear, M::None)},
        {"nearest-mipmap-nearest", make(F::Nearest, F::Nearest, M::Nearest)},
        {"linear-mipmap-nearest", make(F::Linear, F::Linear, M::Nearest)},
        {"nearest-mipmap-linear", make(F::Nearest, F::Nearest, M::Linear)},
        {"linear-mipmap-linear", make(F::Linear, F::Linear, M::Linear)},
    };
    for (float a : {2.0f, 4.0f, 8.0f, 16.0f}) {
        p.push_back({"aniso-" + std::to_string(static_cast<int>(a)),
                     make(F::Linear, F::Linear, M::Linear, a)});
    }
    for (auto [name, mode] :
         {std::pair{"ripmap", RipMap::Full}, std::pair{"ripmap-2:1", RipMap::Ratio2},
          std::pair{"ripmap-4:1", RipMap::Ratio4}}) {
        Sampler s = make(F::Linear, F::Linear, M::None);
        s.ripmap = mode;
        p.push_back({name, s});
    }
    return p;
}

std::vector<FilterPreset> magnification_presets() {
    std::vector<FilterPreset> p = {
        {"nearest", make(Filter::Nearest, Filter::Nearest, MipFilter::None)},
        {"bilinear", make(Filter::Linear, Filter::Linear, MipFilter::None)},
        {"bicubic-bspline", make(Filter::Linear, Filter::Linear, MipFilter::None)},
        {"bicubic-catmull-rom", make(Filter::Linear, Filter::Linear, MipFilter::None)},
    };
    p[2].sampler.shader_filter = ShaderFilter::BicubicBSpline;
    p[3].sampler.shader_filter = ShaderFilter::BicubicCatmullRom;
    for (FilterPreset& f : p) {
        f.sampler.wrap_s = f.sampler.wrap_t = Wrap::ClampToEdge;
    }
    return p;
}

std::vector<FilterPreset> render_filter_presets() {
    std::vector<FilterPreset> p = minification_presets();
    for (auto [name, filter] : {std::pair{"bicubic-bspline", ShaderFilter::BicubicBSpline},
                                std::pair{"catmull-rom", ShaderFilter::BicubicCatmullRom}}) {
        Sampler s = make(Filter::Linear, Filter::Linear, MipFilter::Linear);
        s.shader_filter = filter;
        p.push_back({name, s});
    }
    for (std::uint32_t taps : {2u, 4u, 8u}) {
        Sampler s = make(Filter::Linear, Filter::Linear, MipFilter::Linear);
        s.shader_filter = ShaderFilter::Footprint;
        s.footprint_taps = taps;
        p.push_back({"footprint-" + std::to_string(taps), s});
    }
    // Bilinear taps on the nearest level instead of trilinear ones: half the texel reads.
    for (std::uint32_t taps : {2u, 4u}) {
        Sampler s = make(Filter::Linear, Filter::Linear, MipFilter::Nearest);
        s.shader_filter = ShaderFilter::Footprint;
        s.footprint_taps = taps;
        p.push_back({"footprint-fast-" + std::to_string(taps), s});
    }
    return p;
}

std::optional<Sampler> find_render_filter(const std::string& name) {
    for (const FilterPreset& p : render_filter_presets()) {
        if (p.name == name) {
            return p.sampler;
        }
    }
    return std::nullopt;
}

}  // namespace texel::scene
