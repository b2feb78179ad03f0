// The start the commands share: the arguments parsed, the scene loaded with its
// errors reported, the settings and toggles from the arguments, the off-screen
// context opened and the renderer built. Each command takes the steps it needs
// in its own order; a step that fails has printed why and left the exit status.
#pragma once

#include "args.h"

#include "backend/backend.h"
#include "base/run_files.h"
#include "frontend/frontend.h"
#include "gl/context.h"
#include "io/io.h"
#include "renderer/renderer.h"
#include "scene/scene.h"

#include <memory>
#include <string>
#include <vector>

namespace lanterne::app {

struct Prologue {
    explicit Prologue(const char* command) : command(command) {}

    const char* command; // as messages name it: "capture"
    int status = exit_ok;
    Args args;
    LoadOptions load_options;
    Scene scene;
    LoadRecord record; // how `scene` was loaded: its files, the notes on them
    RenderSettings settings;
    RenderToggles toggles;
    gl::OffscreenContext context;
    std::unique_ptr<Renderer> renderer;

    // False when the command is done: after its help, or its errors.
    bool parse(const CommandSpec& spec, const std::vector<std::string>& argv);
    // --disable.
    bool read_toggles();
    // --confine and the image limits, then the scene at `path` (both phases);
    // `keep_images` as LoadOptions has it.
    bool load_scene(const std::string& path, bool keep_images = true);
    // The scene file and every file the loaded scene names, as inputs of `files`.
    void add_scene_inputs(RunFiles& files) const;
    // False, after printing why (exit 2), when an output of `files` is one of its
    // inputs or another of its outputs. Before any work, so nothing is overwritten.
    bool outputs_clear(const RunFiles& files);
    // --quality, --attenuation-size, --mipmaps and --light-volumes over the scene's.
    bool read_settings();
    // The off-screen context, with every capability the pipeline needs.
    bool open_context();
    // `settings`' renderer of the scene, on the context.
    bool build_renderer();
};

// Loads the scene (both phases); prints every error and returns false on bad input.
// Prints the warnings too (a camera or light the scene did not name, and what was
// chosen) unless the caller prints them itself.
bool load_scene_or_report(const std::string& path, const LoadOptions& options, Scene& scene,
                          bool print_warnings = true, LoadRecord* record = nullptr);
// Builds the engine on the current context; prints bad custom programs' errors.
std::unique_ptr<Renderer> build_renderer(const Scene& scene, const RenderSettings& settings);

// The help's paragraph on the choice of off-screen context.
const char* offscreen_context_help();
// Opens the off-screen context that LANTERNE_GL asks for (egl or glx; unset:
// EGL then GLX) and checks every required GL extension. On failure prints the
// reason (why each kind tried could not open, every missing extension by name)
// and returns the exit status.
int open_offscreen_context(gl::OffscreenContext& context);

} // namespace lanterne::app
