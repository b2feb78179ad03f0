// The multipass lighting pipeline. A front end turns a scene at a time into a
// plain list of what to draw (the ambient draws, then one interaction per
// light and surface: light, object, program variant, scissor); a back end only
// binds and draws that list. The renderer never opens a file.
#pragma once

#include "base/diagnostics.h"
#include "geometry/camera.h"
#include "scene/state.h"
#include "shaders/programs.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lanterne {

// Parts of the equation a frame may leave out: the player's toggles, and the
// tests that show each part changes the image where it should.
struct RenderToggles {
    bool specular = true;
    bool parallax = true;
    bool attenuation = true;
    bool emissive = true;
    bool normal_maps = true;
    // Lights with "shadows" are blocked by casters; off, every light passes through
    // objects as in the tutorial (and the frame draws no shadow volume).
    bool shadows = true;
    // Debug views, drawn over the frame, each off by default and costing nothing
    // then. Markers: each light's position, name and radius sphere (Doom 3's
    // r_showLights); scissors: each drawn light pass's scissor rectangle, in the
    // light's color (r_showLightScissors).
    bool light_markers = false;
    bool light_scissors = false;
    SurfaceView surface_view = SurfaceView::Lit;
};

// How the renderer computes the frame; fixed for a renderer's lifetime.
struct RenderSettings {
    Quality quality = Quality::Fast;
    int attenuation_size = 0; // attenuation_size_min..max per side; 0: the tier's default
    // Off for comparisons with the reference, which samples without mipmaps, so
    // the error measures the lighting and not a filtering mismatch.
    bool mipmaps = true;
    // Whether `mipmaps` was chosen (--mipmaps) rather than left to the tier: the fast
    // tier samples without mipmaps unless it was (samples_mipmaps).
    bool mipmaps_chosen = false;
    // With mipmaps: a draw whose textures the front end proves magnified all
    // over the screen (texture_filtering.h) samples bilinearly, as trilinear
    // filtering samples it there anyway; on llvmpipe that saves the level of
    // detail of every lookup (README: the cost of a one-light frame). Off:
    // every draw trilinear.
    bool mipmaps_where_minified = true;
    // Depth (README: Depth range): a frame whose far / near exceeds
    // reversed_depth_min_ratio (plan.h) lays reversed depth into a 32-bit float
    // buffer, where 24 bits cannot separate its depths. Auto does so where the GL
    // has ARB_clip_control (supported_settings turns it Off elsewhere, and the load
    // warns of a camera beyond the ratio); On and Off force one for every frame.
    enum class ReversedDepth { Auto, On, Off };
    ReversedDepth reversed_depth = ReversedDepth::Auto;
    // Part of the economy: before a light's pass, mark in the stencil the pixels whose
    // visible surface lies inside its sphere (a two-sided pass of a mesh around the
    // sphere) and shade only those, instead of every surface in the scissor rectangle.
    // Auto: for the lights whose scissor is large enough to pay for the extra pass.
    enum class LightVolumes { Auto, On, Off };
    LightVolumes light_volumes = LightVolumes::Auto;
    // Leave out what the frame does not need: lights out of view or dark, objects
    // and triangle clusters a light does not reach or faces away from, pixels
    // outside the light's scissor rectangle, program instructions for features a
    // material lacks. Off: the tutorial's naive cost, for measuring the saving.
    bool economy = true;
    // Part of the economy, apart so its saving can be measured: per light, skip
    // clusters of triangles beyond the light's reach or facing away from it.
    bool cull_clusters = true;
    // Largest texture side to upload, below the device's GL_MAX_TEXTURE_SIZE (0:
    // the device's). Larger images are downscaled with a warning; tests lower it
    // to exercise that path without gigantic images.
    int max_texture_size = 0;
    // Multisampling: samples per pixel (valid_antialias, scene/scene.h). 1: the
    // frame is drawn as without it, no multisampled target made. supported_settings
    // lowers it to the GL's GL_MAX_SAMPLES.
    int antialias = 1;
};
// The scene's own settings ("quality", "attenuation_size").
RenderSettings settings_of(const Scene& scene);
// Whether the frame's textures have mipmaps: the fast tier samples bilinearly
// without them unless `mipmaps_chosen`, the filtering the tutorial drew with and, on
// llvmpipe, most of what a frame's lookups cost (docs/quality.md: Quality tiers).
bool samples_mipmaps(const RenderSettings& settings);
// The attenuation texture's side, where one is made (the tutorial tier's programs, the
// naive path and custom programs read it: BackEnd::needs_attenuation_texture).
int attenuation_texture_size(const RenderSettings& settings);
// The side reports name for the tier's own programs: 0 where they compute the
// attenuation instead (computes_attenuation: fast and precise).
int tier_attenuation_size(const RenderSettings& settings);

// What a plan must know of the framebuffer it is for: whether it stores sRGB
// (GL_FRAMEBUFFER_SRGB encodes writes there) and whether it stores floats.
struct TargetFormat {
    bool srgb = false;
    bool floats = false;
};

struct FrameView {
    CameraState camera;
    int width = 0;
    int height = 0;
    double time = 0.0;
    // Count fragments per light pass (occlusion queries, and an extra pass per
    // light for the useful ones). Costs time: for reports, not for play.
    bool count_fragments = false;
    TargetFormat target{};
};

// Why the front end leaves a light out of the frame (only with the economy on).
// ReachesNoObject: a point light or spot whose radius touches no object's box at all
// (in view or not), the scene's mistake that the load warns of (scene/view_check.h).
enum class SkipReason { None, Dark, OutsideView, OffScreen, ReachesNothing, ReachesNoObject };
// The capture report's "skip_reason": "dark", "outside the view", "off screen",
// "reaches nothing visible", "reaches no object"; null for None, so a pointer tells
// whether it was skipped.
const char* skip_reason_text(SkipReason reason);

// A caster whose own shadow volume may hold more layers over one pixel than a batch
// of the stencil's count holds (plan.h: max_batch_depth), and that could not be split
// into shells that fit: where a multiple of 64 of its layers overlap, the count reads
// 0 and the light shows through. `depth` is the bound (shadow_depth_bound).
struct ShadowOverflow {
    int object = 0;
    std::uint32_t depth = 0;
    std::string name; // the object's: in LightStats (the plan leaves it empty)
};

struct LightStats {
    std::string name;
    SkipReason skip = SkipReason::None;
    const char* skipped = nullptr; // skip_reason_text(skip)
    int draws = 0;
    std::uint64_t triangles = 0;
    // With FrameView::count_fragments: fragments the light pass shaded, and those
    // where its contribution is not zero (inside the radius, facing the light).
    std::uint64_t fragments_shaded = 0;
    std::uint64_t fragments_useful = 0;
    int scissor[4] = {0, 0, 0, 0}; // x, y, width, height
    // Shadow volumes drawn into the stencil for this light (those with depth-fail
    // caps among them), their triangles and, with count_fragments, the fragments
    // they rasterized inside the scissor: the stencil work the light costs.
    int shadow_volumes = 0, depth_fail_volumes = 0;
    // The pass shaded only inside its stencil light volume (RenderSettings::light_volumes).
    bool light_volume = false;
    std::uint64_t shadow_triangles = 0;
    std::uint64_t stencil_fragments = 0;
    // Deep shadows (LightPass::shadow_folds): the folds of the count between batches
    // of volumes (0 when one batch holds them all), and the casters that may hold
    // more layers than a batch counts.
    int shadow_folds = 0;
    std::vector<ShadowOverflow> shadow_overflows;
};

struct FrameStats {
    int passes = 0; // the ambient pass plus each light pass drawn
    int draws = 0;
    std::uint64_t triangles = 0;
    std::uint64_t fragments_shaded = 0; // over the light passes
    std::uint64_t fragments_useful = 0;
    std::uint64_t shadow_triangles = 0, stencil_fragments = 0; // over the light passes
    int shadow_folds = 0, shadow_overflows = 0;                // over the light passes
    std::vector<LightStats> lights;
};

// One warning per caster and light of `stats` whose shadow may show lit where too many
// of its layers overlap (LightStats::shadow_overflows), at the caster's place in the
// scene file, naming the light and what to change.
void shadow_overflow_warnings(const Scene& scene, const FrameStats& stats, Diagnostics& diag);

struct ProgramReport {
    std::string name;     // what the program is for
    std::string features; // for generated variants: the feature set it was built for
    std::string target;   // "vertex" or "fragment"
    int native_instructions = 0;
};

} // namespace lanterne
