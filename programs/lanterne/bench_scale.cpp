// lanterne bench --scale: how frame time grows with the number of lights in a
// large generated hall, with and without the economy, side by side in one run.
#include "bench.h"
#include "frame_timing.h"
#include "resources.h"
#include "say.h"

#include "content/content.h"

#include "backend/backend.h"
#include "renderer/renderer.h"
#include "report/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

namespace lanterne::app {

using content::hall_fixed_object_count;
using content::hall_max_big_mesh_triangles;
using content::hall_max_lights;
using content::hall_max_objects;
using content::HallOptions;
using content::make_hall;

namespace {

struct Mode {
    const char* name;
    RenderSettings settings;
    std::unique_ptr<Renderer> renderer;
};

struct Cell {
    double wall_ms = 0.0, gpu_ms = 0.0;
    FrameStats work;
};

struct ScaleBench {
    int width = 1280, height = 720;
    int frames = 3, warmup = 1;
    std::vector<int> counts; // light counts, one row each
    RenderToggles toggles;
};

std::vector<int> parse_counts(const std::string& text) {
    std::vector<int> out;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, ',')) {
        int count = 0;
        if (!parse_whole(part, 1, hall_max_lights, &count))
            return {};
        out.push_back(count);
    }
    return out;
}

int read_options(const Args& args, ScaleBench& b, HallOptions& options) {
    options.objects = 1000;
    options.big_mesh_triangles = 1000000;
    if (!whole_option(args, "--objects", 0, hall_max_objects, &options.objects) ||
        !whole_option(args, "--relief", 0, hall_max_big_mesh_triangles,
                      &options.big_mesh_triangles) ||
        !whole_option(args, "--frames", 1, 100000, &b.frames) ||
        !whole_option(args, "--warmup", 0, 100000, &b.warmup)) {
        say(stderr, "lanterne bench --scale: --objects (0 to 1000), --relief, --frames and "
                    "--warmup take whole numbers\n");
        return exit_bad_input;
    }
    b.counts = parse_counts(args.value("--lights", "1,4,16,64,256"));
    if (b.counts.empty()) {
        say(stderr, "lanterne bench --scale: --lights takes counts from 1 to 256, such as "
                    "1,4,16,64,256\n");
        return exit_bad_input;
    }
    options.lights = *std::max_element(b.counts.begin(), b.counts.end());
    options.content_dir = resource_path("content", false);
    return exit_ok;
}

// The hall, and the seconds it took; `built` false after printing its errors.
Scene build_hall(const HallOptions& options, double* seconds, bool* built) {
    Diagnostics diag;
    auto start = std::chrono::steady_clock::now();
    Scene scene = make_hall(options, diag);
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    *built = diag.empty();
    if (!*built)
        say_text(stderr, diag.to_string().c_str());
    return scene;
}

// With the economy, without cluster culling, without any economy, and with the
// economy but no light volume (the scissor alone).
bool build_modes(const Scene& scene, RenderSettings::LightVolumes light_volumes,
                 std::vector<Mode>& modes) {
    modes.resize(4);
    for (Mode& m : modes)
        m.settings.light_volumes = light_volumes;
    modes[0].name = "economy";
    modes[1].name = "no clusters";
    modes[1].settings.cull_clusters = false;
    modes[2].name = "naive";
    modes[2].settings.economy = false;
    modes[3].name = "scissor only";
    modes[3].settings.light_volumes = RenderSettings::LightVolumes::Off;
    for (Mode& m : modes)
        if (!(m.renderer = build_renderer(scene, m.settings)))
            return false;
    return true;
}

// Median times of each mode, frames interleaved, and the counters of one frame.
std::vector<Cell> measure(const ScaleBench& b, const Scene& scene, std::vector<Mode>& modes,
                          const gl::RenderTarget& target, const gl::Query& timer) {
    std::vector<std::vector<double>> wall(modes.size()), gpu(modes.size());
    for (int i = -b.warmup; i < b.frames; ++i) {
        FrameView view = view_at(scene.camera, 10.0 * std::max(i, 0) / b.frames, b.width, b.height);
        for (std::size_t m = 0; m < modes.size(); ++m) {
            TimedFrame t = render_timed(*modes[m].renderer, target, view, b.toggles, timer);
            if (i >= 0) {
                wall[m].push_back(t.cpu_ms);
                gpu[m].push_back(t.gpu_ms);
            }
        }
    }
    std::vector<Cell> cells(modes.size());
    for (std::size_t m = 0; m < modes.size(); ++m) {
        FrameView view = view_at(scene.camera, 0.0, b.width, b.height);
        view.count_fragments = true;
        target.bind();
        cells[m].work = modes[m].renderer->render(view, b.toggles);
        cells[m].wall_ms = report::median(wall[m]);
        cells[m].gpu_ms = report::median(gpu[m]);
    }
    return cells;
}

void print_header(const ScaleBench& b, const Scene& scene, const HallOptions& options,
                  std::uint64_t triangles, double build_s, const std::string& gl_context) {
    say(stdout,
        "scene     generated hall: %zu objects (%d on the grid), %llu triangles, up to %d "
        "lights of radius 2.3-2.7 m (built in %.1f s)\n",
        scene.objects.size(), options.objects, static_cast<unsigned long long>(triangles),
        options.lights, build_s);
    say(stdout,
        "renderer  %s (%s), %s\nsize      %dx%d, %d timed frames per cell, modes interleaved\n\n",
        gl::renderer_string().c_str(), gl::version_string().c_str(), gl_context.c_str(), b.width,
        b.height, b.frames);
    say(stdout, "%6s | %10s %8s %8s | %10s %8s | %10s %8s | %10s %8s %8s | %7s %7s\n", "lights",
        "economy ms", "draws", "shaded/", "scissor", "shaded/", "no-cluster", "shaded/", "naive ms",
        "draws", "shaded/", "growth", "growth");
    say(stdout, "%6s | %10s %8s %8s | %10s %8s | %10s %8s | %10s %8s %8s | %7s %7s\n", "", "(wall)",
        "", "useful", "only ms", "useful", "ms", "useful", "(wall)", "", "useful", "economy",
        "naive");
}

// Prints the row of `count` lights and returns its JSON.
nlohmann::json report_row(int count, const std::vector<Mode>& modes, const std::vector<Cell>& cells,
                          const std::vector<Cell>& first) {
    say(stdout, "%6d | %10.1f %8d %8s | %10.1f %8s | %10.1f %8s | %10.1f %8d %8s | %6.2fx %6.2fx\n",
        count, cells[0].wall_ms, cells[0].work.draws,
        report::shaded_per_useful(cells[0].work).c_str(), cells[3].wall_ms,
        report::shaded_per_useful(cells[3].work).c_str(), cells[1].wall_ms,
        report::shaded_per_useful(cells[1].work).c_str(), cells[2].wall_ms, cells[2].work.draws,
        report::shaded_per_useful(cells[2].work).c_str(), cells[0].wall_ms / first[0].wall_ms,
        cells[2].wall_ms / first[2].wall_ms);
    std::fflush(stdout);
    nlohmann::json row = {{"lights", count}};
    for (std::size_t m = 0; m < modes.size(); ++m) {
        row[modes[m].name] = report::work_json(cells[m].work);
        row[modes[m].name]["wall_ms"] = cells[m].wall_ms;
        row[modes[m].name]["gpu_ms"] = cells[m].gpu_ms;
    }
    return row;
}

} // namespace

int run_scale_bench(Prologue& p, int width, int height,
                    RenderSettings::LightVolumes light_volumes) {
    ScaleBench b;
    b.width = width;
    b.height = height;
    b.toggles = p.toggles;
    HallOptions options;
    if (read_options(p.args, b, options) != exit_ok)
        return exit_bad_input;
    double build_s = 0.0;
    bool built = false;
    Scene scene = build_hall(options, &build_s, &built);
    if (!built)
        return exit_bad_input;
    std::uint64_t triangles = 0;
    for (const Object& o : scene.objects)
        triangles += scene.meshes[std::size_t(o.mesh)].triangle_count();
    const std::vector<Light> all_lights = scene.lights;

    if (!p.open_context())
        return p.status;
    std::vector<Mode> modes;
    if (!build_modes(scene, light_volumes, modes))
        return exit_failure;
    gl::RenderTarget target;
    std::string error;
    if (!target.create(width, height, GL_RGBA8, &error)) {
        say(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    gl::Query timer = gl::make_query();
    print_header(b, scene, options, triangles, build_s, p.context.kind);
    nlohmann::json rows = nlohmann::json::array();
    std::vector<Cell> first;
    for (int count : b.counts) {
        scene.lights.assign(all_lights.begin(), all_lights.begin() + count);
        std::vector<Cell> cells = measure(b, scene, modes, target, timer);
        if (first.empty())
            first = cells;
        rows.push_back(report_row(count, modes, cells, first));
    }
    say(stdout,
        "\ngrowth: wall time relative to the first row. shaded/useful: fragments the light\n"
        "passes shaded per fragment a light actually reached and faced (1.00 is ideal).\n"
        "scissor only: the economy without stencil light volumes. no-cluster: the economy\n"
        "without per-light culling of triangle clusters.\n");
    nlohmann::json report = {{"scene", "generated hall"},    {"objects", scene.objects.size()},
                             {"triangles", triangles},       {"renderer", gl::renderer_string()},
                             {"gl_context", p.context.kind}, {"size", {width, height}},
                             {"frames", b.frames},           {"rows", rows}};
    if (p.args.has("--json") && !report::write_json(p.args.value("--json", ""), report, &error)) {
        say(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_failure;
    }
    return exit_ok;
}

} // namespace lanterne::app
