#include "image/environment_image.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <system_error>

#include "core/file_io.hpp"
#include "image/image_io.hpp"
#include "image/ktx2.hpp"
#include "image/mip.hpp"
#include "image/pyramid.hpp"
#include "math/environment_math.hpp"

namespace texel::image {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLayoutsAccepted =
    "equirectangular 2:1, horizontal cross 4:3, vertical cross 3:4, or six faces (a folder "
    "holding px ny ... nz, or a path with %s)";

std::string size_text(const Image& image) {
    return std::to_string(image.width()) + "x" + std::to_string(image.height());
}

// One sanitised linear value (counts what it changed).
float sanitise(float v, EnvironmentImage& env) {
    if (std::isnan(v)) {
        ++env.replaced_nan;
        return 0.0f;
    }
    if (v < 0.0f) {
        ++env.clamped_negative;
        return 0.0f;
    }
    if (v > kMaxHalfRadiance) {
        ++env.clamped_high;
        return kMaxHalfRadiance;
    }
    return v;
}

// RGBA F32 linear radiance from any image: integer types are sRGB-encoded colour.
Image linear_rgba(const Image& src, EnvironmentImage& env) {
    const bool encoded = src.type() == PixelType::U8 || src.type() == PixelType::U16;
    Image out(src.width(), src.height(), 4, PixelType::F32);
    for (std::uint32_t y = 0; y < src.height(); ++y) {
        for (std::uint32_t x = 0; x < src.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const std::uint32_t from = src.channels() >= 3 ? c : 0;
                float v = src.get(x, y, from);
                if (encoded) {
                    v = srgb_to_linear(v);
                }
                out.set(x, y, c, sanitise(v, env));
            }
            out.set(x, y, 3, 1.0f);
        }
    }
    return out;
}

// The cell (cx, cy) of a cross, `n` texels square, rotated 180 degrees when asked.
Image cut_cell(const Image& src, std::uint32_t cx, std::uint32_t cy, std::uint32_t n, bool rotate) {
    Image out(n, n, src.channels(), src.type());
    const std::size_t px = src.pixel_bytes();
    for (std::uint32_t y = 0; y < n; ++y) {
        for (std::uint32_t x = 0; x < n; ++x) {
            const std::uint32_t sx = cx * n + (rotate ? n - 1 - x : x);
            const std::uint32_t sy = cy * n + (rotate ? n - 1 - y : y);
            std::copy_n(src.data() + (static_cast<std::size_t>(sy) * src.width() + sx) * px, px,
                        out.data() + (static_cast<std::size_t>(y) * n + x) * px);
        }
    }
    return out;
}

// Cells of each face (column, row) in the crosses.
struct CrossCell {
    std::uint32_t x, y;
    bool rotated;
};
constexpr CrossCell kHorizontal[6] = {{2, 1, false}, {0, 1, false}, {1, 0, false},
                                      {1, 2, false}, {1, 1, false}, {3, 1, false}};
constexpr CrossCell kVertical[6] = {{2, 1, false}, {0, 1, false}, {1, 0, false},
                                    {1, 2, false}, {1, 1, false}, {1, 3, true}};

glm::dvec3 bilinear(const Image& img, double u, double v, bool wrap_u) {
    const double fx = u * img.width() - 0.5;
    const double fy = v * img.height() - 0.5;
    const double x0f = std::floor(fx), y0f = std::floor(fy);
    const double ax = fx - x0f, ay = fy - y0f;
    const auto w = static_cast<std::int64_t>(img.width());
    const auto h = static_cast<std::int64_t>(img.height());
    auto column = [&](std::int64_t x) {
        return wrap_u ? ((x % w) + w) % w : std::clamp<std::int64_t>(x, 0, w - 1);
    };
    auto row = [&](std::int64_t y) { return std::clamp<std::int64_t>(y, 0, h - 1); };
    const std::int64_t x0 = static_cast<std::int64_t>(x0f), y0 = static_cast<std::int64_t>(y0f);
    glm::dvec3 out(0.0);
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            const double weight = (i ? ax : 1.0 - ax) * (j ? ay : 1.0 - ay);
            if (weight == 0.0) {
                continue;
            }
            const auto x = static_cast<std::uint32_t>(column(x0 + i));
            const auto y = static_cast<std::uint32_t>(row(y0 + j));
            for (int c = 0; c < 3; ++c) {
                out[c] += weight * img.get(x, y, c);
            }
        }
    }
    return out;
}

// 3x5 glyphs for the face labels, rows top to bottom, bit 2 = left column.
struct Glyph {
    char c;
    std::uint8_t rows[5];
};
constexpr Glyph kGlyphs[] = {
    {'+', {0b000, 0b010, 0b111, 0b010, 0b000}}, {'-', {0b000, 0b000, 0b111, 0b000, 0b000}},
    {'X', {0b101, 0b101, 0b010, 0b101, 0b101}}, {'Y', {0b101, 0b101, 0b010, 0b010, 0b010}},
    {'Z', {0b111, 0b001, 0b010, 0b100, 0b111}},
};
constexpr const char* kFaceLabels[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

bool glyph_pixel(char c, int col, int row) {
    for (const Glyph& g : kGlyphs) {
        if (g.c == c) {
            return (g.rows[row] >> (2 - col)) & 1;
        }
    }
    return false;
}

void sky_radiance(glm::dvec3 d, bool sun_disc, float* rgb) {
    const glm::dvec3 sun = glm::normalize(glm::dvec3(0.5, 0.7, -0.5));
    glm::dvec3 c;
    if (d.y >= 0.0) {
        const double t = std::pow(1.0 - d.y, 3.0);
        c = glm::mix(glm::dvec3(0.12, 0.3, 0.85), glm::dvec3(0.75, 0.85, 1.0), t);
        if (sun_disc && glm::dot(d, sun) > std::cos(0.08)) {
            c = glm::dvec3(40.0, 36.0, 30.0);
        }
    } else {
        // Checkers on the ground plane y = -1, fading into haze at the horizon.
        const glm::dvec2 p = glm::dvec2(d.x, d.z) / -d.y;
        const bool odd =
            (static_cast<long long>(std::floor(p.x)) + static_cast<long long>(std::floor(p.y))) & 1;
        const glm::dvec3 ground = odd ? glm::dvec3(0.35, 0.22, 0.1) : glm::dvec3(0.12, 0.08, 0.05);
        c = glm::mix(glm::dvec3(0.5, 0.5, 0.5), ground, std::min(1.0, -d.y * 6.0));
    }
    for (int i = 0; i < 3; ++i) {
        rgb[i] = static_cast<float>(c[i]);
    }
}

// A rectangular softbox seen in direction `centre` (unit), `half_w` x `half_h` on the
// plane at distance 1, with edges that fall off over `edge`; its coverage 0..1 of d.
double softbox(glm::dvec3 d, glm::dvec3 centre, double half_w, double half_h) {
    const double c = glm::dot(d, centre);
    if (c <= 0.0) {
        return 0.0;
    }
    const glm::dvec3 right = glm::normalize(glm::cross(glm::dvec3(0.0, 1.0, 0.0), centre));
    const glm::dvec3 up = glm::cross(centre, right);
    const glm::dvec3 p = d / c - centre;
    constexpr double edge = 0.04;
    auto inside = [](double x, double half) {
        const double t = std::clamp((half + edge - std::abs(x)) / (2.0 * edge), 0.0, 1.0);
        return t * t * (3.0 - 2.0 * t);
    };
    return inside(glm::dot(p, right), half_w) * inside(glm::dot(p, up), half_h);
}

void studio_radiance(glm::dvec3 d, float* rgb) {
    // A grey room, darker below, brighter towards the ceiling, with a key softbox to the
    // front right, a fill to the left, a strip overhead and a rim light behind.
    double v =
        d.y >= 0.0 ? 0.3 + 0.35 * std::pow(d.y, 0.7) : 0.3 - 0.18 * std::min(1.0, -d.y * 4.0);
    struct Box {
        glm::dvec3 dir;
        double w, h, radiance;
    };
    static const Box kBoxes[] = {
        {{0.6, 0.5, 0.62}, 0.35, 0.28, 8.0},
        {{-0.85, 0.25, 0.45}, 0.3, 0.4, 2.5},
        {{0.0, 1.0, -0.15}, 0.6, 0.12, 5.0},
        {{0.25, 0.35, -0.9}, 0.22, 0.35, 4.0},
    };
    for (const Box& b : kBoxes) {
        const double k = softbox(d, glm::normalize(b.dir), b.w, b.h);
        v = v * (1.0 - k) + b.radiance * k;
    }
    rgb[0] = rgb[1] = rgb[2] = static_cast<float>(v);
}

}  // namespace

const char* environment_layout_name(EnvironmentLayout layout) {
    switch (layout) {
        case EnvironmentLayout::Equirect:
            return "equirectangular";
        case EnvironmentLayout::HorizontalCross:
            return "horizontal cross";
        case EnvironmentLayout::VerticalCross:
            return "vertical cross";
        case EnvironmentLayout::Faces:
            return "six faces";
    }
    return "?";
}

std::uint32_t EnvironmentImage::natural_face_size() const {
    if (layout != EnvironmentLayout::Equirect) {
        return faces[0].width();
    }
    // A face's centre has face_size / 2 texels per radian, the equator of the source
    // width / (2 pi): at face_size >= width / pi the cube is nowhere coarser than the source.
    const double texels = std::ceil(static_cast<double>(equirect.width()) / std::numbers::pi);
    return std::bit_ceil(std::max(1u, static_cast<std::uint32_t>(texels)));
}

std::uint64_t EnvironmentImage::source_texels() const {
    if (layout == EnvironmentLayout::Equirect) {
        return static_cast<std::uint64_t>(equirect.width()) * equirect.height();
    }
    return 6ull * faces[0].width() * faces[0].height();
}

std::string EnvironmentImage::describe() const {
    if (layout == EnvironmentLayout::Equirect) {
        return std::string("equirectangular ") + size_text(equirect);
    }
    return std::string(environment_layout_name(layout)) + ", " + size_text(faces[0]) + " faces";
}

std::string EnvironmentImage::sanitise_report() const {
    if (replaced_nan + clamped_negative + clamped_high == 0) {
        return "";
    }
    std::string s = name + ": ";
    std::string sep;
    if (replaced_nan) {
        s += std::to_string(replaced_nan) + " NaN values replaced by 0";
        sep = ", ";
    }
    if (clamped_negative) {
        s += sep + std::to_string(clamped_negative) + " negative values set to 0";
        sep = ", ";
    }
    if (clamped_high) {
        s += sep + std::to_string(clamped_high) +
             " values above 65504 (the half-float range) or infinite clamped to 65504";
    }
    return s;
}

glm::dvec3 EnvironmentImage::lookup(glm::dvec3 d) const {
    if (layout == EnvironmentLayout::Equirect) {
        const glm::dvec2 uv = math::equirect_uv(d);
        return bilinear(equirect, uv.x, uv.y, true);
    }
    const math::CubeCoord c = math::cube_coord(d);
    return bilinear(faces[c.face], c.st.x, c.st.y, false);
}

Result<EnvironmentImage> environment_from_equirect(const Image& image, const std::string& name) {
    if (image.empty() || image.width() != 2 * image.height()) {
        return make_error(ErrorCode::InvalidArgument, name + ": " + size_text(image) +
                                                          " is not an equirectangular image (2:1)");
    }
    EnvironmentImage env;
    env.name = name;
    env.layout = EnvironmentLayout::Equirect;
    env.equirect = linear_rgba(image, env);
    return env;
}

Result<EnvironmentImage> environment_from_faces(const std::array<Image, 6>& faces,
                                                EnvironmentLayout layout, const std::string& name) {
    for (std::uint32_t f = 0; f < 6; ++f) {
        const Image& img = faces[f];
        const std::string which =
            name + ": face " + kCubeFaceNames[f] + " (" + size_text(img) + ")";
        if (img.empty() || img.width() != img.height()) {
            return make_error(ErrorCode::InvalidArgument, which + " is not square");
        }
        if (img.width() != faces[0].width()) {
            return make_error(ErrorCode::InvalidArgument,
                              which + " differs in size from face px (" + size_text(faces[0]) +
                                  "); all six faces must be the same size");
        }
    }
    EnvironmentImage env;
    env.name = name;
    env.layout = layout;
    for (std::uint32_t f = 0; f < 6; ++f) {
        env.faces[f] = linear_rgba(faces[f], env);
    }
    return env;
}

namespace {
Image mirrored_in_x(const Image& img) {
    Image out(img.width(), img.height(), img.channels(), img.type());
    const std::size_t px = img.pixel_bytes();
    for (std::uint32_t y = 0; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            std::copy_n(img.data() + (static_cast<std::size_t>(y) * img.width() + x) * px, px,
                        out.data() +
                            (static_cast<std::size_t>(y) * img.width() + img.width() - 1 - x) * px);
        }
    }
    return out;
}
}  // namespace

std::array<Image, 6> cube_face_images(const std::array<Image, 6>& faces) {
    // three.js reads a direction d from its image cube at (-d.x, d.y, d.z): the +X face of
    // the world is image nx and the -X face image px, and every image is mirrored in s.
    constexpr std::uint32_t kOther[6] = {1, 0, 2, 3, 4, 5};
    std::array<Image, 6> out;
    for (std::uint32_t f = 0; f < 6; ++f) {
        out[f] = mirrored_in_x(faces[kOther[f]]);
    }
    return out;
}

Result<EnvironmentImage> environment_from_face_images(const std::array<Image, 6>& images,
                                                      EnvironmentLayout layout,
                                                      const std::string& name) {
    for (std::uint32_t f = 0; f < 6; ++f) {
        if (images[f].empty() || images[f].width() != images[f].height() ||
            images[f].width() != images[0].width()) {
            return environment_from_faces(images, layout, name);  // the error, by face name
        }
    }
    return environment_from_faces(cube_face_images(images), layout, name);
}

Result<EnvironmentImage> environment_from_cross(const Image& image, const std::string& name) {
    const std::uint32_t w = image.width(), h = image.height();
    const bool horizontal = w * 3 == h * 4 && w % 4 == 0;
    const bool vertical = w * 4 == h * 3 && w % 3 == 0;
    if (image.empty() || (!horizontal && !vertical)) {
        return make_error(ErrorCode::InvalidArgument,
                          name + ": " + size_text(image) +
                              " is not a cross (4:3 or 3:4, with whole square cells)");
    }
    const std::uint32_t n = horizontal ? w / 4 : w / 3;
    const CrossCell* cells = horizontal ? kHorizontal : kVertical;
    std::array<Image, 6> faces;
    for (std::uint32_t f = 0; f < 6; ++f) {
        faces[f] = cut_cell(image, cells[f].x, cells[f].y, n, cells[f].rotated);
    }
    return environment_from_face_images(
        faces, horizontal ? EnvironmentLayout::HorizontalCross : EnvironmentLayout::VerticalCross,
        name);
}

Image environment_cross(const std::array<Image, 6>& cube_faces, EnvironmentLayout layout) {
    const std::array<Image, 6> faces = cube_face_images(cube_faces);
    const bool horizontal = layout == EnvironmentLayout::HorizontalCross;
    const CrossCell* cells = horizontal ? kHorizontal : kVertical;
    const std::uint32_t n = faces[0].width();
    Image out(horizontal ? 4 * n : 3 * n, horizontal ? 3 * n : 4 * n, faces[0].channels(),
              faces[0].type());
    const std::size_t px = out.pixel_bytes();
    for (std::uint32_t f = 0; f < 6; ++f) {
        for (std::uint32_t y = 0; y < n; ++y) {
            for (std::uint32_t x = 0; x < n; ++x) {
                const std::uint32_t sx = cells[f].rotated ? n - 1 - x : x;
                const std::uint32_t sy = cells[f].rotated ? n - 1 - y : y;
                std::copy_n(
                    faces[f].data() + (static_cast<std::size_t>(sy) * n + sx) * px, px,
                    out.data() + ((static_cast<std::size_t>(cells[f].y) * n + y) * out.width() +
                                  cells[f].x * n + x) *
                                     px);
            }
        }
    }
    return out;
}

Image environment_to_equirect(const EnvironmentImage& env, std::uint32_t width,
                              std::uint32_t samples) {
    const std::uint32_t height = std::max(1u, width / 2);
    Image out(width, height, 4, PixelType::F32);
    for (std::uint32_t y = 0; y < height; ++y) {
        for (std::uint32_t x = 0; x < width; ++x) {
            glm::dvec3 sum(0.0);
            for (std::uint32_t j = 0; j < samples; ++j) {
                for (std::uint32_t i = 0; i < samples; ++i) {
                    const glm::dvec2 uv((x + (i + 0.5) / samples) / width,
                                        (y + (j + 0.5) / samples) / height);
                    sum += env.lookup(math::equirect_direction(uv));
                }
            }
            sum /= static_cast<double>(samples * samples);
            for (int c = 0; c < 3; ++c) {
                out.set(x, y, c, static_cast<float>(sum[c]));
            }
            out.set(x, y, 3, 1.0f);
        }
    }
    return out;
}

std::vector<std::string> builtin_environment_names() {
    return {"sky", "overcast", "faces", "studio"};
}

glm::vec3 faces_environment_color(std::uint32_t face) {
    constexpr glm::vec3 kColors[6] = {{0.8f, 0.1f, 0.1f}, {0.1f, 0.6f, 0.6f}, {0.1f, 0.7f, 0.1f},
                                      {0.6f, 0.1f, 0.6f}, {0.1f, 0.2f, 0.9f}, {0.7f, 0.6f, 0.05f}};
    return kColors[face % 6];
}

bool faces_environment_label(std::uint32_t face, glm::dvec2 st) {
    // Two glyphs of 3x5 cells with a one-cell gap, in the top-left of the face as seen from
    // inside the cube: s [0.55, 0.9] (a cube face's s runs right to left seen from inside),
    // t [0.1, 0.35], each glyph mirrored in s so that it reads forwards.
    const double cs = 0.35 / 7.0, ct = 0.25 / 5.0;
    const double gx = (0.9 - st.x) / cs, gy = (st.y - 0.1) / ct;
    if (gx < 0.0 || gy < 0.0 || gx >= 7.0 || gy >= 5.0) {
        return false;
    }
    const int col = static_cast<int>(gx), row = static_cast<int>(gy);
    if (col == 3) {
        return false;
    }
    const char c = kFaceLabels[face % 6][col < 3 ? 0 : 1];
    return glyph_pixel(c, col < 3 ? col : col - 4, row);
}

Result<EnvironmentImage> builtin_environment(const std::string& name, std::uint32_t face_size) {
    std::array<Image, 6> faces;
    const std::uint32_t n = std::max(1u, face_size);
    for (std::uint32_t f = 0; f < 6; ++f) {
        faces[f] = Image(n, n, 4, PixelType::F32);
        for (std::uint32_t y = 0; y < n; ++y) {
            for (std::uint32_t x = 0; x < n; ++x) {
                const glm::dvec2 st((x + 0.5) / n, (y + 0.5) / n);
                float rgb[3];
                if (name == "sky" || name == "overcast") {
                    sky_radiance(glm::normalize(math::cube_direction(f, st)), name == "sky", rgb);
                } else if (name == "studio") {
                    studio_radiance(glm::normalize(math::cube_direction(f, st)), rgb);
                } else if (name == "faces") {
                    const glm::vec3 c = faces_environment_label(f, st) ? glm::vec3(1.0f)
                                                                       : faces_environment_color(f);
                    rgb[0] = c.r, rgb[1] = c.g, rgb[2] = c.b;
                } else {
                    std::string names;
                    for (const std::string& s : builtin_environment_names()) {
                        names += (names.empty() ? "" : ", ") + s;
                    }
                    return make_error(ErrorCode::InvalidArgument,
                                      "builtin:" + name + ": no such environment (" + names + ")");
                }
                for (std::uint32_t c = 0; c < 3; ++c) {
                    faces[f].set(x, y, c, rgb[c]);
                }
                faces[f].set(x, y, 3, 1.0f);
            }
        }
    }
    return environment_from_faces(faces, EnvironmentLayout::Faces, "builtin:" + name);
}

namespace {

// A KTX2 cube's six faces of level 0 (+x, -x, +y, -y, +z, -z, layer 0), and with a whole
// mip chain its other levels, each sanitised as the faces are.
Result<EnvironmentImage> environment_from_ktx2_cube(const Ktx2Texture& ktx,
                                                    const std::string& spec) {
    std::vector<std::array<Image, 6>> levels(ktx.info.levels);
    for (std::uint32_t level = 0; level < ktx.info.levels; ++level) {
        for (std::uint32_t f = 0; f < 6; ++f) {
            auto face = ktx2_image(ktx, level, 0, f, spec);
            TEXEL_TRY(face);
            levels[level][f] = std::move(*face);
        }
    }
    auto env = environment_from_faces(levels[0], EnvironmentLayout::Faces, spec);
    TEXEL_TRY(env);
    if (ktx.info.levels > 1 && ktx.info.levels == mip_level_count(ktx.info.width, ktx.info.width)) {
        for (std::uint32_t level = 1; level < ktx.info.levels; ++level) {
            auto sanitised = environment_from_faces(levels[level], EnvironmentLayout::Faces, spec);
            TEXEL_TRY(sanitised);
            env->replaced_nan += sanitised->replaced_nan;
            env->clamped_negative += sanitised->clamped_negative;
            env->clamped_high += sanitised->clamped_high;
            env->stored_mips.push_back(std::move(sanitised->faces));
        }
    }
    return env;
}

}  // namespace

Result<EnvironmentImage> load_environment(const std::string& spec, std::uint32_t max_dimension) {
    if (spec.rfind("builtin:", 0) == 0) {
        return builtin_environment(spec.substr(8));
    }
    std::error_code ec;
    const bool folder = fs::is_directory(spec, ec);
    const std::size_t pattern = spec.find("%s");
    if (folder || pattern != std::string::npos) {
        std::array<Image, 6> faces;
        for (std::uint32_t f = 0; f < 6; ++f) {
            fs::path file;
            if (folder) {
                for (const char* ext : {".hdr", ".exr", ".png", ".jpg", ".jpeg", ".tga", ".tif"}) {
                    const fs::path candidate =
                        fs::path(spec) / (std::string(kCubeFaceNames[f]) + ext);
                    if (fs::exists(candidate, ec)) {
                        file = candidate;
                        break;
                    }
                }
                if (file.empty()) {
                    return make_error(ErrorCode::NotFound,
                                      spec + ": face " + kCubeFaceNames[f] + " is missing (no " +
                                          kCubeFaceNames[f] +
                                          ".hdr, .exr, .png or .jpg in the folder)");
                }
            } else {
                std::string path = spec;
                path.replace(pattern, 2, kCubeFaceNames[f]);
                file = path;
            }
            auto img = load_image(file, max_dimension);
            if (!img.ok()) {
                return make_error(img.error().code, spec + ": face " + kCubeFaceNames[f] + ": " +
                                                        img.error().message);
            }
            faces[f] = std::move(*img);
        }
        return environment_from_face_images(faces, EnvironmentLayout::Faces, spec);
    }
    // Only a regular file is opened to look at its head (a FIFO would block the open).
    auto format = sniff_file(spec);
    TEXEL_TRY(format);
    Result<Image> img = make_error(ErrorCode::NotFound, spec);
    if (*format == FileFormat::Ktx2) {
        // A KTX2 file is read once: a cube map's six faces (+x, -x, +y, -y, +z, -z) of
        // level 0, layer 0, or a 2D image's base level for the layouts below.
        auto bytes = read_input_file(spec);
        TEXEL_TRY(bytes);
        auto ktx = read_ktx2(*bytes, spec, max_dimension);
        TEXEL_TRY(ktx);
        if (ktx->info.faces == 6) {
            return environment_from_ktx2_cube(*ktx, spec);
        }
        img = ktx2_image(*ktx, 0, 0, 0, spec);
    } else {
        img = load_image(spec, max_dimension);
    }
    TEXEL_TRY(img);
    const std::uint32_t w = img->width(), h = img->height();
    if (w == 2 * h) {
        return environment_from_equirect(*img, spec);
    }
    if ((w * 3 == h * 4 && w % 4 == 0) || (w * 4 == h * 3 && w % 3 == 0)) {
        return environment_from_cross(*img, spec);
    }
    return make_error(ErrorCode::InvalidArgument,
                      spec + ": " + size_text(*img) +
                          " is not an environment layout; accepted: " + kLayoutsAccepted);
}

}  // namespace texel::image
