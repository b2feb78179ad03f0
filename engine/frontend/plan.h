// The front end's output: a plain description of a frame, one entry per draw,
// which the back end binds and draws without deciding anything (Doom 3's
// drawInteraction_t). Context-free: the front end is built and tested without GL.
#pragma once

#include "frontend/frontend.h"
#include "geometry/silhouette.h"
#include "scene/state.h"
#include "shaders/programs.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace lanterne {

struct Scissor {
    int x = 0, y = 0, width = 0, height = 0;
    std::uint64_t area() const { return std::uint64_t(width) * std::uint64_t(height); }
};

// A run of a submesh's index buffer.
struct IndexRange {
    std::uint32_t first = 0; // in indices
    std::uint32_t count = 0;
};

// Which texture units a draw binds. A program generated for the material's
// features fetches only its textures; a custom program, or the naive full
// program with the economy off, may sample any unit, so absent slots get
// neutral 1x1 swatches (flat normal, white diffuse, a height where the default
// parallax offset is zero, black gloss and emissive).
enum class TextureBinding { MaterialTextures, EveryUnit };

// A program variant: its index in the load-time list (ProgramSet::variants), which
// the back end compiled when the scene was loaded. A frame never compiles.
using ProgramId = int;
constexpr ProgramId no_program = -1; // what the list lacks: the back end refuses the plan

// What the vertex programs read of an object, composed in double on the CPU.
struct ObjectParams {
    // The model with its translation relative to the eye, so float keeps its
    // precision where the camera is, far from the origin.
    glm::dmat4 eye_relative_model{1.0};
    // The model and its inverse transpose divided by their largest element: only
    // directions are read from them, and a scale of 1e-30 would otherwise square
    // to nothing in float (and its inverse transpose overflow).
    glm::dmat4 direction{1.0};
    glm::dmat4 normal{1.0};
    glm::vec4 uv_scale{1.0f};  // the object's uv_scale, then the signs of its two parts
    glm::dmat4 modelview{1.0}; // view * model, for the fixed-function transform
};

// A texture unit a material's draw binds: its texture, or (TextureBinding::EveryUnit,
// when it has none) a 1x1 swatch of `swatch`.
struct UnitBinding {
    int unit = 0;
    int texture = -1; // in Scene::textures
    glm::vec3 swatch{0.0f};
};

// What the fragment programs read of a material (program.local), the emissive
// constant exposed, and the units its draws bind.
struct MaterialParams {
    glm::vec4 material{0.0f}; // specular power, parallax scale and bias
    glm::vec4 diffuse{1.0f}, gloss{0.0f}, emissive{0.0f}, normal{0.0f}, height{0.0f};
    std::vector<UnitBinding> units;
};

struct AmbientDraw {
    int object = 0;
    int submesh = 0;
    int material = 0;
    AmbientFeatures features;
    TextureBinding textures = TextureBinding::MaterialTextures;
    IndexRange range;        // the whole submesh
    bool mirrored = false;   // the transform's determinant is negative: clockwise fronts
    bool toward_eye = false; // Material::polygon_offset: drawn with DrawState::TowardEye
    // Its textures may be minified somewhere on screen, so it samples mipmaps
    // (texture_filtering.h clears it where they are proven magnified).
    bool minified = true;
    // The ambient programs, or with a surface view its programs in their place.
    ProgramId vertex_program = no_program, fragment_program = no_program;
};

// A material's own "program" (README: your own ARB programs), by material index.
struct CustomLightProgram {
    int material = 0;
};
// The light-pass programs an interaction binds: an engine variant, or custom.
using LightProgram = std::variant<LightFeatures, CustomLightProgram>;

// One light on one surface: the light pass draws `ranges` of the submesh
// with `program`.
struct Interaction {
    int object = 0;
    int submesh = 0;
    int material = 0;
    LightProgram program;
    // For custom programs (the tutorial's binding): the light in the object's
    // space, 0.5 / radius in w with the radius in object units, so attenuation
    // stays right on a uniformly scaled object. Unused by the engine's programs.
    glm::dvec4 object_light{0.0};
    TextureBinding textures = TextureBinding::MaterialTextures;
    std::vector<IndexRange> ranges;
    bool mirrored = false;   // as AmbientDraw::mirrored
    bool toward_eye = false; // as AmbientDraw::toward_eye
    bool minified = true;    // as AmbientDraw::minified, over `ranges`
    // Some cluster of `ranges` reaches nearer the eye or farther than the light's
    // sphere, so a light volume may save fragments (plan_light_volume).
    bool past_sphere_depth = false;
    ProgramId vertex_program = no_program, fragment_program = no_program;
};

// The stencil of a light pass that marks (a shadowed light, a light volume). Shadow
// volumes count in the low bits with wrapping increments, so a count is right modulo
// the bits it has; the light volume sets the top bit where the surface is inside the
// light's reach. One batch of volumes counts in the low 7 bits: right while no pixel
// lies in more than 127 layers. A light whose volumes may hold more counts them in
// batches of at most 63 layers in the low 6 bits, and after each batch a fold sets
// bit 6 ("shadowed") where the count is not 0 and clears the count: since no volume's
// count is ever negative, the sum is 0 exactly where every batch's is. The light pass
// shades where the low 7 bits are 0 either way (README: Shadows).
namespace stencil_bits {
inline constexpr std::uint8_t inside_light = 0x80;
inline constexpr std::uint8_t count = 0x7F;       // one batch; holds `shadowed` too
inline constexpr std::uint8_t batch_count = 0x3F; // batches
inline constexpr std::uint8_t shadowed = 0x40;    // a fold's mark
} // namespace stencil_bits
// The most layers over one pixel a light's volumes may hold to be counted in one
// batch, and what each batch holds when they are more.
inline constexpr std::uint32_t max_shadow_depth = stencil_bits::count;
inline constexpr std::uint32_t max_batch_depth = stencil_bits::batch_count;
// A casting mesh of more connected shells than this is never split into per-shell
// volumes (a triangle soup would make one volume a triangle): where its volume alone
// may hold more than max_batch_depth layers, the light warns (ShadowOverflow).
inline constexpr std::size_t max_split_shells = 4096;

// One caster's shadow volume for one light: a run of FramePlan::shadow_vertices
// (object space, w = 0 at infinity), drawn into the stencil before the light's pass
// so that the pass shades only where no volume holds the surface.
struct ShadowVolumeDraw {
    int object = 0;
    bool mirrored = false; // as AmbientDraw::mirrored: which side is the front
    // Depth-fail (Carmack's reverse), with caps, counts right wherever the camera is;
    // depth-pass, without caps and cheaper, only where the camera's near plane is
    // provably outside the volume.
    bool depth_fail = true;
    // The light in the object's space, homogeneous: (position, 1) for a point or spot,
    // extruded from; (direction toward the light, 0) for a directional light.
    glm::dvec4 object_light{0.0};
    std::uint32_t first = 0; // vertices
    std::uint32_t count = 0;
    std::uint32_t cap_vertices = 0; // the first of `count` are the caps'; the sides follow
    // The most layers of it any pixel may lie in: 1 for a convex caster, else its
    // mesh's triangles or, when the light's volumes may hold more than
    // max_shadow_depth layers by those counts, shadow_depth_bound.
    std::uint32_t depth = 0;
};

// How a light pass uses the stencil. Guard: no marks of its own; the first fragment
// per pixel passes, against a mark value of the pass (coplanar duplicates would add
// the light again). Shadows: its volumes count in the low bits, each depth-pass or
// depth-fail as its ShadowVolumeDraw says, and the pass shades where the count is 0.
// LightVolume: the top bit marks the pixels whose surface lies inside the light's
// reach, and the pass shades only those. The marking modes clear the stencil inside
// the scissor first and guard by incrementing.
enum class StencilMode { Guard, Shadows, LightVolume, ShadowsInLightVolume };

// Interactions come in the reverse of the ambient pass's order: with the
// stencil test that lets one fragment per pixel through, the surface that
// shows (the last drawn at equal depth, under GL_LEQUAL) is the one lit.
struct LightPass {
    int light = 0;
    LightState state;
    SkipReason skip = SkipReason::None; // None: the pass is drawn
    // Color times intensity is zero: the light adds nothing anywhere, so the
    // useful-fragment count leaves it out, economy or not.
    bool dark = false;
    Scissor scissor;
    std::vector<Interaction> interactions;
    // The light has "shadows": the pass tests the stencil its volumes leave, even when
    // no caster's volume needs drawing this frame.
    bool shadows = false;
    // The stencil light volume (RenderSettings::light_volumes): the pass shades only
    // the pixels whose surface lies inside light_volume_radius of the light, its reach.
    // The mesh drawn circumscribes that sphere.
    bool light_volume = false;
    double light_volume_radius = 0.0;
    std::vector<ShadowVolumeDraw> shadow_volumes;
    // Deep shadows (issue 19): when the volumes' depths add up to more than
    // max_shadow_depth, they count in batches of at most max_batch_depth, in
    // `shadow_count_bits`, and the count folds into stencil_bits::shadowed before
    // shadow_volumes[f] for each f here (ascending, between 1 and the last volume).
    // Empty: one batch, in stencil_bits::count, drawn as it always was.
    std::vector<std::uint32_t> shadow_folds;
    std::uint8_t shadow_count_bits = stencil_bits::count;
    // Volumes that may hold more than max_batch_depth layers on their own, each counted
    // in a batch alone: their shadow may show lit where 64 k layers overlap.
    std::vector<ShadowOverflow> shadow_overflows;

    // What the back end binds, resolved by FrontEnd::plan.
    StencilMode stencil = StencilMode::Guard;
    int guard_mark = 0;       // Guard: the mark, 1 to 255
    bool clear_guard = false; // Guard: the marks start over; clear the whole stencil first
    // Counting a shadowed light: its useful fragments are counted over the whole screen
    // through its volumes' stencil, before the light volume marks.
    bool count_useful_through_shadows = false;
    glm::vec3 exposed_color{0.0f}; // color * intensity * 2^exposure_ev
    // The light's camera-relative position (a directional light's direction toward
    // it) and 0.5 / radius, as the light vertex programs read it.
    glm::vec4 vertex_light{0.0f};
    // vp_vector_scale: the light and eye vectors' factors (vector_scales).
    glm::vec4 vector_scale{0.0f};
    // A spot's: view coordinates to (s, t, r, q), q the depth, s and t the image's
    // [0, 1] times q, r = depth / radius.
    glm::dmat4 spot_projection{0.0};
    glm::dmat4 light_volume_modelview{1.0};         // the unit volume to the light's reach
    ProgramId vertex_program = no_program;          // the light vertex program of its type
    ProgramId shadow_vertex_program = no_program;   // with shadow volumes
    ProgramId useful_fragment_program = no_program; // with fragment counting
};

// Where the frame accumulates: in the target (DirectSrgb: GL_FRAMEBUFFER_SRGB on,
// the target encoding each write and decoding before blending), or in the back end's
// own 32-bit float target, resolved into the target at the end: by a blit (the
// conversion to 8 bits) or by the resolve program (tone curve, output encoding).
// With reversed depth (DepthPlan) a Direct frame is drawn into a copy of the target
// and blitted there.
enum class Accumulation { Direct, DirectSrgb, Float };
enum class Resolve { None, Blit, Program };

// The debug views over the finished frame (RenderToggles::light_markers,
// light_scissors), as geometry: points with a color.
struct ColoredPoint {
    float position[3];
    float color[4];
};
struct DebugLabel {
    std::string text;
    float x = 0.0f, y = 0.0f; // pixels from the top-left corner
    glm::vec3 color{1.0f};
};
struct DebugOverlay {
    bool shown = false;
    std::vector<ColoredPoint> scissor_lines;               // in pixels
    std::vector<ColoredPoint> marker_lines, marker_points; // eye-relative world space
    std::vector<DebugLabel> labels;
    glm::dmat4 pixels_to_clip{1.0};
    glm::dmat4 marker_modelview{1.0}; // view translated to the eye
    ProgramId vertex_program = no_program, fragment_program = no_program;
};

// How the frame lays and tests depth (README: Depth range). Every pass draws with
// `projection`, whose far plane is at infinity: a shadow volume's far cap lies on it
// without depth clamping, and the near plane clips what reaches the eye. The far
// plane is the depth the buffer is cleared to, so the ambient pass draws nothing
// beyond it. Reversed: clip depth 0 to 1 (ARB_clip_control), nearer is greater, into
// a 32-bit float depth buffer, which only the back end's own targets have: the float
// one (Accumulation::Float), or a copy of the given target, of its color format,
// blitted into it at the end (Resolve::Blit with Accumulation::Direct or DirectSrgb).
struct DepthPlan {
    DepthRange range = DepthRange::Standard;
    glm::dmat4 projection{1.0}; // drawing_projection
    double clear = 1.0;         // far_plane_depth
};

// Above this far / near, RenderSettings::ReversedDepth::Auto lays reversed depth. With
// standard depth the 24-bit buffer holds 1 - near / depth, whose step at depth d is
// d^2 / near * 2^-24: at the far plane far / near * 2^-24 of the depth. Up to 2^14
// that is at most 1/1024 of the distance (10 cm at 100 m), which the shadow volumes'
// and light volumes' tests against the surfaces tolerate; beyond it, surfaces and
// volumes start to share depths. The default camera's 0.05 to 100 (2000) is below.
constexpr double reversed_depth_min_ratio = 16384.0;
// far / near beyond reversed_depth_min_ratio.
bool needs_reversed_depth(const CameraState& camera);

struct FramePlan {
    // The camera's frustum (projection_matrix): culling, scissors, the near plane.
    glm::dmat4 projection{1.0};
    glm::dmat4 view{1.0};
    glm::dvec3 eye{0.0};
    Scissor viewport;
    std::vector<glm::dmat4> models; // per object: object_transform (from CullData)
    std::vector<AmbientDraw> ambient;
    std::vector<LightPass> lights;
    std::vector<glm::vec4> shadow_vertices; // every ShadowVolumeDraw's, one upload a frame
    bool markers = false;
    bool count_fragments = false;

    // Resolved by FrontEnd::plan; plan_frame leaves them at their defaults.
    SurfaceView surface = SurfaceView::Lit; // not Lit: that view alone, no light pass
    std::vector<ObjectParams> objects;      // per object
    std::vector<MaterialParams> materials;  // per material
    // Exposure: everything is linear and the equation is a sum of products with the
    // light colors, the ambient color or the emissive color, so scaling those by
    // 2^ev scales the result exactly, with no instruction in the programs.
    float exposure = 1.0f;
    glm::vec3 exposed_ambient{0.0f};
    // The color buffer's clear value: the scene's background times the exposure (a
    // linear value in the sum, which the float resolve tone-maps and encodes, and
    // GL_FRAMEBUFFER_SRGB encodes in DirectSrgb); black in the debug views.
    glm::vec3 exposed_background{0.0f};
    DepthPlan depth;
    Accumulation accumulation = Accumulation::Direct;
    Resolve resolve = Resolve::None;
    ProgramId resolve_vertex = no_program, resolve_fragment = no_program;
    // Multisampling (RenderSettings::antialias): above 1 every pass draws into the
    // back end's multisampled target (color and depth-stencil with this many
    // samples), resolved by a blit before the resolve above, or into the target.
    int samples = 1;
    DebugOverlay debug;
};

// What the front end knows of the static scene to cull against: world bounds
// of each object and, per submesh, clusters of triangles with their bounds and,
// where the cluster is flat, its plane.
struct Cluster {
    IndexRange range;
    glm::dvec3 min{0.0}, max{0.0}; // world space
    bool flat = false;
    glm::dvec3 normal{0.0}; // when flat: the front side's unit normal, world space
    double offset = 0.0;    // when flat: dot(normal, p) for p on the plane
};
struct CullData {
    struct PerObject {
        glm::dmat4 model{1.0}; // object_transform: objects do not move
        bool mirrored = false; // negative determinant: clockwise fronts
        glm::dvec3 min{0.0}, max{0.0};
        std::vector<std::vector<Cluster>> submeshes;
        int adjacency = -1; // index into `adjacency` when the object casts shadows
    };
    std::vector<PerObject> objects;
    // The union of the objects' boxes (min > max when there are none).
    glm::dvec3 scene_min{HUGE_VAL}, scene_max{-HUGE_VAL};
    // Per mesh that casts a shadow, built only when a light has shadows: a scene
    // without them pays nothing.
    std::vector<EdgeAdjacency> adjacency;
    // Parallel to `adjacency` (issue 19): whether the mesh is one closed convex shell,
    // whose volume is one layer deep from any light (convex_closed_shell); and for a
    // mesh of 2 to max_split_shells connected shells, each shell as a mesh of its own
    // with its adjacency and the same flag, for the lights whose volumes are too deep
    // for one batch (empty for the others).
    std::vector<char> convex;
    struct CasterShells {
        std::vector<Mesh> meshes;
        std::vector<EdgeAdjacency> adjacency;
        std::vector<char> convex;
    };
    std::vector<CasterShells> shells;
};

constexpr std::uint32_t cluster_triangles = 256;

CullData build_cull_data(const Scene& scene);
LightFeatures light_features(const Material& m, const RenderToggles& toggles,
                             const RenderSettings& settings);
AmbientFeatures ambient_features(const Material& m, const RenderToggles& toggles,
                                 const RenderSettings& settings);
FramePlan plan_frame(const Scene& scene, const CullData& cull, const RenderSettings& settings,
                     const FrameView& view, const RenderToggles& toggles);

// Below this scissor area (pixels), RenderSettings::LightVolumes::Auto leaves a light
// to the scissor alone: its pass shades at most this many fragments, too few for the
// extra pass (a stencil clear and two draws of the volume) to pay for (README: Light
// volumes).
constexpr std::uint64_t light_volume_min_area = 32 * 32;

// The mesh a light volume is drawn with: a subdivided icosahedron around the unit
// sphere (every face at least 1 from the center, so it holds the whole sphere), as a
// triangle list wound counter-clockwise seen from outside. Scaled by the radius.
const std::vector<glm::vec3>& light_volume_triangles();

// Geometry of the front end, exposed for tests.
// Whether the convex hull of `light` and the camera's near-plane rectangle (its four
// corners) stays clear of the box: then no segment from the light to a point of the
// near plane crosses a caster inside the box, the near plane is outside the caster's
// volume, and depth-pass counts right. Conservative: false when unsure.
bool near_plane_clear_of_shadow(const glm::dvec3& light, const glm::dvec3 (&near_corners)[4],
                                const glm::dvec3& min, const glm::dvec3& max);
// A box holding the part of a caster's volume within `reach` of the light: the
// caster's box and its corners pushed away from the light to at least `reach`.
// False (no bound) when the light is inside the box.
bool shadow_volume_bounds(const glm::dvec3& light, double reach, const glm::dvec3& min,
                          const glm::dvec3& max, glm::dvec3* volume_min, glm::dvec3* volume_max);
bool sphere_touches_box(const glm::dvec3& center, double radius, const glm::dvec3& min,
                        const glm::dvec3& max);
// A spot's pyramid, cut at its radius along the axis: the apex and the four far
// corners, and its planes (a, b, c, d), inside where a x + b y + c z + d >= 0: four
// sides, the far cut and the apex's plane across the axis.
struct SpotPyramid {
    glm::dvec3 corners[5];
    glm::dvec4 planes[6];
};
SpotPyramid spot_pyramid(const LightState& spot, double reach);
// Conservative: false only when the box is wholly outside one of the pyramid's planes.
bool pyramid_touches_box(const SpotPyramid& pyramid, const glm::dvec3& min, const glm::dvec3& max);
// The pixel rectangle of the pyramid's projection, clipped to the viewport; the whole
// viewport when a corner reaches the near plane.
Scissor pyramid_scissor(const SpotPyramid& pyramid, const glm::dmat4& view,
                        const glm::dmat4& projection, double near, const Scissor& viewport);
// The pixel rectangle covering the sphere, clipped to the viewport; the whole
// viewport when the sphere reaches the near plane (the camera inside it).
Scissor sphere_scissor(const glm::dvec3& center, double radius, const glm::dmat4& view,
                       const glm::dmat4& projection, double near, const Scissor& viewport);

} // namespace lanterne
