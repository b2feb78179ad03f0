#include "capture.h"
#include "image_comparison.h"
#include "options.h"
#include "progress.h"
#include "say.h"

#include "base/files.h"

#include <cstdio>
#include <set>

namespace lanterne::app {

namespace fs = std::filesystem;

const CommandSpec& capture_spec() {
    static const CommandSpec spec{
        "capture",
        "SCENE",
        "Renders the scene off-screen (a framebuffer object) at the given scene times and\n"
        "writes one PNG per frame, each written atomically. Without --script or --time,\n"
        "renders time 0. The report (JSON) gives per frame its index, file, time, gpu_ms,\n"
        "cpu_ms, passes, draws and triangles, its first lights in full and the rest summed,\n"
        "and each program's native instruction count; each frame is appended as it is\n"
        "finished, the file a whole JSON document after every frame, so an interrupted\n"
        "capture leaves the report of the frames it finished. --frames renders part of the list "
        "with the\n"
        "names and report entries of the whole run (merge-reports joins the parts).\n"
        "--expect compares each frame with DIR/NAME.png as `lanterne compare` does and\n"
        "exits 1 when one is beyond the limits.\n" +
            std::string(offscreen_context_help()),
        1,
        1,
        {{"--script", true, false, "capture script: {\"size\": [w, h], \"frames\": [...]}"},
         {"--time", true, true, "a scene time in seconds (repeatable)"},
         {"--frames", true, false,
          "A-B or N: only frames A to B (from 0, both included), or frame N alone, of the\n"
          "                          script's, then the --time values' list"},
         {"--size", true, false, "WxH (default: the script's, else 640x480)"},
         {"--out", true, false, "output directory (default: out)"},
         {"--report", true, false, "write the JSON report to FILE"},
         {"--report-lights", true, false,
          "N or all: lights listed in full per frame in the report (default " +
              std::to_string(report::kReportLightsDefault) +
              "),\n"
              "                          the rest summed in \"lights_not_listed\""},
         quality_option(),
         attenuation_size_option(),
         antialias_option(),
         mipmaps_option(),
         light_volumes_option(),
         reversed_depth_option(),
         {"--no-economy", false, false,
          "draw every light on every object over the whole screen with the full program\n"
          "                          (the tutorial's naive cost, to measure what the economy "
          "saves)"},
         {"--reference", false, false,
          "compare each frame with the CPU reference: error figures in the report and a\n"
          "                          heat map NAME_error.png (textures sampled without mipmaps, as "
          "the reference does);\n"
          "                          exits 1 when a comparison is invalid (NaN or Inf in either "
          "image)"},
         {"--keep-reference", false, false,
          "with --reference: also write the reference image NAME_reference.png"},
         disable_option(),
         {"--expect", true, false,
          "folder of expected images: compare each frame, differences in OUT/diff/"},
         max_diff_option(),
         max_fraction_option(),
         confine_option(),
         background_option(),
         max_image_pixels_option(),
         max_total_image_pixels_option(),
         quiet_option()}};
    return spec;
}

void capture_error(const std::string& message) {
    say(stderr, "lanterne capture: %s\n", message.c_str());
}

namespace {

// The script's frames, then one per --time.
int read_frames(const Args& args, Capture& c) {
    if (args.has("--script")) {
        Diagnostics diag;
        c.script =
            parse_capture_script(args.value("--script", ""), c.scene.camera, diag, c.load_options);
        if (!diag.empty()) {
            say_text(stderr, diag.to_string().c_str());
            return exit_bad_input;
        }
    }
    for (const std::string& time : args.all("--time")) {
        CaptureFrame frame;
        if (!parse_double(time, &frame.time)) {
            capture_error("--time: \"" + time + "\" is not a number of seconds");
            return exit_bad_input;
        }
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04zu", c.script.frames.size());
        frame.name = name;
        c.script.frames.push_back(frame);
    }
    if (c.script.frames.size() > kMaxCaptureFrames) {
        capture_error("--time: " + std::to_string(c.script.frames.size()) +
                      " frames in all (the script's and --time's), more than the limit of " +
                      std::to_string(kMaxCaptureFrames));
        return exit_bad_input;
    }
    if (c.script.frames.empty())
        c.script.frames.push_back({0.0, "frame_0000", false, {}});
    c.frames_total = c.script.frames.size();
    if (args.has("--frames")) {
        const std::string range = args.value("--frames", "");
        // "A-B", or "N" for the one frame N (as "N-N").
        const std::size_t dash = range.find('-', 1);
        const std::string first_text = range.substr(0, dash);
        const std::string last_text =
            dash == std::string::npos ? first_text : range.substr(dash + 1);
        const double last = double(c.frames_total - 1);
        int first = 0, last_frame = 0;
        if (!parse_whole(first_text, 0, last, &first) ||
            !parse_whole(last_text, first, last, &last_frame)) {
            capture_error("--frames: expected N or A-B with 0 <= A <= B <= " +
                          std::to_string(c.frames_total - 1) + " (frames counted from 0 of the " +
                          std::to_string(c.frames_total) + " in the list), got \"" + range + "\"");
            return exit_bad_input;
        }
        c.first_index = std::size_t(first);
        c.script.frames = std::vector<CaptureFrame>(c.script.frames.begin() + first,
                                                    c.script.frames.begin() + last_frame + 1);
    }
    return size_from_args(args, "capture", &c.script.width, &c.script.height) ? exit_ok
                                                                              : exit_bad_input;
}

// Frame "a" has its heat map in a_error.png (and its reference image in
// a_reference.png with --keep-reference): a frame named "a_error" would be
// overwritten by it (or overwrite it). Refused before anything is rendered, so
// that the person renames the frame rather than finding one output missing.
int check_heat_map_names(const CaptureScript& script, bool keep_reference) {
    std::set<std::string> names;
    for (const CaptureFrame& frame : script.frames)
        names.insert(frame.name);
    for (const CaptureFrame& frame : script.frames)
        for (const char* suffix : {"_error", "_reference"}) {
            if (!keep_reference && std::string(suffix) == "_reference")
                continue;
            const std::string what =
                std::string(suffix) == "_error" ? "heat map " : "reference image ";
            if (names.count(frame.name + suffix)) {
                capture_error("--reference: frame \"" + frame.name + suffix +
                              "\" has the name of frame \"" + frame.name + "\"'s " + what +
                              frame.name + suffix + ".png: rename one of the two frames");
                return exit_bad_input;
            }
        }
    return exit_ok;
}

// --report-lights N|all, checked before the scene is loaded.
int read_report_lights(const Args& args, Capture& c) {
    if (!args.has("--report-lights"))
        return exit_ok;
    const std::string value = args.value("--report-lights", "");
    int lights = 0;
    if (!args.has("--report")) {
        capture_error("--report-lights goes with --report");
        return exit_bad_input;
    }
    if (value == "all") {
        c.report_lights = report::kReportLightsAll;
    } else if (parse_whole(value, 0, double(kMaxLights), &lights)) {
        c.report_lights = static_cast<std::size_t>(lights);
    } else {
        capture_error("--report-lights: expected a whole number from 0 to " +
                      std::to_string(kMaxLights) + ", or all");
        return exit_bad_input;
    }
    return exit_ok;
}

// No output of the capture may be an input of it (the scene, its files, the script,
// an expected image) or another of its outputs (--report over a frame): refused
// before anything is rendered, so nothing is overwritten.
bool outputs_clear(Capture& c) {
    const fs::path out = c.args.value("--out", "out");
    RunFiles files;
    c.add_scene_inputs(files);
    if (c.args.has("--script"))
        files.input(c.args.value("--script", ""), "the capture script");
    for (const CaptureFrame& frame : c.script.frames)
        if (!c.expect_dir.empty())
            files.input((fs::path(c.expect_dir) / (frame.name + ".png")).string(),
                        "the expected image");
    for (const CaptureFrame& frame : c.script.frames) {
        const std::string quoted = "\"" + frame.name + "\"";
        files.output((out / (frame.name + ".png")).string(), "frame " + quoted);
        if (c.with_reference)
            files.output((out / (frame.name + "_error.png")).string(),
                         "the heat map of frame " + quoted);
        if (c.keep_reference)
            files.output((out / (frame.name + "_reference.png")).string(),
                         "the reference image of frame " + quoted);
        if (!c.expect_dir.empty())
            files.output((out / "diff" / (frame.name + "_diff.png")).string(),
                         "the difference image of frame " + quoted);
    }
    if (!c.expect_dir.empty())
        files.output((out / "diff" / "compare.json").string(), "the comparison summary");
    if (c.args.has("--report"))
        files.output(c.args.value("--report", ""), "--report");
    return c.outputs_clear(files);
}

} // namespace

int prepare(Capture& c) {
    const Args& args = c.args;
    if (int status = read_report_lights(args, c); status != exit_ok)
        return status;
    if (!c.read_toggles() || !c.load_scene(args.positional[0]) || !c.read_settings())
        return c.status;
    c.settings.economy = !args.has("--no-economy");
    c.with_reference = args.has("--reference");
    c.keep_reference = args.has("--keep-reference");
    if (c.keep_reference && !c.with_reference) {
        capture_error("--keep-reference goes with --reference");
        return exit_bad_input;
    }
    if (args.has("--expect")) {
        c.expect_dir = args.value("--expect", "");
        if (!fs::is_directory(c.expect_dir)) {
            capture_error("--expect: no folder " + c.expect_dir);
            return exit_bad_input;
        }
    } else if (args.has("--max-diff") || args.has("--max-fraction")) {
        capture_error("--max-diff and --max-fraction go with --expect");
        return exit_bad_input;
    }
    if (!limits_from_args(args, "capture", &c.limits))
        return exit_bad_input;
    if (c.with_reference)
        c.settings.mipmaps = false; // so the error measures the lighting, not filtering
    if (int status = read_frames(args, c); status != exit_ok)
        return status;
    if (c.with_reference && check_heat_map_names(c.script, c.keep_reference) != exit_ok)
        return exit_bad_input;
    return outputs_clear(c) ? exit_ok : c.status;
}

// A report that cannot be written is found out before any frame is rendered,
// once the output folder exists: the report may go inside it.
int prepare_outputs(Capture& c) {
    const Args& args = c.args;
    c.out_dir = args.value("--out", "out");
    std::error_code ec;
    fs::create_directories(c.out_dir, ec);
    if (ec) {
        capture_error("cannot create " + c.out_dir.string() + ": " + ec.message());
        return exit_failure;
    }
    if (args.has("--report")) {
        const std::string report = args.value("--report", "");
        fs::path dir = fs::path(report).parent_path();
        if (!dir.empty() && !fs::is_directory(dir)) {
            capture_error("--report: no directory " + dir.string());
            return exit_bad_input;
        }
        std::string error;
        if (!check_writable(report, &error, OutputName::Named)) {
            capture_error(error);
            return exit_failure;
        }
    }
    return exit_ok;
}

} // namespace lanterne::app
