#pragma once
// Environment images: the distant radiance around a scene, read from a file (or made
// procedurally) into linear RGB radiance, as an equirectangular image or six cube faces.
//
// Layouts, chosen from the image's aspect ratio:
//   2:1  equirectangular (latitude-longitude), mapped by math::equirect_uv;
//   4:3  horizontal cross:   .  +Y  .   .      3:4  vertical cross:   .  +Y  .
//                           -X  +Z  +X  -Z                            -X  +Z  +X
//                            .  -Y  .   .                             .  -Y  .
//                                                                     .  -Z  .  (rotated 180)
//   six faces: a folder holding px, nx, py, ny, pz, nz (any image extension), or a path
//   with one %s that those names replace.
// Every face is stored as Vulkan samples it (math::cube_coord: layer order +X -X +Y -Y +Z
// -Z, s to the right, t down); crosses are cut into faces exactly like that.
//
// Values: 8- and 16-bit files are sRGB-encoded and decoded to linear; half and float files
// are linear radiance. The GPU keeps the environment in RGBA16F, so every value is made a
// finite half: NaN becomes 0, negative values 0, values above 65504 (and +Inf) 65504; the
// counts are kept and printed as a warning. Alpha is dropped (set to 1).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::image {

enum class EnvironmentLayout : std::uint8_t { Equirect, HorizontalCross, VerticalCross, Faces };
// The six face images' names, in the cube's layer order (+X -X +Y -Y +Z -Z).
inline constexpr const char* kCubeFaceNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};
const char* environment_layout_name(EnvironmentLayout layout);

// The largest finite half float: environment radiance is clamped to it.
inline constexpr float kMaxHalfRadiance = 65504.0f;

struct EnvironmentImage {
    std::string name;  // the file, pattern or builtin:NAME it came from
    EnvironmentLayout layout = EnvironmentLayout::Equirect;
    Image equirect;              // Equirect: RGBA F32, 2:1
    std::array<Image, 6> faces;  // the other layouts: RGBA F32, square, equal sizes
    // Levels 1.. of a cube read with its whole mip chain (a KTX2 cube), each RGBA F32: the
    // renderer uploads them as they are where it makes the cube at the faces' size, as
    // the renderer's own cube written out reads back bit for bit (texel cube).
    std::vector<std::array<Image, 6>> stored_mips;
    std::uint64_t replaced_nan = 0;
    std::uint64_t clamped_negative = 0;
    std::uint64_t clamped_high = 0;  // above 65504, or +Inf

    // The cube face size the source's resolution supports: the face size, or for an
    // equirectangular image width / pi rounded up to a power of two (at least 1): a face's
    // centre then has at least the source's texel density at the equator, so the cube
    // loses no detail (width / 4, the density at a face's corner, blurred the centre).
    std::uint32_t natural_face_size() const;
    std::uint64_t source_texels() const;
    // "equirectangular 2048x1024" / "horizontal cross, 256^2 faces".
    std::string describe() const;
    // The warning about replaced and clamped values, or "" when none were.
    std::string sanitise_report() const;

    // Radiance in direction d (unit, world space), bilinear on the source with no mips:
    // the exact lookup of the ray-traced reference. Equirect: u wraps, v clamps. Faces:
    // bilinear inside the selected face, clamped at its edges.
    glm::dvec3 lookup(glm::dvec3 d) const;
};

// Builds from an equirectangular image or six faces (any channel count 1..4 and pixel
// type; U8/U16 decoded from sRGB) and sanitises the values. `name` is used in messages.
Result<EnvironmentImage> environment_from_equirect(const Image& image, const std::string& name);
Result<EnvironmentImage> environment_from_faces(const std::array<Image, 6>& faces,
                                                EnvironmentLayout layout, const std::string& name);
// Six face images px, nx, py, ny, pz, nz as people author them for three.js's
// CubeTextureLoader (most skyboxes): each read as seen from inside the cube, so that a
// marker in an image's top-left corner is seen top-left. three.js samples such a cube at
// (-x, y, z): world +X shows image nx, world -X image px, and each image is the cube face
// mirrored in s (Vulkan's face orientation is the one seen from outside). KTX2 cube maps
// keep Vulkan's orientation (the KTX2 specification's) and go to environment_from_faces.
Result<EnvironmentImage> environment_from_face_images(const std::array<Image, 6>& images,
                                                      EnvironmentLayout layout,
                                                      const std::string& name);
// Cube faces (Vulkan's order and orientation, EnvironmentImage::faces) as those six
// images, and back: the mapping is its own inverse.
std::array<Image, 6> cube_face_images(const std::array<Image, 6>& faces);
// A cross (4:3 or 3:4) cut into face images (environment_from_face_images): the cross
// reads as seen from inside, +Z in the middle with +X to its right.
Result<EnvironmentImage> environment_from_cross(const Image& image, const std::string& name);

// A file (2:1, 4:3, 3:4), a folder of six faces, a pattern with %s, or builtin:NAME
// (builtin_environment_names). Errors name the file, its size and the layouts accepted.
Result<EnvironmentImage> load_environment(const std::string& spec,
                                          std::uint32_t max_dimension = 16384);

// Procedural environments:
//   sky       a blue sky over a brown checkered ground, a sun-like disc of radiance 40 at
//             (0.5, 0.7, -0.5) (0.08 rad across: far beyond display white);
//   overcast  the same without the sun (all values below 1.1);
//   studio    a neutral grey room (0.12 below to 0.65 overhead) lit by four white
//             softboxes: a key of radiance 8 to the front right (+X +Y +Z), a fill of 2.5 to
//             the left, a strip of 5 overhead and a rim of 4 behind (-Z); the default
//             image-based lighting of glTF scenes (render::IblSettings);
//   faces     each cube face one flat colour with its label (+X ...) in the face's top-left
//             quadrant as seen from inside, reading forwards: orientation checks.
std::vector<std::string> builtin_environment_names();
Result<EnvironmentImage> builtin_environment(const std::string& name, std::uint32_t face_size = 64);
// The flat colour of each face of builtin:faces (linear), and where its label sits.
glm::vec3 faces_environment_color(std::uint32_t face);
// The label's pixels are white; true when (s, t) is on one of them (face-relative [0, 1]).
bool faces_environment_label(std::uint32_t face, glm::dvec2 st);

// The cube's six faces (EnvironmentImage::faces) laid out as a cross of face images, the
// layout environment_from_cross reads (for tests and for writing an environment out).
Image environment_cross(const std::array<Image, 6>& cube_faces, EnvironmentLayout layout);
// The environment resampled to an equirectangular image of width x width/2 (bilinear,
// `samples`^2 stratified samples per texel).
Image environment_to_equirect(const EnvironmentImage& env, std::uint32_t width,
                              std::uint32_t samples = 2);

}  // namespace texel::image
