#pragma once
// The API-neutral scene: what a renderer draws, with no Vulkan types. Built-in scenes
// make one of these, and so does the glTF loader (scene/gltf_loader.hpp).

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/names.hpp"
#include "image/environment_image.hpp"
#include "image/image.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"

namespace texel::scene {

// Interleaved vertex: position and normal in object space, texture coordinate (s, t) with
// (0, 0) at the image's top-left texel corner (the glTF convention).
struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
};
static_assert(sizeof(Vertex) == 32);

struct Mesh {
    std::string name;
    std::vector<Vertex> vertices;
    std::vector<std::uint32_t> indices;  // triangle list, counter-clockwise front faces
    std::vector<glm::vec4> tangents;     // optional, one per vertex: xyz tangent, w handedness
    std::vector<glm::vec2> uv1;          // optional second texture coordinate set (glTF TEXCOORD_1)
    std::vector<glm::vec4> colors;       // optional vertex colour, linear RGBA (glTF COLOR_0)
};

enum class Filter : std::uint8_t { Nearest, Linear };
// Between mip levels: None samples level 0 only (GL's NEAREST / LINEAR minification);
// Nearest and Linear give GL's *_MIPMAP_NEAREST and *_MIPMAP_LINEAR.
enum class MipFilter : std::uint8_t { None, Nearest, Linear };
enum class Wrap : std::uint8_t {
    Repeat,
    MirroredRepeat,
    ClampToEdge,
    ClampToBorder,
    MirrorClampToEdge
};
enum class Border : std::uint8_t { TransparentBlack, OpaqueBlack, OpaqueWhite, Custom };
// Filtering done in the shader on top of the sampler (lavapipe has no VK_EXT_filter_cubic):
// bicubic from bilinear taps on the level textureQueryLod picks.
// Footprint: anisotropic minification in the shader (shaders/include/footprint.glsl): up
// to Sampler::footprint_taps trilinear taps along the major axis of the pixel's footprint
// ellipse, at the level of detail of its minor axis.
enum class ShaderFilter : std::uint8_t { None, BicubicBSpline, BicubicCatmullRom, Footprint };
// Rip-map minification in the shader (image/ripmap.hpp): every rectangular level, or only
// those within a 2:1 or 4:1 reduction ratio of each other. Replaces the mip chain.
enum class RipMap : std::uint8_t { None, Full, Ratio2, Ratio4 };
// image::build_ripmap's ratio limit for a mode: 0 (every level), 1 for 2:1, 2 for 4:1.
std::uint32_t ripmap_ratio_limit(RipMap mode);

struct Sampler {
    Filter mag = Filter::Linear;
    Filter min = Filter::Linear;
    MipFilter mip = MipFilter::Linear;
    Wrap wrap_s = Wrap::Repeat;
    Wrap wrap_t = Wrap::Repeat;
    Border border = Border::TransparentBlack;
    glm::vec4 border_color{0.0f};  // Border::Custom only, linear RGBA
    float max_anisotropy = 1.0f;   // 1 = off; clamped to the device limit
    // The file named no filter (glTF: minFilter and magFilter undefined): trilinear, with
    // the renderer's default anisotropy (RenderSettings::default_anisotropy) instead of
    // max_anisotropy.
    bool default_filter = false;
    float lod_bias = 0.0f;
    float min_lod = 0.0f;
    float max_lod = 1000.0f;  // VK_LOD_CLAMP_NONE
    ShaderFilter shader_filter = ShaderFilter::None;
    std::uint32_t footprint_taps = 4;  // ShaderFilter::Footprint: most taps per pixel (1..16)
    RipMap ripmap = RipMap::None;
};

struct Texture {
    std::string name;
    image::Image pixels;  // 4 channels of image::texel_pixel_type(format)
    image::TexelFormat format = image::TexelFormat::Rgba8Srgb;
    bool mipmapped = true;
    // Levels 1.. of `pixels`, made on the CPU when the texture was loaded (or read from the
    // texture cache); empty: the renderer makes the chain.
    std::vector<image::Image> mips;
    // The level of the texture's full chain that `pixels` holds: the finer ones were never
    // loaded (GltfOptions::pick_level), and the full size is full_width x full_height.
    std::uint32_t level = 0;
    std::uint32_t full_width = 0, full_height = 0;  // 0: the size of `pixels`
    // The upload starts at this level of the full chain (>= level): no pixel of the views the
    // scene is prepared for samples the finer ones (render::sampled_levels). `levels_note`
    // says why.
    std::uint32_t first_level = 0;
    std::string levels_note;
    std::string origin;  // where the pixels came from, for --stats ("decoded", "texture cache")
    // Block-compressed levels (BC1-BC5) as a KTX2 file stored them, level 0 first: the GPU
    // samples them as they are where it can and the sampler reads no level they lack;
    // `pixels` and `mips` hold their CPU decode for everything else. `block_format` is their
    // format, `block_format_name` its name ("BC1_RGBA_SRGB_BLOCK").
    std::vector<std::vector<unsigned char>> blocks;
    image::BlockFormat block_format = image::BlockFormat::None;
    std::string block_format_name;
    // A Basis Universal texture (8-bit RGBA decoded from UASTC or ETC1S): where the device
    // samples BC7, the upload encodes `pixels` and its chain as BC7 blocks (a quarter of
    // RGBA8's memory; image/bc7.hpp) instead of uploading RGBA8.
    bool transcode_bc7 = false;
    // UASTC levels' block structure (level 0 first), which the BC7 encoder tries first.
    std::vector<std::vector<image::Bc7Hint>> bc7_hints;
    // Without CPU mips: the chain is blitted on the device even where the CPU pyramid is the
    // faster path (vk::MipSource::Auto picks it on CPU devices).
    bool device_mips = false;
    Sampler sampler;
    // Textures with the same non-empty key hold the same pixels and format and share one
    // GPU image (glTF: one image used under several samplers).
    std::string shared_key;
};

// Makes `t` the given image and nothing else: its size, format and colour space, the CPU
// chain `mips` (levels 1.., empty: the renderer makes it), and none of what the loader
// kept of the old source (coarser-level start, KTX2 blocks, Basis transcoding, cache
// origin). The sampler and whether it is mipmapped stay the texture's.
void replace_texture_image(Texture& t, const std::string& name, image::Image pixels,
                           image::TexelFormat format, std::vector<image::Image> mips);

// The texture slots of a material, for per-slot coordinate choice and transform. What
// differs between slots is one row of kSlots (below Material).
enum TextureSlot : int {
    kSlotBaseColor,
    kSlotMetallicRoughness,
    kSlotNormal,
    kSlotOcclusion,
    kSlotEmissive,
    // Material modules' textures (KHR_materials_*; render/material_modules.hpp).
    kSlotClearcoat,
    kSlotClearcoatRoughness,
    kSlotClearcoatNormal,
    kSlotSpecular,
    kSlotSpecularColor,
    kSlotAnisotropy,
    kSlotIridescence,
    kSlotIridescenceThickness,
    kSlotCount
};

// Which coordinate set a texture reads and the affine map applied to it
// (KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv).
struct TexCoordMap {
    int set = 0;  // 0 = TEXCOORD_0 (Vertex::uv), 1 = TEXCOORD_1 (Mesh::uv1)
    glm::vec2 offset{0.0f};
    float rotation = 0.0f;  // radians; rotates the coordinates counter-clockwise
    glm::vec2 scale{1.0f};
    bool has_transform() const {
        return offset != glm::vec2(0.0f) || rotation != 0.0f || scale != glm::vec2(1.0f);
    }
    // Rows of the 2x3 matrix: s' = dot(row0, (s, t, 1)), t' = dot(row1, (s, t, 1)).
    std::array<glm::vec3, 2> rows() const;
};

// glTF alpha modes: Opaque ignores alpha; Mask discards below the cutoff; Blend is drawn
// after the opaque objects, back to front, with "over" blending and no depth writes.
enum class AlphaMode : std::uint8_t { Opaque, Mask, Blend };

// How a material is lit.
//   BlinnPhong: ambient + Lambert diffuse + Blinn-Phong specular (built-in scenes).
//   MetallicRoughness: glTF PBR-lite: GGX distribution, Smith height-correlated
//   visibility, Schlick Fresnel, Lambert diffuse (shaders/include/pbr.glsl).
enum class Shading : std::uint8_t { BlinnPhong, MetallicRoughness };

// How a material's height texture (Material::height_texture: R, 0..1 times height_scale
// world units above the surface) shapes it (shaders/include/surface.glsl):
//   Flat: not read. Bump: the shading normal from the height's derivatives (the lecture's
//   perturbed normal, in its surface-gradient form: no stored tangents, mirrored UVs fine).
//   ParallaxOffset: coordinates shifted by h V.xy / V.z; ParallaxLimited: by h V.xy
//   (offset limiting); Steep: a linear search along the view ray; Occlusion: the same,
//   interpolated between the last two steps; Relief: the same, then binary refinement.
//   The parallax modes also bump-shade at the coordinates they find.
enum class Surface : std::uint8_t {
    Flat,
    Bump,
    ParallaxOffset,
    ParallaxLimited,
    Steep,
    Occlusion,
    Relief,
    // True geometry: the mesh tessellated (per-edge factors from projected length) and
    // moved along its interpolated normal by height_scale * (h - 1), faded to 0 on UV
    // seams and hard edges so charts stay joined (scene/displacement.hpp); bump-shaded.
    Displacement
};
// Its names (--surface, job lists, reports, --stats labels).
inline constexpr Named<Surface> kSurfaceNames[] = {
    {"flat", Surface::Flat},
    {"bump", Surface::Bump},
    {"parallax-offset", Surface::ParallaxOffset},
    {"parallax-limited", Surface::ParallaxLimited},
    {"steep", Surface::Steep},
    {"occlusion", Surface::Occlusion},
    {"relief", Surface::Relief},
    {"displacement", Surface::Displacement},
};
const char* surface_name(Surface s);

// The surface displacement tessellates before the height moves it (--tess-surface):
// Flat, the mesh's own triangles; Phong, Phong tessellation (Boubekeur and Alexa 2008: the
// point projected onto each corner's tangent plane, interpolated, and blended with the
// flat point by kPhongShape); Pn, curved point-normal triangles (Vlachos et al. 2001: a
// cubic Bezier triangle from the corners and their normals). Both curve an edge from its
// two end points and their normals alone, so triangles sharing an edge curve it alike; on
// hard edges (vertices at one position with different normals) the curving fades to flat,
// as displacement does on seams (scene/displacement.hpp).
enum class TessSurface : std::uint8_t { Flat, Phong, Pn };
inline constexpr Named<TessSurface> kTessSurfaceNames[] = {
    {"flat", TessSurface::Flat},
    {"phong", TessSurface::Phong},
    {"pn", TessSurface::Pn},
};
const char* tess_surface_name(TessSurface s);
// Phong tessellation's shape factor: 3/4, the paper's choice.
inline constexpr float kPhongShape = 0.75f;

struct Material {
    std::string name;
    Shading shading = Shading::BlinnPhong;
    glm::vec4 base_color{1.0f};
    int base_color_texture = -1;          // index into Scene::textures, -1 = none
    float specular = 0.15f;               // Blinn-Phong: specular reflectance
    float shininess = 32.0f;              // Blinn-Phong: exponent
    float metallic = 1.0f;                // MetallicRoughness (glTF defaults)
    float roughness = 1.0f;               // perceptual roughness, clamped away from 0 when shading
    int metallic_roughness_texture = -1;  // data texture: G = roughness, B = metallic
    int normal_texture = -1;    // tangent-space normal map (glTF: +Y green); needs Mesh::tangents
    float normal_scale = 1.0f;  // scales the map's x and y
    // Toksvig: a normal map's mips average its normals without renormalising them, so a
    // level's length |n| < 1 tells how much they spread inside the footprint; with this on,
    // the specular lobe widens by that much (Blinn-Phong: exponent s |n| / (|n| + s (1 - |n|));
    // GGX: alpha^2 + 2 (1 - |n|) / |n|) instead of the highlight aliasing and brightening
    // at a distance.
    bool normal_toksvig = false;
    int occlusion_texture = -1;  // data texture: R = ambient occlusion
    float occlusion_strength = 1.0f;
    glm::vec3 emissive{0.0f};   // linear, already multiplied by KHR_materials_emissive_strength
    int emissive_texture = -1;  // colour texture, multiplied by `emissive`
    AlphaMode alpha_mode = AlphaMode::Opaque;
    float alpha_cutoff = 0.5f;
    bool unlit = false;  // KHR_materials_unlit: base colour only, no lighting
    // Surface detail (Surface): the height texture (-1 none), read with the base colour's
    // coordinates; its scale in world units; the parallax search's step counts (from
    // min_steps seen head-on to max_steps at grazing angles) and relief's binary steps.
    int height_texture = -1;
    float height_scale = 0.05f;
    Surface surface = Surface::Flat;
    std::uint32_t parallax_min_steps = 8;
    std::uint32_t parallax_max_steps = 32;
    std::uint32_t parallax_refine = 5;
    // The parallax modes' height field shadows itself from every light (16 steps towards
    // the light from the point the view ray found).
    bool parallax_shadows = false;
    // Per-pixel displacement (the parallax modes): the fragment's depth is that of the point
    // the view ray found below the surface (gl_FragDepth), so the height field meets other
    // geometry where true geometry would; with a clamped height texture, rays that leave its
    // [0, 1] square are discarded, so the outline follows the field at the edges.
    bool parallax_depth = false;
    // Displacement: pixels per tessellated edge segment, the most segments per edge, and
    // fractional odd spacing instead of equal spacing. Defaults from `texel report
    // surface`'s error against time: 4 pixels is the knee (beyond it each ms buys a
    // quarter of the error it bought before); the level cap only bounds close-ups, the
    // pixel spacing bounds the vertex count.
    float tess_pixels = 4.0f;
    std::uint32_t tess_max_level = 64;
    bool tess_fractional = false;
    TessSurface tess_surface = TessSurface::Flat;
    // Environment mapping: the shaded colour mixed with the environment seen in the
    // mirror direction, mix(shaded, reflection, chrome); 1 is a perfect mirror.
    float chrome = 0.0f;
    bool double_sided = false;  // no back-face culling (lit from both sides)
    // KHR_materials_ior: the dielectric's index of refraction, F0 = ((ior - 1) / (ior + 1))^2
    // (1.5 gives glTF's 0.04); 0 stands for infinity (F0 = 1).
    float ior = 1.5f;
    // KHR_materials_specular: the dielectric's specular strength (F90, and F0 scaled by it;
    // texture alpha) and F0's colour (texture rgb, sRGB).
    float specular_factor = 1.0f;
    glm::vec3 specular_color{1.0f};
    int specular_texture = -1;        // data texture: A = strength
    int specular_color_texture = -1;  // colour texture
    // KHR_materials_clearcoat: a clear dielectric coat over the material (its F0 from the
    // IOR), with its own roughness and normal: factor (texture R), roughness (texture G),
    // tangent-space normal map and its scale. 0 = no coat.
    float clearcoat = 0.0f;
    float clearcoat_roughness = 0.0f;
    float clearcoat_normal_scale = 1.0f;
    int clearcoat_texture = -1;            // data texture: R = factor
    int clearcoat_roughness_texture = -1;  // data texture: G = roughness
    int clearcoat_normal_texture = -1;     // tangent-space normal map; needs Mesh::tangents
    // KHR_materials_anisotropy: the specular lobe stretched along a direction of the tangent
    // frame (needs Mesh::tangents): strength 0..1 (texture B), the direction's rotation from
    // the tangent (radians, counter-clockwise), and the direction texture (RG: the
    // direction in tangent space, 2 x - 1). 0 = isotropic.
    float anisotropy = 0.0f;
    float anisotropy_rotation = 0.0f;
    int anisotropy_texture = -1;  // data texture
    // KHR_materials_iridescence: a thin film over the surface (its Fresnel replaces the
    // surface's by `iridescence`, texture R): the film's IOR and its thickness in nanometres
    // (the thickness texture's G from minimum to maximum; without it, the maximum).
    float iridescence = 0.0f;
    float iridescence_ior = 1.3f;
    float iridescence_thickness_min = 100.0f;
    float iridescence_thickness_max = 400.0f;
    int iridescence_texture = -1;                     // data texture: R = factor
    int iridescence_thickness_texture = -1;           // data texture: G = thickness, min..max
    std::array<TexCoordMap, kSlotCount> texcoords{};  // per TextureSlot

    int texture(TextureSlot slot) const;  // the slot's texture index, -1 = none
};

// The slot table: one row per TextureSlot, in slot order, and the only place a slot's
// names and numbers are written. Material::texture, the glTF loader, the renderer's
// feature flags, defines and material-set bindings, and the shaders' declarations
// (material_slots.glsl, generated at build time by texel-slot-glsl) all read it. A new
// slot is a row here, its Material member, where the glTF loader finds it, and the shader
// code that reads it.
struct TextureSlotInfo {
    TextureSlot slot;
    int Material::*texture;     // the material's texture index for the slot
    image::TextureUsage usage;  // Color: sRGB format (reads linear); Data: UNORM, as stored
    const char* gltf;           // where glTF has it, for messages ("normalTexture")
    // Shader names: NAME_FILTER and HAVE_VIEW_NAME (the slot's filter, its debug view),
    // HAVE_TEXTURE_DEFINE (the slot is sampled), the sampler and its binding in set 1.
    const char* name;
    const char* texture_define;
    const char* sampler;
    std::uint32_t binding;
};
inline constexpr TextureSlotInfo kSlots[] = {
    {kSlotBaseColor, &Material::base_color_texture, image::TextureUsage::Color,
     "pbrMetallicRoughness.baseColorTexture", "BASE_COLOR", "BASE_COLOR_TEXTURE",
     "base_color_texture", 1},
    {kSlotMetallicRoughness, &Material::metallic_roughness_texture, image::TextureUsage::Data,
     "pbrMetallicRoughness.metallicRoughnessTexture", "METALLIC_ROUGHNESS",
     "METALLIC_ROUGHNESS_TEXTURE", "metallic_roughness_texture", 3},
    {kSlotNormal, &Material::normal_texture, image::TextureUsage::Data, "normalTexture", "NORMAL",
     "NORMAL_MAP", "normal_texture", 4},
    {kSlotOcclusion, &Material::occlusion_texture, image::TextureUsage::Data, "occlusionTexture",
     "OCCLUSION", "OCCLUSION_TEXTURE", "occlusion_texture", 5},
    {kSlotEmissive, &Material::emissive_texture, image::TextureUsage::Color, "emissiveTexture",
     "EMISSIVE", "EMISSIVE_TEXTURE", "emissive_texture", 6},
    {kSlotClearcoat, &Material::clearcoat_texture, image::TextureUsage::Data,
     "extensions.KHR_materials_clearcoat.clearcoatTexture", "CLEARCOAT", "CLEARCOAT_TEXTURE",
     "clearcoat_texture", 8},
    {kSlotClearcoatRoughness, &Material::clearcoat_roughness_texture, image::TextureUsage::Data,
     "extensions.KHR_materials_clearcoat.clearcoatRoughnessTexture", "CLEARCOAT_ROUGHNESS",
     "CLEARCOAT_ROUGHNESS_TEXTURE", "clearcoat_roughness_texture", 9},
    {kSlotClearcoatNormal, &Material::clearcoat_normal_texture, image::TextureUsage::Data,
     "extensions.KHR_materials_clearcoat.clearcoatNormalTexture", "CLEARCOAT_NORMAL",
     "CLEARCOAT_NORMAL_TEXTURE", "clearcoat_normal_texture", 10},
    {kSlotSpecular, &Material::specular_texture, image::TextureUsage::Data,
     "extensions.KHR_materials_specular.specularTexture", "SPECULAR", "SPECULAR_TEXTURE",
     "specular_texture", 11},
    {kSlotSpecularColor, &Material::specular_color_texture, image::TextureUsage::Color,
     "extensions.KHR_materials_specular.specularColorTexture", "SPECULAR_COLOR",
     "SPECULAR_COLOR_TEXTURE", "specular_color_texture", 12},
    {kSlotAnisotropy, &Material::anisotropy_texture, image::TextureUsage::Data,
     "extensions.KHR_materials_anisotropy.anisotropyTexture", "ANISOTROPY", "ANISOTROPY_TEXTURE",
     "anisotropy_texture", 13},
    {kSlotIridescence, &Material::iridescence_texture, image::TextureUsage::Data,
     "extensions.KHR_materials_iridescence.iridescenceTexture", "IRIDESCENCE",
     "IRIDESCENCE_TEXTURE", "iridescence_texture", 14},
    {kSlotIridescenceThickness, &Material::iridescence_thickness_texture, image::TextureUsage::Data,
     "extensions.KHR_materials_iridescence.iridescenceThicknessTexture", "IRIDESCENCE_THICKNESS",
     "IRIDESCENCE_THICKNESS_TEXTURE", "iridescence_thickness_texture", 15},
};
static_assert(std::size(kSlots) == kSlotCount, "kSlots has one row per TextureSlot");
constexpr bool slots_in_order() {
    for (int i = 0; i < kSlotCount; ++i) {
        if (kSlots[i].slot != i) {
            return false;
        }
    }
    return true;
}
static_assert(slots_in_order(), "kSlots rows are in TextureSlot order");

struct Instance {
    int mesh = 0;
    int material = 0;
    glm::mat4 transform{1.0f};
};

// Punctual lights (KHR_lights_punctual). Radiance arriving at a point is colour *
// intensity, divided by the squared distance for point and spot lights, times the range
// window (1 - (d / range)^4, clamped, when range > 0) and the spot cone's smooth falloff
// between the inner and outer angles.
enum class LightType : std::uint8_t { Directional, Point, Spot };

struct Light {
    LightType type = LightType::Directional;
    glm::vec3 direction{0.4f, 0.8f, 0.45f};  // directional and spot: towards the light, world space
    glm::vec3 position{0.0f};                // point and spot, world space
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
    float range = 0.0f;            // 0 = unlimited
    float inner_cone = 0.0f;       // spot, radians from the axis
    float outer_cone = 0.785398f;  // spot, radians (glTF default pi/4)
};
inline constexpr std::size_t kMaxLights = 64;  // drawn per frame; more are dropped with a warning

// Projection textures: lights whose colour comes from an image (the lecture's projective
// texturing). Both multiply the light's radiance and follow the lighting model like any
// point light (inverse-square falloff, N.L, the material's BRDF).
//   Spot (a slide projector): at `position`, aimed at `target`, a perspective frustum of
//     vertical field of view fov_deg and the image's aspect; the shading point's colour is
//     the image at its projective coordinates (the divide per fragment), filtered and
//     mipmapped like a material texture, outside [0, 1]^2 as `wrap` says (border: black).
//     Nothing is lit behind the projector's plane: the back projection (clip w <= 0, which
//     the divide would turn into a mirrored copy) is cut to zero.
//   Omni (a point light through a patterned shade): at `position`, colour from `cube` in
//     the direction from the light to the shading point, looked up as an environment is
//     (the face a direction selects, Vulkan's cube convention).
// Radiance at distance d is colour * intensity / d^2; intensity 0 (the default) means
// |target - position|^2 for spot (a surface facing the projector at the target receives
// the image's colour as irradiance) and 1 for omni.
enum class ProjectorKind : std::uint8_t { Spot, Omni };
struct Projector {
    ProjectorKind kind = ProjectorKind::Spot;
    std::string file;  // where the image came from (messages, --stats)
    // Spot: the image (4 channels of image::texel_pixel_type(format)), its mip chain made
    // when uploaded.
    image::Image image;
    image::TexelFormat format = image::TexelFormat::Rgba8Srgb;
    std::shared_ptr<const image::EnvironmentImage> cube;  // omni
    glm::vec3 position{0.0f};
    glm::vec3 target{0.0f, 0.0f, -1.0f};  // spot
    float fov_deg = 45.0f;                // spot, vertical
    float intensity = 0.0f;               // 0: the default above
    Wrap wrap = Wrap::ClampToBorder;      // spot
    float resolved_intensity() const;
    // Spot: how the slide is sampled (the renderer's and the traced reference's alike):
    // trilinear with the renderer's default anisotropy, as a texture that names no filter,
    // the wrap mode above, and an opaque black border.
    Sampler slide_sampler() const;
    // Spot: world -> Vulkan clip space of the projector (x right, y down, depth 0..1).
    glm::mat4 view_projection() const;
    float aspect() const;  // spot: the image's width / height
};

enum class Projection : std::uint8_t { Perspective, Orthographic };

struct Camera {
    std::string name;
    math::CameraPose pose;
    Projection projection = Projection::Perspective;
    float fov_y_deg = 45.0f;  // perspective
    float ortho_ymag =
        1.0f;  // orthographic: half the view height (the width follows the image aspect)
    float near_plane = 0.05f;
    float far_plane = 100.0f;
    bool placed = true;  // glTF: false for a camera no node of the scene uses

    // Vulkan clip-space projection for an image of width / height `aspect`
    // (orthographic: ymag tall, ymag * aspect wide).
    glm::mat4 projection_matrix(float aspect) const;
    glm::mat4 view_projection(float aspect) const {
        return projection_matrix(aspect) * math::view_matrix(pose);
    }
};

struct Bounds {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    glm::vec3 center() const { return (min + max) * 0.5f; }
    // Half the diagonal, computed at unit scale (squaring a 1e19-unit extent overflows).
    float radius() const {
        const glm::vec3 d = max - min;
        const float m = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
        return m > 0.0f && std::isfinite(m) ? m * glm::length(d / m) * 0.5f : 0.0f;
    }
};

// The distant light around a scene (environment mapping): an environment image turned
// about +Y and scaled. The GPU keeps it as a cube of face_size^2 RGBA16F texels with mips.
struct Environment {
    std::shared_ptr<const image::EnvironmentImage> image;  // null: none
    // Turns the environment by this angle about +Y (counter-clockwise seen from above):
    // world direction d sees the image's direction R_y(-rotation) d.
    float rotation_deg = 0.0f;
    float intensity = 1.0f;  // radiance scale (still clamped to 65504)
    // Cube face side; 0: the image's natural size (EnvironmentImage::natural_face_size),
    // at most kMaxDefaultFaceSize.
    std::uint32_t face_size = 0;
    static constexpr std::uint32_t kMaxDefaultFaceSize = 2048;
    std::uint32_t resolved_face_size() const;
};

struct Scene {
    std::string name;
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Instance> instances;
    std::vector<Light> lights{Light{}};  // the default: one directional key light
    // `lights` is a stand-in the loader added because the file has none (glTF): image-based
    // lighting replaces it, as glTF viewers light such a file by their environment alone.
    bool stand_in_lights = false;
    glm::vec3 ambient{0.12f};  // stands in for image-based lighting (a later issue)
    // Blended box mapping (triplanar, --uv-method triplanar:S): above 0, every texture is
    // read through the box fitted around each mesh, from all three axis projections at once,
    // weighted by |n_axis|^triplanar (the object-space normal), so the box's face edges blend
    // instead of cutting; a normal map is read in each projection's own tangent frame. 0: off.
    float triplanar = 0.0f;
    Camera camera;                // the camera a render uses
    std::vector<Camera> cameras;  // cameras the file defines (glTF), for --camera N
    glm::vec4 background{0.05f, 0.055f, 0.07f, 1.0f};  // linear
    // The files the scene was read from (a glTF file, its buffers and images; empty for
    // built-in scenes), so that callers can refuse to write over an input.
    std::vector<std::filesystem::path> source_files;
    Environment environment;
    // The static cube map's geometry proxy for parallax correction (an axis-aligned box
    // in world space, e.g. the walls of a room); unset: reflections are looked up as if
    // the environment were infinitely far.
    std::optional<Bounds> environment_proxy;
    // Where the static cube map is captured; unset: capture_point() picks.
    std::optional<glm::vec3> capture;
    // Projection textures (at most one of each kind), lit like the other lights.
    std::vector<Projector> projectors;
    const Projector* projector(ProjectorKind kind) const;

    Bounds bounds() const;  // of every instance in world space
    // The bounds of the instances whose materials are not mirrors (chrome 0), or of every
    // instance when all are.
    Bounds surroundings_bounds() const;
    // `capture`, or the centre of surroundings_bounds().
    glm::vec3 capture_point() const;
    // True when some instance's material has chrome > 0.
    bool has_reflections() const;
};

// The automatic camera: a perspective camera on an orbit around the scene's bounding
// sphere, at `distance_scale` times the distance where the sphere just fits the view.
struct AutoCamera {
    float azimuth_deg = 30.0f;
    float elevation_deg = 20.0f;
    float distance_scale = 1.1f;
    float fov_y_deg = 45.0f;
};
Camera frame_scene(const Scene& scene, const AutoCamera& spec, float aspect);
// An orthographic camera looking down -z at the scene's bounds, framing their larger
// side in x and y: the view from which compressed models are compared with their originals.
Camera front_orthographic(const Scene& scene);

}  // namespace texel::scene
