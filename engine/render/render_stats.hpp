#pragma once
// Per-phase figures of one render, printed by `texel render --stats`.

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "core/timer.hpp"

namespace texel::render {

struct TextureStats {
    std::string name;
    std::uint32_t width = 0, height = 0;
    std::string format;
    std::uint64_t bytes = 0;       // as uploaded (with mips, or the rip-map atlas)
    std::uint64_t base_bytes = 0;  // level 0 alone
    std::string mips;              // none, blit, cpu, ripmap (cpu)
    double staging_ms = 0.0;       // wall time: pyramid (cpu), staging buffer and its fill
    double submit_ms = 0.0;        // copy and blits: GPU time, or the submit's wall time
    std::string origin;            // "decoded", "texture cache"; empty: made in memory
    std::uint32_t uploaded_width = 0, uploaded_height = 0;  // the first level uploaded
    std::string levels_note;  // why levels above it were left out (or none were)
};

struct RenderStats {
    std::string device;
    bool validation = false;
    double scene_load_ms = 0.0;  // filled by the caller (file parsing, image decoding)
    double instance_ms = 0.0;
    double device_ms = 0.0;
    double shader_ms = 0.0;
    std::uint32_t shaders_compiled = 0;
    std::uint32_t shader_cache_hits = 0;
    std::vector<std::string> variants;  // "file[DEFINES]" for every shader module made
    double pipeline_ms = 0.0;
    std::uint32_t pipelines = 0;        // scene pipelines used (one per material feature set drawn)
    std::uint32_t pipelines_built = 0;  // pipelines this render made (0: all from the library)
    std::uint32_t post_pipelines = 0;   // full-screen passes (tonemap)
    std::vector<std::string> pipeline_features;  // each scene pipeline's feature label
    std::uint32_t draws = 0;
    std::uint32_t blended_draws = 0;  // alpha-blended, sorted back to front
    std::uint32_t lights = 0;
    bool pipeline_cache_loaded = false;
    bool scene_uploaded = false;     // this render uploaded the scene (not one prepared earlier)
    double upload_ms = 0.0;          // meshes + textures + uniforms, wall time
    double mesh_upload_ms = 0.0;     // staging
    double texture_upload_ms = 0.0;  // staging, CPU mips and transcodes included
    double upload_submit_ms = 0.0;   // the uploads' submits: copies and blits
    std::uint32_t upload_submits = 0;
    double mip_gpu_ms = 0.0;  // blit chains, GPU time
    std::uint32_t textures = 0;
    std::uint64_t texture_bytes = 0;       // texel data of all levels
    std::uint64_t texture_base_bytes = 0;  // level 0 only
    std::uint64_t buffer_bytes = 0;        // vertex, index and uniform data
    std::string mip_paths;                 // how mips were made, e.g. "blit"
    std::vector<TextureStats> texture_list;
    std::vector<std::string> samplers;      // per texture: its sampler state as used
    float default_anisotropy = 1.0f;        // what samplers without a named filter got
    std::string default_anisotropy_source;  // "set by the caller" or the device rule
    double draw_submit_ms = 0.0;            // wall time of the frame's submit + wait
    std::optional<double> draw_gpu_ms;      // timestamp queries (scene + tonemap passes)
    std::optional<double> scene_gpu_ms;     // timestamp queries, scene pass only
    std::vector<PassTime> passes;           // in the order they ran, one submit
    std::uint32_t barriers = 0;             // image barriers derived for the pass list
    double readback_ms = 0.0;
    double write_ms = 0.0;
    // Environment maps made or reused for this render ("environment cube 64^2 from ...:
    // 3.1 ms"), and the probe captures it rendered.
    std::vector<std::string> environment;
    std::vector<std::string> light_maps;  // highlight cubes baked, projector textures made
    double light_bake_ms = 0.0;           // CPU time of the highlight cubes this render baked
    std::uint32_t lights_splatted = 0;    // their lights too sharp for the map (splatted)
    std::uint32_t probe_renders = 0;
    // GPU time of the probe captures this render made (faces and their mips; a submit of
    // their own before the frame's); empty when it made none or without timestamps.
    std::optional<double> probe_gpu_ms;
    // Image-based lighting: "N ms" when this render prefiltered the environment, "cached"
    // when the maps came from the disk cache, "reused" when an earlier render of the scene
    // made them; empty when nothing was lit by it. `ibl` says what lit it.
    std::string prefilter;
    std::vector<std::string> ibl;
    // Displaced draws of the camera's scene pass (a pipeline-statistics query, when the
    // device has one): tessellated vertices and the primitives they made.
    std::optional<std::uint64_t> tessellated_vertices;
    std::optional<std::uint64_t> tessellated_primitives;
    std::uint64_t memory_peak_bytes = 0;
    std::uint32_t memory_allocations = 0;
};

void print_stats(std::FILE* out, const RenderStats& stats);

}  // namespace texel::render
