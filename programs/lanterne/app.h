// The `lanterne` command: thin shells that parse arguments, load a scene, build
// the engine and run it. Window, input and wall-clock timing live here; all
// rendering is the engine's.
#pragma once

#include "backend/backend.h"
#include "frontend/frontend.h"
#include "gl/context.h"
#include "gl/gl.h"
#include "io/io.h"
#include "reference/reference.h"
#include "report/report.h"
#include "scene/scene.h"

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct GLFWwindow;

namespace lanterne::app {

enum Exit { exit_ok = 0, exit_failure = 1, exit_bad_input = 2, exit_missing_gl = 3 };

struct OptionSpec {
    std::string name; // "--size"
    bool takes_value = false;
    bool repeatable = false;
    std::string help;
};

struct CommandSpec {
    std::string name;
    std::string usage; // "SCENE [--size WxH]"
    std::string summary;
    int min_positional = 0, max_positional = 1;
    std::vector<OptionSpec> options;
};

struct Args {
    std::vector<std::string> positional;
    std::map<std::string, std::vector<std::string>> values; // option -> values given
    bool help = false;

    bool has(const std::string& option) const { return values.count(option) != 0; }
    std::string value(const std::string& option, const std::string& fallback) const;
    std::vector<std::string> all(const std::string& option) const;
};

// Parses `argv` against `spec`. Unknown options are errors that name the closest
// known one. Returns nullopt when the command is done: after printing the errors
// to stderr (`exit_status` = exit_bad_input) or the help to stdout (exit_ok).
std::optional<Args> parse_args(const CommandSpec& spec, const std::vector<std::string>& argv,
                               int* exit_status);
std::string help_text(const CommandSpec& spec);

bool parse_size(const std::string& text, int* width, int* height);
// --size WxH into width and height, which keep their defaults when it is absent;
// false after printing what is wrong with it.
bool size_from_args(const Args& args, const char* command, int* width, int* height);
bool parse_double(const std::string& text, double* value);
// A whole number in [lo, hi] ("3", "3.0", "3e0"); false, `value` untouched, otherwise.
bool parse_whole(const std::string& text, double lo, double hi, int* value);
// `option`'s value through parse_whole; true, `value` keeping its default, when
// the option is absent. Every whole-number option is checked here.
bool whole_option(const Args& args, const std::string& option, double lo, double hi, int* value);
// Whether `path` ends in `extension` (".png"), in any case: outputs are written
// in the format their name says or refused.
bool has_extension(const std::string& path, const std::string& extension);
// "specular,parallax" -> toggles with those parts off; false on an unknown name.
bool parse_disabled(const std::string& list, RenderToggles* toggles, std::string* error);

// --quality, --attenuation-size, --mipmaps and --light-volumes, over the scene's own
// settings.
const OptionSpec& quality_option();
const OptionSpec& attenuation_size_option();
const OptionSpec& mipmaps_option();
const OptionSpec& light_volumes_option();
// "auto", "on" or "off" into RenderSettings::light_volumes; false on another name.
bool parse_light_volumes(const std::string& name, RenderSettings* settings);
const char* light_volumes_name(const RenderSettings& settings);
// "auto", "on" or "off" into RenderSettings::mipmaps and mipmaps_where_minified;
// false on another name. mipmaps_name: the setting's name back.
bool parse_mipmaps(const std::string& name, RenderSettings* settings);
const char* mipmaps_name(const RenderSettings& settings);
bool settings_from_args(const Args& args, const Scene& scene, RenderSettings* settings,
                        std::string* error);

// A GL context in a GLFW window; hidden for off-screen work.
class Window {
  public:
    Window() = default;
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;
    // Opens the window, makes its context current and initializes GLEW.
    bool open(int width, int height, const std::string& title, bool visible, std::string* error);
    GLFWwindow* handle() const { return window_; }

  private:
    GLFWwindow* window_ = nullptr;
};

// The GL context of the commands that render off-screen (capture, bench). EGL
// with no display server where the driver offers it, so that a render node
// without X renders too; else a hidden GLFW window (GLX under X). The environment
// variable LANTERNE_GL=egl or glx forces one.
struct OffscreenContext {
    gl::HeadlessContext headless;
    Window window;
    std::string kind; // "EGL surfaceless" or "GLX hidden window", as reports name it
};
// The help's paragraph on that choice.
const char* offscreen_context_help();
// Opens that context and checks every required GL extension. On failure prints
// the reason (why each kind tried could not open, every missing extension by
// name) and returns the exit status.
int open_offscreen_context(OffscreenContext& context);
// --confine DIR, on every command that loads a scene or a capture script.
const OptionSpec& confine_option();
// --max-image-pixels N, beside it.
const OptionSpec& max_image_pixels_option();
// The load options the arguments give (--confine, --max-image-pixels); false after
// printing what is wrong with them (a folder that does not exist, a bad number).
bool load_options_from_args(const Args& args, const char* command, LoadOptions* options);
// Loads the scene (both phases); prints every error and returns false on bad input.
// Prints the warnings too (a camera or light the scene did not name, and what was
// chosen) unless the caller prints them itself.
bool load_scene_or_report(const std::string& path, const LoadOptions& options, Scene& scene,
                          bool print_warnings = true, LoadRecord* record = nullptr);

// ---- off-screen rendering, shared by capture and bench ----

// A file or folder the program ships with (`relative` to the source tree's root:
// "configs/tutorial.json", "content"): from the working directory first when
// `working_directory_first`, then beside the executable (<exe dir>/../, as
// build/lanterne sees the tree) and in the installed layout
// (<exe dir>/../share/lanterne/). The first candidate when none exists, so
// that the error names a path the user knows.
std::string resource_path(const std::string& relative, bool working_directory_first);
// configs/tutorial.json, through resource_path.
std::string default_scene();
const OptionSpec& disable_option();

// One rendered frame, timed on the GPU (timer query) and on the CPU (until glFinish).
struct TimedFrame {
    FrameStats stats;
    double gpu_ms = -1.0;
    double cpu_ms = 0.0;
};
TimedFrame render_timed(Renderer& renderer, const gl::RenderTarget& target, const FrameView& view,
                        const RenderToggles& toggles, const gl::Query& timer);
FrameView view_at(const Camera& camera, double time, int width, int height);
// The reference leaves out the same parts of the equation as the toggles.
ReferenceOptions reference_options(const RenderToggles& toggles);
// Builds the engine on the current context; prints bad custom programs' errors.
std::unique_ptr<Renderer> build_renderer(const Scene& scene, const RenderSettings& settings);

// ---- progress ----

// --quiet, for the commands that show progress.
const OptionSpec& quiet_option();
// "capture: frame 3 of 10, 0:12 elapsed, about 0:28 left", redrawn in place on
// stderr. Shown only on a terminal and without --quiet: a log or a pipe gets the
// commands' status lines alone, which main() line-buffers so that a piped log
// shows each as it is printed.
class Progress {
  public:
    Progress(const std::string& command, int total, const Args& args);
    ~Progress() { clear(); }
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    // `done` of the total are finished; redraws the line.
    void show(int done);
    // Erases the line, so that a status line printed next starts on a clean line.
    void clear();

  private:
    std::string command_;
    int total_ = 0;
    bool shown_ = false, drawn_ = false;
    std::chrono::steady_clock::time_point start_;
};

// ---- golden images ----

struct ImagePair {
    std::string name;     // the stem, as the summary and the difference image name it
    std::string expected; // "" when there is no expected image
    std::string actual;   // "" when the expected image has no counterpart
};
struct CompareOptions {
    report::DiffLimits limits;
    std::filesystem::path difference_dir; // NAME_diff.png of each failing image
    std::string summary_path;             // the JSON summary
    std::string expected_label, actual_label;
};
// --max-diff and --max-fraction.
const OptionSpec& max_diff_option();
const OptionSpec& max_fraction_option();
// The limits from those options; false after printing what is wrong.
bool limits_from_args(const Args& args, const char* command, report::DiffLimits* limits);
// Compares each pair, prints a line per image, writes each failing image's
// difference (and removes a stale one of an image that now passes) and the
// summary. exit_ok within the limits, exit_failure beyond them or with an image
// missing on either side, exit_bad_input when an image cannot be read.
int compare_images(const std::vector<ImagePair>& pairs, const CompareOptions& options,
                   const char* command);

int run_check(const std::vector<std::string>& argv);
int run_schema(const std::vector<std::string>& argv);
int run_compare(const std::vector<std::string>& argv);
int run_merge_reports(const std::vector<std::string>& argv);
int run_capture(const std::vector<std::string>& argv);
int run_bench(const std::vector<std::string>& argv);
int run_play(const std::vector<std::string>& argv);
int run_reference(const std::vector<std::string>& argv);
// bench --scale, after bench parsed the shared options.
int run_scale_bench(const Args& args, int width, int height, const RenderToggles& toggles,
                    RenderSettings::LightVolumes light_volumes);

} // namespace lanterne::app
