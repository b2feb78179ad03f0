#include "prologue.h"
#include "say.h"

#include "options.h"

#include "gl/gl.h"

#include <cstdio>
#include <cstdlib>

namespace lanterne::app {

bool Prologue::parse(const CommandSpec& spec, const std::vector<std::string>& argv) {
    std::optional<Args> parsed = parse_args(spec, argv, &status);
    if (!parsed)
        return false;
    args = std::move(*parsed);
    status = exit_ok;
    return true;
}

bool Prologue::read_toggles() {
    if (toggles_from_args(args, command, &toggles))
        return true;
    status = exit_bad_input;
    return false;
}

bool Prologue::load_scene(const std::string& path, bool keep_images) {
    if (!load_options_from_args(args, command, &load_options)) {
        status = exit_bad_input;
        return false;
    }
    load_options.keep_images = keep_images;
    if (load_scene_or_report(path, load_options, scene, true, &record))
        return true;
    status = exit_bad_input;
    return false;
}

void Prologue::add_scene_inputs(RunFiles& files) const {
    const std::vector<std::string> inputs = scene_files(scene, record);
    for (std::size_t i = 0; i < inputs.size(); ++i)
        files.input(inputs[i], i == 0 ? "the scene file" : "a file of the scene");
}

bool Prologue::outputs_clear(const RunFiles& files) {
    std::string error;
    if (files.check(&error))
        return true;
    say(stderr, "lanterne %s: %s\n", command, error.c_str());
    status = exit_bad_input;
    return false;
}

bool Prologue::read_settings() {
    std::string error;
    if (settings_from_args(args, scene, &settings, &error))
        return true;
    say(stderr, "lanterne %s: %s\n", command, error.c_str());
    status = exit_bad_input;
    return false;
}

bool Prologue::open_context() {
    status = open_offscreen_context(context);
    return status == exit_ok;
}

bool Prologue::build_renderer() {
    renderer = app::build_renderer(scene, settings);
    if (!renderer)
        status = exit_bad_input;
    return bool(renderer);
}

bool load_scene_or_report(const std::string& path, const LoadOptions& options, Scene& scene,
                          bool print_warnings, LoadRecord* record) {
    Diagnostics diag;
    scene = load_scene(path, diag, options, record);
    if (print_warnings)
        say_text(stderr, diag.warnings_to_string().c_str());
    if (!diag.empty()) {
        say_text(stderr, diag.to_string().c_str());
        say(stderr, "lanterne: %zu error%s in %s\n", diag.size(), diag.size() == 1 ? "" : "s",
            path.c_str());
        return false;
    }
    return true;
}

std::unique_ptr<Renderer> build_renderer(const Scene& scene, const RenderSettings& settings) {
    Diagnostics diag;
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, settings, diag);
    say_text(stderr, diag.warnings_to_string().c_str());
    if (!renderer) {
        say_text(stderr, diag.to_string().c_str());
        say(stderr, "lanterne: %zu error%s in the programs of %s\n", diag.size(),
            diag.size() == 1 ? "" : "s", scene.file.c_str());
    }
    return renderer;
}

const char* offscreen_context_help() {
    return "Renders with EGL and no display server where the driver offers it (Mesa's\n"
           "surfaceless platform), else in a hidden window under X. LANTERNE_GL=egl or\n"
           "LANTERNE_GL=glx forces one; the report's \"gl_context\" says which ran.";
}

int open_offscreen_context(gl::OffscreenContext& context) {
    const char* forced = std::getenv("LANTERNE_GL");
    const std::string wanted = forced ? forced : "";
    if (!wanted.empty() && wanted != "egl" && wanted != "glx") {
        say(stderr,
            "lanterne: LANTERNE_GL=%s: expected egl (no display server) or glx (a "
            "hidden window under X), or leave it unset to try egl then glx\n",
            wanted.c_str());
        return exit_bad_input;
    }
    const gl::OffscreenKind kind = wanted == "egl"   ? gl::OffscreenKind::Egl
                                   : wanted == "glx" ? gl::OffscreenKind::Glx
                                                     : gl::OffscreenKind::Either;
    if (!gl::open_offscreen(context, kind, missing_gl_capabilities)) {
        // Both reasons where both were tried: the fix is either one's.
        if (wanted != "glx")
            say(stderr, "lanterne: no headless (EGL) OpenGL context: %s\n",
                context.egl_error.c_str());
        if (wanted != "egl")
            say(stderr, "lanterne: %s\n", context.glx_error.c_str());
        return exit_failure;
    }
    std::vector<std::string> missing = missing_gl_capabilities();
    if (!missing.empty()) {
        say(stderr, "lanterne: the OpenGL driver (%s, %s, %s) lacks what the pipeline needs:\n",
            gl::renderer_string().c_str(), gl::version_string().c_str(), context.kind.c_str());
        for (const std::string& name : missing)
            say(stderr, "  %s\n", name.c_str());
        return exit_missing_gl;
    }
    return exit_ok;
}

} // namespace lanterne::app
