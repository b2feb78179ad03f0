// Reading what users write: scene files (phase 1: JSON, names resolved; phase 2: the
// OBJ, MTL and image files they name, relative to the scene file) and capture scripts.
// Every error names the file and the JSON path; all of a file's are reported at once.
#pragma once

#include "base/diagnostics.h"
#include "base/files.h"
#include "scene/scene.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace lanterne {

// What the caller decides about a load, not the scene.
struct LoadOptions {
    // The folder the scene file, the capture script and every file they name must
    // resolve inside; a file outside is an error at the place that names it (even
    // where a missing one is only a warning) and is never opened.
    Confinement confinement;
    // The most pixels an image may decode to: a service with the memory for larger
    // textures raises it.
    long long max_image_pixels = kMaxImagePixels;
    // The most pixels the scene's images may decode to together (each file once), from
    // their headers before any is decoded.
    long long max_total_image_pixels = kMaxSceneImagePixels;
    // False (`lanterne check`): each image is decoded, to find a corrupt one, and freed
    // before the next, so that a check holds one image at a time, never the sum. The
    // textures then keep their size but no pixels.
    bool keep_images = true;
    // --background: replaces the scene's "background" (linear RGB).
    std::optional<glm::vec3> background;
};

// What a load knows beside the scene, which stays the data the renderer and the
// reference draw: how the load was confined, what phase 1 leaves to phase 2, and
// what phase 2 read.
struct LoadRecord {
    LoadOptions options; // phase 2 reads through the same confinement and limits
    // False when the JSON has no "camera": phase 2 then frames the scene's bounds.
    bool camera_given = true;
    // False when the JSON has no "background": a framed scene then gets grey.
    bool background_given = false;
    // Phase 2: every MTL file the meshes' mtllib lines name, found or not, once each.
    std::vector<std::string> material_libraries;
    // Phase 2: how MTL files were read where that is a choice or a loss, not a problem
    // (how each bump map was read, keys Lanterne ignores), at their file and line.
    // `lanterne check` prints them.
    std::vector<Diagnostic> notes;
};

// Every file `scene` is made of: the scene file, its OBJs, the MTL files their
// mtllib lines name, its images and custom programs (the player reloads when one
// changes).
std::vector<std::string> scene_files(const Scene& scene, const LoadRecord& record);

// Phase 1. Malformed JSON is reported with line and column. `record`, when given,
// receives the options and what phase 2 needs.
Scene parse_scene(const std::string& path, Diagnostics& diag, const LoadOptions& options = {},
                  LoadRecord* record = nullptr);
// Phase 2. Loads into `scene` everything phase 1 named, confined as `record` (phase
// 1's) says, and adds to `record` what it read. More triangles in all than
// `max_scene_triangles` (a parameter for tests) is an error at the mesh that passed it.
void load_scene_assets(Scene& scene, Diagnostics& diag, LoadRecord& record,
                       std::size_t max_scene_triangles = kMaxSceneTriangles);
// Both phases; stops after phase 1 when it has errors.
Scene load_scene(const std::string& path, Diagnostics& diag, const LoadOptions& options = {},
                 LoadRecord* record = nullptr);

// A scripted capture: {"size": [640, 480], "frames": [{"time": 0, "name": "start",
// "camera": {"position": ..., "target": ..., "up": ..., "fov_y_deg": ...}}]}
struct CaptureFrame {
    double time = 0.0;
    std::string name; // output file stem; "frame_NNNN" when absent
    bool has_camera = false;
    Camera camera; // when has_camera: replaces the scene camera for this frame (keys not given keep
                   // the scene's)
};
struct CaptureScript {
    int width = 640, height = 480;
    std::vector<CaptureFrame> frames;
};
// `scene_camera` supplies the values a frame's camera override leaves out.
CaptureScript parse_capture_script(const std::string& path, const Camera& scene_camera,
                                   Diagnostics& diag, const LoadOptions& options = {});

} // namespace lanterne
