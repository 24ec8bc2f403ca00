#include "report/registry.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/timer.hpp"
#include "report/compressed.hpp"
#include "report/environment.hpp"
#include "report/filtering.hpp"
#include "report/highlights.hpp"
#include "report/ibl.hpp"
#include "report/materials.hpp"
#include "report/normal_bake.hpp"
#include "report/scale.hpp"
#include "report/stability.hpp"
#include "report/surface.hpp"
#include "report/temporal.hpp"
#include "report/tess_surface.hpp"
#include "report/uv_distortion.hpp"

namespace texel::report {
namespace {
namespace fs = std::filesystem;

using Table = std::vector<std::vector<std::string>>;

// RFC 4180 CSV: fields may be quoted ("" inside a quoted field is one quote).
Table read_csv(const fs::path& path) {
    Table rows;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> fields(1);
        bool quoted = false;
        for (std::size_t i = 0; i < line.size(); ++i) {
            const char c = line[i];
            if (quoted) {
                if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                    fields.back() += '"';
                    ++i;
                } else if (c == '"') {
                    quoted = false;
                } else {
                    fields.back() += c;
                }
            } else if (c == '"') {
                quoted = true;
            } else if (c == ',') {
                fields.emplace_back();
            } else {
                fields.back() += c;
            }
        }
        rows.push_back(std::move(fields));
    }
    return rows;
}

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '&':
                out += "&amp;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// An HTML table of `rows` (the first is the header); rows whose `mark_column` is "yes"
// are emphasised (the Pareto front, passing cases).
std::string html_table(const Table& rows, int mark_column = -1, const char* mark_class = "") {
    std::ostringstream h;
    h << "<table>\n";
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const bool marked = r > 0 && mark_column >= 0 &&
                            static_cast<std::size_t>(mark_column) < rows[r].size() &&
                            rows[r][mark_column] == "yes";
        h << (marked ? std::string("<tr class=\"") + mark_class + "\">" : std::string("<tr>"));
        for (const std::string& cell : rows[r]) {
            h << (r == 0 ? "<th>" : "<td>") << escape(cell) << (r == 0 ? "</th>" : "</td>");
        }
        h << "</tr>\n";
    }
    h << "</table>\n";
    return h.str();
}

int column(const Table& t, const std::string& name) {
    if (t.empty()) {
        return -1;
    }
    for (std::size_t i = 0; i < t[0].size(); ++i) {
        if (t[0][i] == name) {
            return static_cast<int>(i);
        }
    }
    return -1;
}

// The pictures a report left in DIR/REPORT/strips, in name order (the reference's name
// starts with 0_), each captioned with its name.
std::string strips(const fs::path& dir, const std::string& report, const std::string& title) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir / report / "strips", ec)) {
        if (e.path().extension() == ".png") {
            names.push_back(e.path().filename().string());
        }
    }
    if (names.empty()) {
        return {};
    }
    std::sort(names.begin(), names.end());
    std::ostringstream h;
    h << "<h3>" << escape(title) << "</h3>\n<div class=\"strips\">\n";
    for (const std::string& n : names) {
        std::string caption = n.substr(0, n.size() - 4);
        if (caption.rfind("0_", 0) == 0) {
            caption = caption.substr(2);
        }
        h << "<figure><img src=\"" << report << "/strips/" << n << "\" alt=\"" << escape(caption)
          << "\"><figcaption>" << escape(caption) << "</figcaption></figure>\n";
    }
    h << "</div>\n";
    return h.str();
}

std::string filtering_section(const fs::path& dir) {
    const Table t = read_csv(dir / "filtering" / "filtering.csv");
    const int pareto = column(t, "pareto");
    std::ostringstream h;
    h << "<p><img src=\"filtering/filtering.png\" alt=\"error against GPU time\"></p>\n";
    h << "<h3>Pareto front</h3>\n";
    Table front;
    if (!t.empty()) {
        front.push_back(t[0]);
        for (std::size_t r = 1; r < t.size(); ++r) {
            if (pareto >= 0 && t[r][pareto] == "yes") {
                front.push_back(t[r]);
            }
        }
    }
    h << html_table(front);
    h << "<h3>Every setting</h3>\n" << html_table(t, pareto, "front");
    h << "<p>Tables as CSV: <a href=\"filtering/filtering.csv\">filtering.csv</a>, "
         "<a href=\"filtering/filtering_memory.csv\">filtering_memory.csv</a>.</p>\n";
    h << "<h3>Memory: the notes' claims</h3>\n"
      << html_table(read_csv(dir / "filtering" / "filtering_memory.csv"));
    h << "<h3>Magnification: smooth functions against their exact values</h3>\n"
         "<p><img src=\"filtering/filtering_magnification.png\" alt=\"magnification error "
         "against GPU time\"></p>\n"
      << html_table(read_csv(dir / "filtering" / "filtering_magnification.csv"))
      << "<p>CSV: <a href=\"filtering/filtering_magnification.csv\">"
         "filtering_magnification.csv</a>.</p>\n";
    h << "<h3>Image strips (below the horizon; the reference first)</h3>\n<div class=\"strips\">\n";
    const int texture = column(t, "texture"), setting = column(t, "setting");
    std::string last_texture;
    for (std::size_t r = 1; r < t.size(); ++r) {
        if (texture < 0 || setting < 0) {
            break;
        }
        if (t[r][texture] != last_texture) {
            last_texture = t[r][texture];
            h << "<figure><img src=\"filtering/strips/"
              << strip_file_name(last_texture, "reference") << "\"><figcaption>"
              << escape(last_texture) << ": reference</figcaption></figure>\n";
        }
        h << "<figure><img src=\"filtering/strips/" << strip_file_name(t[r][texture], t[r][setting])
          << "\"><figcaption>" << escape(t[r][texture] + ": " + t[r][setting])
          << "</figcaption></figure>\n";
    }
    h << "</div>\n";
    return h.str();
}

std::string uv_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p><img src=\"uv-distortion/uv_distortion.png\" alt=\"texture stretch\"> "
         "<img src=\"uv-distortion/uv_distortion_time.png\" alt=\"angle distortion against CPU "
         "time\"></p>\n";
    h << html_table(read_csv(dir / "uv-distortion" / "uv_distortion.csv"));
    h << "<p>CSV: <a href=\"uv-distortion/uv_distortion.csv\">uv_distortion.csv</a>.</p>\n";
    return h.str();
}

std::string stability_section(const fs::path& dir) {
    const Table t = read_csv(dir / "stability" / "stability.csv");
    std::ostringstream h;
    h << "<p>Each case: what it stresses, the value measured, the bound it must meet and "
         "why, and the NaN/Inf values it produced (which must be 0).</p>\n";
    h << "<p><img src=\"stability/stability.png\" alt=\"value against bound per case\"></p>\n";
    h << html_table(t, column(t, "passed"), "pass");
    h << "<p>CSV: <a href=\"stability/stability.csv\">stability.csv</a>.</p>\n";
    return h.str();
}

std::string environment_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p>Every environment-mapping method against the CPU ray-traced reference, in linear "
         "HDR before tonemapping, over the mirror's pixels. Map size is the environment "
         "cube's face (sphere and paraboloid maps are twice that).</p>\n";
    h << "<p><img src=\"environment/environment.png\" alt=\"error against frame time\"></p>\n";
    h << html_table(read_csv(dir / "environment" / "environment_methods.csv"));
    h << "<h3>Parallax: a mirror away from the capture point</h3>\n";
    h << "<p><img src=\"environment/environment_parallax.png\" alt=\"error against d/D\"></p>\n";
    h << html_table(read_csv(dir / "environment" / "environment_parallax.csv"));
    h << strips(dir, "environment",
                "Image strips: the traced reference, then each method at its largest map");
    h << "<h3>Seams: radiance jump across cube face edges per mip level</h3>\n";
    h << html_table(read_csv(dir / "environment" / "environment_seams.csv"));
    h << "<p>CSV: <a href=\"environment/environment_methods.csv\">environment_methods.csv</a>, "
         "<a href=\"environment/environment_parallax.csv\">environment_parallax.csv</a>, "
         "<a href=\"environment/environment_seams.csv\">environment_seams.csv</a>.</p>\n";
    return h.str();
}

std::string surface_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p>Every surface-detail mode and knob on a tiled height field against true "
         "geometry: image RMSE against a dense displaced mesh, parallax hit coordinates "
         "against the exact ray-height-field intersection (texels), shading normals against "
         "the field's (degrees), and the scene pass's GPU time.</p>\n";
    h << "<p><img src=\"surface/surface.png\" alt=\"error against GPU time\"></p>\n";
    h << html_table(read_csv(dir / "surface" / "surface.csv"));
    h << strips(dir, "surface", "Image strips: the displaced mesh, then each mode at its defaults");
    h << "<p>CSV: <a href=\"surface/surface.csv\">surface.csv</a>.</p>\n";
    return h.str();
}

std::string temporal_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p>Frame-to-frame change along a camera move that the supersampled reference does "
         "not have (shimmering): every filter on the grazing plane (a dolly), every surface "
         "mode on the tile quad (a slow turn).</p>\n";
    h << "<p><img src=\"temporal/temporal.png\" alt=\"flicker against GPU time\"></p>\n";
    h << html_table(read_csv(dir / "temporal" / "temporal.csv"));
    h << "<p>CSV: <a href=\"temporal/temporal.csv\">temporal.csv</a>.</p>\n";
    return h.str();
}

std::string ibl_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p>Image-based lighting on builtin:sky against the brute-force integral over every "
         "source texel. Per roughness and n.v: the split sum as the shaders compute it "
         "(texel_error), the ideal split sum (its own error: the lobe of n = v = r) and the "
         "difference between them (sampling and the map). Then the prefiltered map against "
         "the exact lobe for sample counts and sizes with the prefilter's time, the firefly "
         "clamp on a single-texel sun, and irradiance from SH against small convolved "
         "cubes.</p>\n";
    h << "<p><img src=\"ibl/ibl.png\" alt=\"error against prefilter time\"></p>\n";
    for (const char* name : {"ibl_roughness", "ibl_samples", "ibl_clamp", "ibl_diffuse"}) {
        h << "<h3>" << name << "</h3>\n"
          << html_table(read_csv(dir / "ibl" / (std::string(name) + ".csv")));
    }
    h << "<p>CSV: <a href=\"ibl/ibl_roughness.csv\">ibl_roughness.csv</a>, "
         "<a href=\"ibl/ibl_samples.csv\">ibl_samples.csv</a>, "
         "<a href=\"ibl/ibl_clamp.csv\">ibl_clamp.csv</a>, "
         "<a href=\"ibl/ibl_diffuse.csv\">ibl_diffuse.csv</a>.</p>\n";
    return h.str();
}

std::string highlights_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p>Highlights from a light cube map (<code>--highlights cube:SIZE</code>) against the "
         "per-light evaluation they replace (<code>--highlights direct</code>), linear HDR, over "
         "the sphere's pixels, four coloured directional lights. The map's lobe is exact only "
         "for lights in the plane of the normal and the view and for one exponent or roughness "
         "per map; sharp lobes need big maps. Then the time of both as the number of lights "
         "grows: the loop's cost grows with it, the lookups' does not, and the bake "
         "(bake_ms, once per light set) grows with lights times texels.</p>\n";
    h << "<p><img src=\"highlights/highlights.png\" alt=\"error against cube size\"> "
         "<img src=\"highlights/highlights_time.png\" alt=\"time against lights\"></p>\n";
    h << html_table(read_csv(dir / "highlights" / "highlights_error.csv"));
    h << html_table(read_csv(dir / "highlights" / "highlights_time.csv"));
    h << "<h3>Projectors against the ray-traced projection</h3>\n"
         "<p><img src=\"highlights/projector.png\" alt=\"projector error against GPU "
         "time\"></p>\n"
      << html_table(read_csv(dir / "highlights" / "projector.csv"));
    h << "<p>CSV: <a href=\"highlights/highlights_error.csv\">highlights_error.csv</a>, "
         "<a href=\"highlights/highlights_time.csv\">highlights_time.csv</a>, "
         "<a href=\"highlights/projector.csv\">projector.csv</a>.</p>\n";
    return h.str();
}

std::string bake_normals_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p>texel bake-normals on a geodesic sphere (HIGH) and an icosahedron of 20 atlas "
         "islands (LOW): the RMSE of LOW with the baked map against HIGH, rendered alike, over "
         "the pixels both cover (LOW alone in rmse_low), per map side against the bake's "
         "time; then the bake's time as HIGH's triangles grow (its bounding-volume "
         "hierarchy).</p>\n";
    h << "<p><img src=\"bake-normals/bake_normals.png\" alt=\"error against bake time\"> "
         "<img src=\"bake-normals/bake_normals_time.png\" alt=\"time against triangles\"></p>\n";
    h << html_table(read_csv(dir / "bake-normals" / "bake_normals.csv"));
    h << "<p>CSV: <a href=\"bake-normals/bake_normals.csv\">bake_normals.csv</a>.</p>\n";
    return h.str();
}

std::string materials_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p>Each material module's image-based lobe as the shader weighs the prefiltered "
         "cube, against the exact integral of its BRDF under builtin:sky (relative RMS of "
         "luminance over the normals), and what each module adds to the scene pass of nine "
         "spheres under image-based light.</p>\n";
    h << "<p><img src=\"materials/materials.png\" alt=\"lobe error against roughness\"></p>\n";
    h << html_table(read_csv(dir / "materials" / "materials_cost.csv"));
    h << html_table(read_csv(dir / "materials" / "materials_lobes.csv"));
    h << "<p>CSV: <a href=\"materials/materials_lobes.csv\">materials_lobes.csv</a>, <a "
         "href=\"materials/materials_cost.csv\">materials_cost.csv</a>.</p>\n";
    return h.str();
}

std::string scale_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p>How a render's cost grows with its work: steady frame and cold single shot "
         "(prepare, upload and the first render) against an icosphere's triangles, the "
         "output's pixels at MSAA 1 and 4, the number of textures (a quad each, 64^2) and a "
         "texture's side, seen 64 pixels wide and across the view. The slope of each curve "
         "on log-log axes: 1 is cost in proportion to the work, below 1 a fixed cost "
         "dominating.</p>\n";
    h << "<p><img src=\"scale/scale.png\" alt=\"cost against work\"></p>\n";
    h << html_table(read_csv(dir / "scale" / "scale_slopes.csv"));
    h << html_table(read_csv(dir / "scale" / "scale.csv"));
    h << "<p>CSV: <a href=\"scale/scale.csv\">scale.csv</a>, <a "
         "href=\"scale/scale_slopes.csv\">scale_slopes.csv</a>.</p>\n";
    return h.str();
}

std::string tess_surface_section(const fs::path& dir) {
    std::ostringstream h;
    h << "<p><code>--tess-surface flat|phong|pn</code> on an icosahedron inscribed in the unit "
         "sphere, nothing displaced: the mean distance in pixels between its outline and the "
         "sphere's per tessellation level, against the scene pass's GPU time; then background "
         "pixels inside the flat outline of a coarse UV sphere and the cube (cracks).</p>\n";
    h << "<p><img src=\"tess-surface/tess_surface.png\" alt=\"silhouette error against GPU "
         "time\"> <img src=\"tess-surface/tess_surface_sheet.png\" alt=\"the modes\"></p>\n";
    h << html_table(read_csv(dir / "tess-surface" / "tess_surface.csv"));
    h << html_table(read_csv(dir / "tess-surface" / "tess_surface_cracks.csv"));
    h << "<p>CSV: <a href=\"tess-surface/tess_surface.csv\">tess_surface.csv</a>, <a "
         "href=\"tess-surface/tess_surface_cracks.csv\">tess_surface_cracks.csv</a>.</p>\n";
    return h.str();
}

// The quick filtering sweep `all --quick` and the test suite run.
FilteringReportOptions filtering_options(const Request& r) {
    FilteringReportOptions f;
    if (r.quick) {
        f.width = 128;
        f.height = 80;
        f.supersample = 4;
        f.frames = 3;
    } else {
        f.width = r.width;
        f.height = r.height;
        f.supersample = r.supersample;
        f.frames = r.frames;
    }
    f.msaa = r.msaa;
    f.validate = r.validate;
    f.device = r.device;
    f.progress = r.progress;
    return f;
}

// A report's options from its quick sweep or its defaults, with the common ones.
template <class Options>
Options swept(const Request& r, Options quick) {
    Options o = r.quick ? quick : Options{};
    o.validate = r.validate;
    o.device = r.device;
    o.progress = r.progress;
    return o;
}

int run_all(const fs::path& dir, const Request& request);

constexpr Module kModules[] = {
    {"filtering", "Texture filtering: error against GPU time",
     "error against GPU time of every minification setting, and of the magnification filters "
     "against exact functions (CSV + plots)",
     [](const fs::path& dir, const Request& r) {
         return report_filtering(dir, filtering_options(r));
     },
     filtering_section},
    {"uv-distortion", "Two-part mapping: texture stretch",
     "texture stretch and CPU time of every two-part mapping on each built-in object (CSV + "
     "plots)",
     [](const fs::path& dir, const Request& r) { return report_uv_distortion(dir, r.progress); },
     uv_section},
    {"environment", "Environment mapping: error against time, parallax, seams",
     "error against time of every environment-mapping method, parallax and seams (CSV + plots)",
     [](const fs::path& dir, const Request& r) {
         return report_environment(dir, swept(r, quick_environment_report()));
     },
     environment_section},
    {"surface", "Surface detail: bump and parallax against true geometry",
     "every surface-detail mode and knob against true geometry (CSV + plot)",
     [](const fs::path& dir, const Request& r) {
         SurfaceReportOptions quick;
         quick.quick = true;
         quick.frames = 1;
         return report_surface(dir, swept(r, quick));
     },
     surface_section},
    {"temporal", "Temporal flicker: every filter and surface mode along a camera move",
     "frame-to-frame flicker of every filter and surface-detail mode along a camera move, "
     "against a supersampled reference (CSV + plot)",
     [](const fs::path& dir, const Request& r) {
         return report_temporal(dir, swept(r, quick_temporal_report()));
     },
     temporal_section},
    {"ibl", "Image-based lighting: split sum against the brute-force integral",
     "image-based lighting's split sum, sample counts, map sizes, firefly clamp and irradiance "
     "against the brute-force integral (CSV + plot)",
     [](const fs::path& dir, const Request& r) {
         return report_ibl(dir, {r.quick, r.validate, r.device, r.progress});
     },
     ibl_section},
    {"highlights", "Highlights from a light cube map against direct evaluation",
     "highlights from a light cube map against direct evaluation per lobe and cube size, and "
     "time against the number of lights, and the projectors against the ray-traced projection "
     "(CSV + plots)",
     [](const fs::path& dir, const Request& r) {
         return report_highlights(dir, swept(r, quick_highlights_report()));
     },
     highlights_section},
    {"materials", "Material modules: their lobes against the brute-force integral, their cost",
     "the clear coat's and the dielectric's (KHR_materials_specular, _ior) image-based lobes "
     "against the brute-force integral per roughness and n.v, and each module's scene-pass GPU "
     "time (CSV + plot)",
     report_materials, materials_section},
    {"stability", "Stiff and extreme cases",
     "the stiff and extreme cases with their bounds (CSV + plot)",
     [](const fs::path& dir, const Request& r) {
         return report_stability(dir, {r.validate, r.device, r.progress});
     },
     stability_section},
    {"compressed", "Compressed glTF against the originals",
     "the compressed glTF sample models (KTX2 Basis Universal textures, Draco and quantized "
     "geometry) against their uncompressed forms: bytes, load time, GPU memory, error (CSV + "
     "plot)",
     [](const fs::path& dir, const Request& r) {
         CompressedReportOptions quick;
         quick.runs = 1;
         return report_compressed(dir, swept(r, quick));
     },
     nullptr},
    {"bake-normals", "Baked normal maps against the fine mesh",
     "a geodesic sphere's normals baked onto an icosahedron: render error against HIGH per map "
     "side and bake time, and bake time against HIGH's triangles (CSV + plots)",
     report_bake_normals, bake_normals_section},
    {"tess-surface", "Curved tessellated surfaces against the sphere",
     "displacement's flat, Phong and PN surfaces on an icosahedron: silhouette error against "
     "the analytic sphere and GPU time per tessellation level, and crack counts (CSV + plot)",
     report_tess_surface, tess_surface_section},
    {"scale", "How cost grows with the work",
     "frame and cold single-shot time against triangles, output pixels (MSAA 1 and 4), "
     "textures and texture side, with each curve's log-log slope (CSV + plot)",
     report_scale, scale_section},
    {"all", "Every report", "every report and DIR/index.html", run_all, nullptr},
};

int run_all(const fs::path& dir, const Request& request) {
    std::vector<const Module*> all;
    for (const Module& m : kModules) {
        if (m.section) {
            all.push_back(&m);
        }
    }
    Timer clock;
    std::ostringstream body;
    int code = kExitOk;
    // Each report shows its own measurements' progress, its label naming its place here: on
    // a terminal, that one redrawn line; on a pipe, a line as each report starts, then the
    // report's own lines.
    const Progress::Style style = request.progress.style;
    for (std::size_t i = 0; i < all.size(); ++i) {
        const Module& m = *all[i];
        std::string label;  // appends only: see Progress::status
        if (style == Progress::Style::Terminal) {
            label.append("report ").append(std::to_string(i + 1)).append("/");
            label.append(std::to_string(all.size())).append(", ");
        }
        label.append(m.name).append(" ");
        if (style == Progress::Style::Lines) {
            const double elapsed = clock.elapsed_ms() / 1000.0;
            std::string left;
            if (i > 0) {
                left = ", ~";
                left += std::to_string(static_cast<int>(elapsed / static_cast<double>(i) *
                                                        static_cast<double>(all.size() - i)));
                left += " s left";
            }
            std::fprintf(stderr, "report %zu of %zu: %s (%.0f s elapsed%s)\n", i + 1, all.size(),
                         std::string(m.name).c_str(), elapsed, left.c_str());
        }
        Request sub = request;
        sub.progress = {style, label};
        const int r = m.run(dir / m.name, sub);
        body << "<section id=\"" << m.name << "\">\n<h2>" << escape(std::string(m.title))
             << "</h2>\n";
        if (r != kExitOk) {
            code = kExitFailure;
            body << "<p class=\"failed\">This report failed (exit " << r
                 << "); what it wrote is shown.</p>\n";
        }
        body << m.section(dir) << "</section>\n";
    }
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<title>texel reports</title>\n<style>\n"
            "body{font-family:sans-serif;margin:2em;max-width:1400px}"
            "table{border-collapse:collapse;font-size:13px;margin:1em 0}"
            "td,th{border:1px solid #bbb;padding:2px 6px;text-align:left}"
            "tr.front td,tr.pass td{background:#e6f4e6}"
            ".strips{display:flex;flex-wrap:wrap;gap:8px}"
            "figure{margin:0}figcaption{font-size:12px}.failed{color:#b00}\n"
            "</style>\n</head>\n<body>\n<h1>texel reports</h1>\n<ul>\n";
    for (const Module* m : all) {
        html << "<li><a href=\"#" << m->name << "\">" << escape(std::string(m->title))
             << "</a></li>\n";
    }
    html << "</ul>\n"
         << (request.quick ? "<p>--quick: a reduced sweep.</p>\n" : "") << body.str()
         << "</body>\n</html>\n";
    if (auto w = write_file_atomic(dir / "index.html", html.str()); !w) {
        log::error(w.error().message);
        return kExitFailure;
    }
    std::printf("wrote %s (%.0f s)\n", (dir / "index.html").c_str(), clock.elapsed_ms() / 1000.0);
    return code;
}

}  // namespace

std::span<const Module> modules() {
    return kModules;
}

const Module* find_module(std::string_view name) {
    for (const Module& m : kModules) {
        if (m.name == name) {
            return &m;
        }
    }
    return nullptr;
}

}  // namespace texel::report
