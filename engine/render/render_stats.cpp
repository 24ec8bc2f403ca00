#include "render/render_stats.hpp"

namespace texel::render {

namespace {

// One texture's line: size, format, bytes, mips and upload times; where its pixels came
// from; which levels were uploaded.
void print_texture(std::FILE* out, const TextureStats& t) {
    std::fprintf(
        out,
        "  texture: %s %ux%u %s, %llu bytes (%llu without mips, +%.1f%%), mips: %s, staging "
        "%.1f ms, copy and mips %.1f ms\n",
        t.name.c_str(), t.width, t.height, t.format.c_str(),
        static_cast<unsigned long long>(t.bytes), static_cast<unsigned long long>(t.base_bytes),
        t.base_bytes ? 100.0 * (static_cast<double>(t.bytes) / t.base_bytes - 1.0) : 0.0,
        t.mips.c_str(), t.staging_ms, t.submit_ms);
    if (!t.origin.empty()) {
        std::fprintf(out, "    pixels: %s\n", t.origin.c_str());
    }
    if (t.uploaded_width && (t.uploaded_width != t.width || t.uploaded_height != t.height)) {
        std::fprintf(out, "    levels: from %ux%u (%s)\n", t.uploaded_width, t.uploaded_height,
                     t.levels_note.c_str());
    } else if (!t.levels_note.empty()) {
        std::fprintf(out, "    levels: all (%s)\n", t.levels_note.c_str());
    }
}

// The frame's GPU time and each pass's.
void print_passes(std::FILE* out, const RenderStats& s) {
    if (s.draw_gpu_ms) {
        std::fprintf(out, "draw: %.2f ms GPU, scene pass %.2f ms (submit and wait %.1f ms)\n",
                     *s.draw_gpu_ms, s.scene_gpu_ms.value_or(0.0), s.draw_submit_ms);
    } else {
        std::fprintf(out, "draw: n/a GPU (no timestamps; submit and wait %.1f ms)\n",
                     s.draw_submit_ms);
    }
    for (const PassTime& p : s.passes) {
        if (p.gpu_ms) {
            std::fprintf(out, "pass: %s %.3f ms\n", p.name.c_str(), *p.gpu_ms);
        } else {
            std::fprintf(out, "pass: %s n/a ms\n", p.name.c_str());
        }
    }
}

// The environment maps, the prefilter, the light maps and the IBL.
void print_lighting(std::FILE* out, const RenderStats& s) {
    for (const std::string& e : s.environment) {
        std::fprintf(out, "environment: %s\n", e.c_str());
    }
    if (!s.environment.empty()) {
        std::fprintf(out, "probe renders: %u", s.probe_renders);
        if (s.probe_gpu_ms) {
            std::fprintf(out, " (GPU %.2f ms)", *s.probe_gpu_ms);
        }
        std::fprintf(out, "\n");
    }
    if (!s.prefilter.empty()) {
        std::fprintf(out, "prefilter: %s\n", s.prefilter.c_str());
    }
    for (const std::string& line : s.light_maps) {
        std::fprintf(out, "light maps: %s\n", line.c_str());
    }
    for (const std::string& line : s.ibl) {
        std::fprintf(out, "ibl: %s\n", line.c_str());
    }
}

}  // namespace

void print_stats(std::FILE* out, const RenderStats& s) {
    std::fprintf(out, "device: %s%s\n", s.device.c_str(), s.validation ? " (validation on)" : "");
    std::fprintf(out, "scene load: %.1f ms\n", s.scene_load_ms);
    std::fprintf(out, "instance creation: %.1f ms\n", s.instance_ms);
    std::fprintf(out, "device creation: %.1f ms\n", s.device_ms);
    std::fprintf(out, "shader compilation: %.1f ms (%u compiled, %u cache hits)\n", s.shader_ms,
                 s.shaders_compiled, s.shader_cache_hits);
    std::fprintf(out, "shader variants: %zu\n", s.variants.size());
    for (const auto& v : s.variants) {
        std::fprintf(out, "  variant: %s\n", v.c_str());
    }
    std::fprintf(out, "pipeline creation: %.1f ms (pipeline cache %s)\n", s.pipeline_ms,
                 s.pipeline_cache_loaded ? "loaded from disk" : "empty");
    std::fprintf(out, "pipelines: %u\n", s.pipelines);
    std::fprintf(out, "pipelines built: %u (the others came from the pipeline library)\n",
                 s.pipelines_built);
    for (const auto& f : s.pipeline_features) {
        std::fprintf(out, "  pipeline: %s\n", f.c_str());
    }
    std::fprintf(out, "post-process pipelines: %u\n", s.post_pipelines);
    std::fprintf(out, "draws: %u (%u blended)\n", s.draws, s.blended_draws);
    std::fprintf(out, "lights: %u\n", s.lights);
    std::fprintf(out, "scene upload: %s\n",
                 s.scene_uploaded ? "by this render" : "reused (prepared earlier)");
    std::fprintf(out,
                 "upload and mips: %.1f ms (meshes %.1f ms, textures %.1f ms, %u submit%s %.1f ms; "
                 "mips: %s, %.2f ms GPU)\n",
                 s.upload_ms, s.mesh_upload_ms, s.texture_upload_ms, s.upload_submits,
                 s.upload_submits == 1 ? "" : "s", s.upload_submit_ms, s.mip_paths.c_str(),
                 s.mip_gpu_ms);
    std::fprintf(out, "textures: %u (%llu)\n", s.textures,
                 static_cast<unsigned long long>(s.texture_bytes));
    std::fprintf(out, "texture bytes without mips: %llu\n",
                 static_cast<unsigned long long>(s.texture_base_bytes));
    for (const TextureStats& t : s.texture_list) {
        print_texture(out, t);
    }
    std::fprintf(out, "default anisotropy: %g (%s)\n", static_cast<double>(s.default_anisotropy),
                 s.default_anisotropy_source.c_str());
    for (const std::string& sampler : s.samplers) {
        std::fprintf(out, "  sampler: %s\n", sampler.c_str());
    }
    std::fprintf(out, "buffers: %llu bytes\n", static_cast<unsigned long long>(s.buffer_bytes));
    print_passes(out, s);
    std::fprintf(out, "barriers: %u (derived from the passes' image uses)\n", s.barriers);
    if (s.tessellated_vertices) {
        std::fprintf(out, "tessellation: %llu evaluated vertices, %llu primitives\n",
                     static_cast<unsigned long long>(*s.tessellated_vertices),
                     static_cast<unsigned long long>(s.tessellated_primitives.value_or(0)));
    }
    print_lighting(out, s);
    std::fprintf(out, "readback: %.1f ms\n", s.readback_ms);
    std::fprintf(out, "file write: %.1f ms\n", s.write_ms);
    std::fprintf(out, "device memory: %llu bytes peak, %u allocations\n",
                 static_cast<unsigned long long>(s.memory_peak_bytes), s.memory_allocations);
}

}  // namespace texel::render
