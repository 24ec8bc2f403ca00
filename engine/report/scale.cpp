#include "report/scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/timer.hpp"
#include "image/image_io.hpp"
#include "math/camera.hpp"
#include "report/output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"
#include "session/device.hpp"
#include "session/session.hpp"

namespace texel::report {
namespace {

// One measured point of a curve: the work, and the costs measured for it.
struct Point {
    double work = 0.0;
    double prepare_ms = 0.0;  // prepare: the scene's upload
    double first_ms = 0.0;    // the first render (what it builds, on a warm renderer)
    double frame_ms = 0.0;    // steady frames, median; a batch: its wall time per job
    bool noisy = true;
    double batch_ms = 0.0;  // a batch: its whole wall time, the session's start included
    // A texture file (Curve::files): one render in a fresh session with an empty texture
    // cache and one with the cache that render left, start to end, and the device memory of
    // the textures uploaded.
    double cold_ms = 0.0;
    double warm_ms = 0.0;
    double texture_mb = 0.0;
};

struct Curve {
    std::string name;       // "triangles", "output pixels msaa 1" ...
    std::string work_unit;  // "triangles", "pixels", "textures", "texels", "jobs"
    std::vector<Point> points;
    bool batch = false;  // points hold batch_ms and frame_ms only
    bool files = false;  // points hold cold_ms, warm_ms and texture_mb only
};

// Prepare and render `s` once (cold), then `frames` steady frames.
Result<Point> measure(render::Renderer& renderer, const scene::Scene& s,
                      const render::RenderSettings& rs, std::uint32_t frames, double work) {
    const Timer timer;
    auto prepared = renderer.prepare(s);
    TEXEL_TRY(prepared);
    const double prepare_ms = timer.elapsed_ms();
    auto timed = timed_render(renderer, **prepared, rs, frames);
    TEXEL_TRY(timed);
    Point p;
    p.work = work;
    p.prepare_ms = prepare_ms;
    p.first_ms = timed->first_ms;
    p.frame_ms = timed->frame_ms;
    p.noisy = timed->noisy;
    return p;
}

render::RenderSettings settings(std::uint32_t side, std::uint32_t msaa) {
    render::RenderSettings rs;
    rs.width = rs.height = side;
    rs.msaa = msaa;
    rs.background = glm::vec4(0.0f);
    return rs;
}

scene::Scene one_mesh(scene::Mesh mesh, const std::string& name) {
    scene::Scene s;
    s.name = name;
    s.meshes.push_back(std::move(mesh));
    scene::Material m;
    m.base_color = {0.8f, 0.7f, 0.6f, 1.0f};
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = math::orbit(glm::vec3(0.0f), 20.0f, 15.0f, 3.0f);
    return s;
}

// A texture of `side`^2 texels, its content from `seed` (distinct per texture).
image::Image pattern(std::uint32_t side, std::uint32_t seed) {
    image::Image img(side, side, 4, image::PixelType::U8);
    auto* p = reinterpret_cast<std::uint8_t*>(img.data());
    for (std::uint32_t y = 0; y < side; ++y) {
        for (std::uint32_t x = 0; x < side; ++x, p += 4) {
            const std::uint32_t v = (x * 7 + y * 13 + seed * 31) & 255u;
            p[0] = static_cast<std::uint8_t>(v);
            p[1] = static_cast<std::uint8_t>(((x / 8 + y / 8 + seed) & 1u) * 200u);
            p[2] = static_cast<std::uint8_t>(seed * 17u);
            p[3] = 255;
        }
    }
    return img;
}

// `count` quads in a square grid filling the view, each with its own texture.
scene::Scene textured_quads(std::uint32_t count, std::uint32_t side) {
    scene::Scene s;
    s.name = std::to_string(count) + " textured quads";
    const auto columns = static_cast<std::uint32_t>(std::ceil(std::sqrt(double(count))));
    s.meshes.push_back(scene::make_quad(2.0f / columns, {0.0f, 0.0f}, {1.0f, 1.0f}));
    for (std::uint32_t i = 0; i < count; ++i) {
        std::string name = "texture ";  // (GCC 12 warns wrongly of "t" + a temporary)
        name += std::to_string(i);
        s.textures.push_back({std::move(name), pattern(side, i), image::TexelFormat::Rgba8Srgb});
        scene::Material m;
        m.base_color_texture = static_cast<int>(i);
        s.materials.push_back(m);
        const float x = -1.0f + (i % columns + 0.5f) * 2.0f / columns;
        const float y = -1.0f + (i / columns + 0.5f) * 2.0f / columns;
        s.instances.push_back(
            {0, static_cast<int>(i), glm::translate(glm::mat4(1.0f), glm::vec3(x, y, 0.0f))});
    }
    s.camera.pose = math::orbit(glm::vec3(0.0f), 0.0f, 0.0f, 2.6f);
    return s;
}

void print_point(const Curve& c, const Point& p) {
    std::printf("%-30s %10.0f %-8s  prepare %8.1f ms  first %8.1f ms  frame %8.2f ms\n",
                c.name.c_str(), p.work, c.work_unit.c_str(), p.prepare_ms, p.first_ms, p.frame_ms);
}

// One point of `c`: `s` measured with `rs`, recorded and printed.
Status add_point(Curve& c, render::Renderer& r, const scene::Scene& s,
                 const render::RenderSettings& rs, std::uint32_t frames, double work) {
    auto p = measure(r, s, rs, frames, work);
    TEXEL_TRY(p);
    c.points.push_back(*p);
    print_point(c, *p);
    return ok_status();
}

struct Sweep {
    std::vector<std::uint32_t> subdivisions, sides, counts, texture_sides, jobs, file_sides;
    std::uint32_t frames = 5;
};

Status triangle_curve(render::Renderer& r, const Sweep& w, Progress& progress,
                      std::vector<Curve>& out) {
    Curve c{"triangles", "triangles", {}};
    for (std::uint32_t sub : w.subdivisions) {
        scene::Scene s = one_mesh(scene::make_icosphere(1.0f, sub), "icosphere");
        const double tris = static_cast<double>(s.meshes[0].indices.size() / 3);
        progress.next("triangles " + std::to_string(static_cast<std::uint64_t>(tris)));
        TEXEL_TRY(add_point(c, r, s, settings(256, 1), w.frames, tris));
    }
    out.push_back(std::move(c));
    return ok_status();
}

Status output_curves(render::Renderer& r, const Sweep& w, Progress& progress,
                     std::vector<Curve>& out) {
    auto sphere = scene::make_builtin_scene("sphere");
    TEXEL_TRY(sphere);
    for (std::uint32_t msaa : {1u, 4u}) {
        Curve c{"output pixels, msaa " + std::to_string(msaa), "pixels", {}};
        for (std::uint32_t side : w.sides) {
            progress.next(c.name + " " + std::to_string(side) + "^2");
            TEXEL_TRY(
                add_point(c, r, *sphere, settings(side, msaa), w.frames, double(side) * side));
        }
        out.push_back(std::move(c));
    }
    return ok_status();
}

Status texture_curves(render::Renderer& r, const Sweep& w, Progress& progress,
                      std::vector<Curve>& out) {
    Curve count{"textures (64^2 each)", "textures", {}};
    for (std::uint32_t n : w.counts) {
        progress.next("textures " + std::to_string(n));
        TEXEL_TRY(add_point(count, r, textured_quads(n, 64), settings(256, 1), w.frames, n));
    }
    out.push_back(std::move(count));
    // One quad, its texture seen 64 pixels wide (minified) and across the whole view.
    for (const auto& [name, distance] :
         {std::pair<const char*, float>{"texture side, seen at 64 px", 10.4f},
          std::pair<const char*, float>{"texture side, full view", 2.6f}}) {
        Curve c{name, "texels", {}};
        for (std::uint32_t side : w.texture_sides) {
            progress.next(std::string(name) + " " + std::to_string(side) + "^2");
            scene::Scene s = textured_quads(1, side);
            s.camera.pose = math::orbit(glm::vec3(0.0f), 0.0f, 0.0f, distance);
            TEXEL_TRY(add_point(c, r, s, settings(256, 1), w.frames, double(side) * side));
        }
        out.push_back(std::move(c));
    }
    return ok_status();
}

// Batches of `n` jobs in a session of their own (as texel batch runs them: the device made
// once, the scene loaded once, each job a view of its own at 256^2 read back): the whole
// batch's wall time and the time per job.
Status batch_curve(const Request& request, const std::vector<std::uint32_t>& sizes,
                   Progress& progress, std::vector<Curve>& out) {
    Curve c{"batch jobs (per job)", "jobs", {}, true};
    for (std::uint32_t n : sizes) {
        progress.next("batch of " + std::to_string(n) + " jobs");
        const Timer timer;
        session::Session session({request.validate, request.device, false});
        const session::SceneSource source;  // builtin:sphere
        for (std::uint32_t i = 0; i < n; ++i) {
            session::View view;
            const float azimuth = 360.0f * static_cast<float>(i) / static_cast<float>(n);
            view.camera = [azimuth](const scene::Scene& s) -> Result<scene::Camera> {
                scene::Camera camera = s.camera;
                camera.pose = math::orbit(glm::vec3(0.0f), azimuth, 15.0f, 3.0f);
                return camera;
            };
            auto done = session.render(source, view, render::RenderSettings{});
            TEXEL_TRY(done);
        }
        if (session::Device* d = session.current_device()) {
            TEXEL_TRY(d->check_validation());
        }
        Point p;
        p.work = n;
        p.batch_ms = timer.elapsed_ms();
        p.frame_ms = p.batch_ms / n;
        p.noisy = false;
        c.points.push_back(p);
        std::printf("%-30s %10u jobs      batch %8.1f ms  per job %8.2f ms\n", c.name.c_str(), n,
                    p.batch_ms, p.frame_ms);
    }
    out.push_back(std::move(c));
    return ok_status();
}

// A glTF file in `folder`: one 2x2 quad facing +Z whose base colour is a `side`^2 PNG.
Result<std::filesystem::path> write_quad_file(const std::filesystem::path& folder,
                                              std::uint32_t side) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    const image::Image texture = pattern(side, 1).converted(image::PixelType::U8, 3);
    TEXEL_TRY(image::save_image(folder / "texture.png", texture));
    // 4 positions, 4 coordinates, 6 16-bit indices.
    const float positions[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const float uvs[] = {0, 1, 1, 1, 1, 0, 0, 0};
    const std::uint16_t indices[] = {0, 1, 2, 0, 2, 3};
    std::string bin(sizeof positions + sizeof uvs + sizeof indices, '\0');
    std::memcpy(bin.data(), positions, sizeof positions);
    std::memcpy(bin.data() + sizeof positions, uvs, sizeof uvs);
    std::memcpy(bin.data() + sizeof positions + sizeof uvs, indices, sizeof indices);
    TEXEL_TRY(write_file_atomic(folder / "quad.bin", bin));
    std::ostringstream gltf;
    gltf << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
"nodes": [{"mesh": 0}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
"materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}, "extensions": {"KHR_materials_unlit": {}}}],
"extensionsUsed": ["KHR_materials_unlit"],
"textures": [{"source": 0, "sampler": 0}], "samplers": [{"magFilter": 9729, "minFilter": 9987}],
"images": [{"uri": "texture.png"}],
"buffers": [{"uri": "quad.bin", "byteLength": )"
         << bin.size() << R"(}],
"bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
              {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
              {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]}
)";
    TEXEL_TRY(write_file_atomic(folder / "quad.gltf", gltf.str()));
    return folder / "quad.gltf";
}

// $TEXEL_CACHE_DIR set for a scope (the sessions below read and write their texture cache
// there), the earlier value restored after.
class CacheDirScope {
public:
    explicit CacheDirScope(const std::filesystem::path& dir) {
        if (const char* old = std::getenv("TEXEL_CACHE_DIR")) {
            m_old = old;
        }
        ::setenv("TEXEL_CACHE_DIR", dir.c_str(), 1);
    }
    ~CacheDirScope() {
        if (m_old) {
            ::setenv("TEXEL_CACHE_DIR", m_old->c_str(), 1);
        } else {
            ::unsetenv("TEXEL_CACHE_DIR");
        }
    }
    CacheDirScope(const CacheDirScope&) = delete;
    CacheDirScope& operator=(const CacheDirScope&) = delete;

private:
    std::optional<std::string> m_old;
};

// One render of `file` from `distance` in a session of its own (the device made, the file
// loaded with the levels the view samples, uploaded, rendered at 256^2, the cache written):
// its wall time and the textures' device memory.
Result<std::pair<double, double>> single_shot(const Request& request,
                                              const std::filesystem::path& file, float distance) {
    const Timer timer;
    session::Session session({request.validate, request.device, false});
    session::SceneSource source;
    source.file = file;
    session::View view;
    view.camera = [distance](const scene::Scene&) -> Result<scene::Camera> {
        scene::Camera camera;  // not the file's automatic one: its planes fit a nearer view
        camera.pose = math::orbit(glm::vec3(0.0f), 0.0f, 0.0f, distance);
        return camera;
    };
    render::RenderSettings rs;
    rs.read_hdr = false;
    auto done = session.render(source, view, rs);
    TEXEL_TRY(done);
    session.join_cache_writes();
    if (session::Device* d = session.current_device()) {
        TEXEL_TRY(d->check_validation());
    }
    return std::pair{timer.elapsed_ms(),
                     static_cast<double>(done->stats.texture_bytes) / (1 << 20)};
}

// A quad whose texture is a PNG file of each side, seen 64 pixels wide and across the
// view: a cold single shot (empty texture cache) and a warm one (the cache it left), each
// in a session of its own (warm: the median of three), and the textures' device memory. Only the
// levels the view samples are loaded and uploaded (session::TextureLevels::View).
Status texture_file_curves(const std::filesystem::path& dir, const Request& request,
                           const std::vector<std::uint32_t>& sides, Progress& progress,
                           std::vector<Curve>& out) {
    const std::filesystem::path work = dir / "scale_files";
    std::error_code ec;
    std::filesystem::remove_all(work, ec);
    std::vector<std::filesystem::path> files;
    for (std::uint32_t side : sides) {
        progress.next("texture file " + std::to_string(side) + "^2");
        auto file = write_quad_file(work / std::to_string(side), side);
        TEXEL_TRY(file);
        files.push_back(*file);
    }
    // What a session's first render in this process pays once (the unlit pipeline, the
    // driver's first use of a fresh device) is paid here, not by the first point.
    if (!files.empty()) {
        const CacheDirScope cache(work / "warm-up");
        TEXEL_TRY(single_shot(request, files.front(), 2.6f));
    }
    for (const auto& [name, distance] :
         {std::pair<const char*, float>{"texture file side, seen at 64 px", 10.4f},
          std::pair<const char*, float>{"texture file side, full view", 2.6f}}) {
        Curve c{name, "texels", {}, false, true};
        for (std::size_t i = 0; i < sides.size(); ++i) {
            progress.next(std::string(name) + " " + std::to_string(sides[i]) + "^2");
            const CacheDirScope cache(work / ("cache " + std::to_string(c.points.size()) +
                                              (distance > 5.0f ? " far" : " near")));
            auto cold = single_shot(request, files[i], distance);
            TEXEL_TRY(cold);
            // Warm: the median of three (one shot is a few tens of milliseconds, noisy).
            std::vector<double> warm_ms;
            double texture_mb = 0.0;
            for (int k = 0; k < 3; ++k) {
                auto warm = single_shot(request, files[i], distance);
                TEXEL_TRY(warm);
                warm_ms.push_back(warm->first);
                texture_mb = warm->second;
            }
            std::sort(warm_ms.begin(), warm_ms.end());
            Point p;
            p.work = double(sides[i]) * sides[i];
            p.cold_ms = cold->first;
            p.warm_ms = warm_ms[1];
            p.texture_mb = texture_mb;
            p.noisy = false;
            c.points.push_back(p);
            std::printf("%-34s %6u^2   cold %8.1f ms  warm %8.1f ms  textures %8.2f MiB\n", name,
                        sides[i], p.cold_ms, p.warm_ms, p.texture_mb);
        }
        // Seen at 64 pixels a larger file should cost a warm shot little more than 1024^2.
        const auto base = std::find(sides.begin(), sides.end(), 1024u);
        for (std::size_t i = 0; distance > 5.0f && base != sides.end() && i < sides.size(); ++i) {
            if (sides[i] > 1024u) {
                std::printf("warm single shot at 64 px: %u^2 costs %.2fx 1024^2\n", sides[i],
                            c.points[i].warm_ms / c.points[base - sides.begin()].warm_ms);
            }
        }
        out.push_back(std::move(c));
    }
    std::filesystem::remove_all(work, ec);
    return ok_status();
}

// A count as the CSV writes it: all its digits.
std::uint64_t whole(double work) {
    return static_cast<std::uint64_t>(std::llround(work));
}

// DIR/scale.csv (every point), DIR/scale_slopes.csv (each curve's slope per cost) and
// DIR/scale.png (frame cost against work, each relative to its curve's smallest).
Status write_scale(const std::filesystem::path& dir, const std::vector<Curve>& curves) {
    std::ostringstream csv, slopes;
    csv << "curve,work,work_unit,prepare_ms,first_ms,frame_ms,frame_noisy,batch_ms,cold_ms,warm_ms,"
           "texture_mb\n";
    slopes << "curve,cost,slope,work_from,work_to\n";
    image::PlotSpec plot;
    plot.title = "scale: steady frame (texture files: warm single shot) against the work";
    plot.x_label = "work / smallest work (log scale)";
    plot.y_label = "time / the curve's smallest (log scale)";
    plot.log_x = plot.log_y = true;
    for (const Curve& c : curves) {
        image::PlotSeries series;
        series.name = c.name;
        set_series_color(series, plot.series.size());
        std::vector<std::pair<double, double>> prepare, first, frame, batch, cold, warm, memory;
        for (const Point& p : c.points) {
            if (c.files) {
                csv << '"' << c.name << "\"," << whole(p.work) << ',' << c.work_unit << ",,,,,,"
                    << csv_number(p.cold_ms) << ',' << csv_number(p.warm_ms) << ','
                    << csv_number(p.texture_mb, 3) << '\n';
                cold.emplace_back(p.work, p.cold_ms);
                warm.emplace_back(p.work, p.warm_ms);
                memory.emplace_back(p.work, p.texture_mb);
                series.points.push_back({p.work / c.points.front().work,
                                         p.warm_ms / c.points.front().warm_ms, "", false, false});
                continue;
            }
            if (c.batch) {
                csv << '"' << c.name << "\"," << whole(p.work) << ',' << c.work_unit << ",,,"
                    << csv_number(p.frame_ms, 3) << ",no," << csv_number(p.batch_ms) << ",,,\n";
                frame.emplace_back(p.work, p.frame_ms);
                batch.emplace_back(p.work, p.batch_ms);
                series.points.push_back({p.work / c.points.front().work,
                                         p.frame_ms / c.points.front().frame_ms, "", false, false});
                continue;
            }
            csv << '"' << c.name << "\"," << whole(p.work) << ',' << c.work_unit << ','
                << csv_number(p.prepare_ms) << ',' << csv_number(p.first_ms) << ','
                << csv_number(p.frame_ms, 3) << ',' << (p.noisy ? "yes" : "no") << ",,,,\n";
            prepare.emplace_back(p.work, p.prepare_ms);
            first.emplace_back(p.work, p.first_ms);
            frame.emplace_back(p.work, p.frame_ms);
            series.points.push_back({p.work / c.points.front().work,
                                     p.frame_ms / c.points.front().frame_ms, "", false, p.noisy});
        }
        for (const auto& [cost, pts] :
             {std::pair{"prepare", &prepare}, std::pair{"first", &first},
              std::pair{c.batch ? "per job" : "frame", &frame}, std::pair{"batch", &batch},
              std::pair{"cold", &cold}, std::pair{"warm", &warm},
              std::pair{"texture memory", &memory}}) {
            if (pts->empty()) {
                continue;
            }
            const double slope = log_log_slope(*pts);
            slopes << '"' << c.name << "\"," << cost << ',' << csv_number(slope, 3) << ','
                   << whole(c.points.front().work) << ',' << whole(c.points.back().work) << '\n';
            std::printf("slope %-28s %-5s %6.3f\n", c.name.c_str(), cost, slope);
        }
        plot.series.push_back(std::move(series));
    }
    return write_report(dir, {{"scale.csv", csv.str()}, {"scale_slopes.csv", slopes.str()}},
                        {{"scale.png", &plot}});
}

}  // namespace

double log_log_slope(const std::vector<std::pair<double, double>>& points) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [x, y] : points) {
        if (!(x > 0.0) || !(y > 0.0)) {
            continue;
        }
        const double lx = std::log(x), ly = std::log(y);
        n += 1;
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
    }
    const double d = n * sxx - sx * sx;
    return n >= 2 && d > 0.0 ? (n * sxy - sx * sy) / d : 0.0;
}

int report_scale(const std::filesystem::path& dir, const Request& request) {
    auto device = open_report(dir, request.validate, request.device);
    if (!device) {
        return report_fail(device.error());
    }
    render::Renderer& renderer = *(*device)->renderer;
    Sweep w;
    if (request.quick) {
        w = {{3, 4, 5, 6},
             {64, 128, 256, 512},
             {1, 10, 100},
             {256, 512, 1024},
             {1, 4, 16},
             {256, 1024},
             2};
    } else {
        w = {{3, 4, 5, 6, 7, 8},
             {64, 128, 256, 512, 1024, 2048, 4096},
             {1, 10, 100, 1000},
             {256, 512, 1024, 2048, 4096},
             {1, 4, 16, 64},
             {256, 1024, 4096, 16384},
             7};
    }
    Progress progress(w.subdivisions.size() + 2 * w.sides.size() + w.counts.size() +
                          2 * w.texture_sides.size() + w.jobs.size() + 3 * w.file_sides.size() + 1,
                      request.progress);
    // What a renderer makes once (pipelines, the BRDF table) is made here, not in the
    // first point of the first curve.
    for (std::uint32_t msaa : {1u, 4u}) {
        if (auto warm = measure(renderer, textured_quads(1, 64), settings(64, msaa), 0, 1); !warm) {
            return report_fail(warm.error());
        }
        if (auto warm = measure(renderer, one_mesh(scene::make_icosphere(1.0f, 1), "warm-up"),
                                settings(64, msaa), 0, 1);
            !warm) {
            return report_fail(warm.error());
        }
    }
    std::vector<Curve> curves;
    for (auto* sweep : {triangle_curve, output_curves, texture_curves}) {
        if (auto ok = sweep(renderer, w, progress, curves); !ok) {
            return report_fail(ok.error());
        }
    }
    if (auto ok = batch_curve(request, w.jobs, progress, curves); !ok) {
        return report_fail(ok.error());
    }
    if (auto ok = texture_file_curves(dir, request, w.file_sides, progress, curves); !ok) {
        return report_fail(ok.error());
    }
    progress.next("slopes");
    const Status written = write_scale(dir, curves);
    progress.end();
    if (auto ok = (*device)->check_validation(); !ok) {
        return report_fail(ok.error());
    }
    if (!written) {
        return report_fail(written.error());
    }
    std::printf("wrote %s\n", (dir / "scale.csv").c_str());
    return kExitOk;
}

}  // namespace texel::report
