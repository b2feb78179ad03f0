// lanterne bench --scale: how frame time grows with the number of lights in a
// large generated hall, with and without the economy, side by side in one run.
#include "app.h"
#include "hall.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace lanterne::app {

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

std::vector<int> parse_counts(const std::string& text) {
    std::vector<int> out;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, ',')) {
        double v = 0;
        if (!parse_double(part, &v) || v < 1 || v > hall_max_lights || v != std::floor(v))
            return {};
        out.push_back(int(v));
    }
    return out;
}

std::string ratio(const FrameStats& w) {
    char text[32];
    if (w.fragments_useful == 0)
        std::snprintf(text, sizeof text, "%s", w.fragments_shaded ? "inf" : "-");
    else
        std::snprintf(text, sizeof text, "%.2f",
                      double(w.fragments_shaded) / double(w.fragments_useful));
    return text;
}

} // namespace

int run_scale_bench(const Args& args, int width, int height, const RenderToggles& toggles) {
    double objects = 1000, relief = 1000000, frames_d = 3, warmup_d = 1;
    auto whole = [](double v, double lo, double hi) {
        return v == std::floor(v) && v >= lo && v <= hi;
    };
    if (!parse_double(args.value("--objects", "1000"), &objects) ||
        !whole(objects, 0, hall_max_objects) ||
        !parse_double(args.value("--relief", "1000000"), &relief) ||
        !whole(relief, 0, hall_max_big_mesh_triangles) ||
        !parse_double(args.value("--frames", "3"), &frames_d) || !whole(frames_d, 1, 100000) ||
        !parse_double(args.value("--warmup", "1"), &warmup_d) || !whole(warmup_d, 0, 100000)) {
        std::fprintf(stderr,
                     "lanterne bench --scale: --objects (0 to 1000), --relief, --frames and "
                     "--warmup take whole numbers\n");
        return exit_bad_input;
    }
    std::vector<int> counts = parse_counts(args.value("--lights", "1,4,16,64,256"));
    if (counts.empty()) {
        std::fprintf(stderr, "lanterne bench --scale: --lights takes counts from 1 to 256, such as "
                             "1,4,16,64,256\n");
        return exit_bad_input;
    }
    HallOptions options;
    options.objects = int(objects);
    options.lights = *std::max_element(counts.begin(), counts.end());
    options.big_mesh_triangles = int(relief);
    options.content_dir = std::string(LANTERNE_SOURCE_DIR) + "/content";
    Diagnostics diag;
    auto built = std::chrono::steady_clock::now();
    Scene scene = make_hall(options, diag);
    if (!diag.empty()) {
        std::fputs(diag.to_string().c_str(), stderr);
        return exit_bad_input;
    }
    double build_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - built).count();
    std::uint64_t triangles = 0;
    for (const Object& o : scene.objects)
        triangles += scene.meshes[std::size_t(o.mesh)].triangle_count();
    const std::vector<Light> all_lights = scene.lights;

    Window window;
    if (int status = open_offscreen_context(window); status != exit_ok)
        return status;
    std::vector<Mode> modes(3);
    modes[0].name = "economy";
    modes[1].name = "no clusters";
    modes[1].settings.cull_clusters = false;
    modes[2].name = "naive";
    modes[2].settings.economy = false;
    for (Mode& m : modes) {
        m.renderer = build_renderer(scene, m.settings);
        if (!m.renderer)
            return exit_failure;
    }
    gl::RenderTarget target;
    std::string error;
    if (!target.create(width, height, GL_RGBA8, &error)) {
        std::fprintf(stderr, "lanterne bench: %s\n", error.c_str());
        return exit_missing_gl;
    }
    gl::Query timer = gl::make_query();
    const int frames = int(frames_d), warmup = int(warmup_d);

    std::printf("scene     generated hall: %zu objects (%d on the grid), %llu triangles, up to %d "
                "lights of radius 2.3-2.7 m (built in %.1f s)\n",
                scene.objects.size(), options.objects, static_cast<unsigned long long>(triangles),
                options.lights, build_s);
    std::printf(
        "renderer  %s (%s)\nsize      %dx%d, %d timed frames per cell, modes interleaved\n\n",
        gl::renderer_string().c_str(), gl::version_string().c_str(), width, height, frames);
    std::printf("%6s | %10s %8s %8s | %10s %8s | %10s %8s %8s | %7s %7s\n", "lights", "economy ms",
                "draws", "shaded/", "no-cluster", "shaded/", "naive ms", "draws", "shaded/",
                "growth", "growth");
    std::printf("%6s | %10s %8s %8s | %10s %8s | %10s %8s %8s | %7s %7s\n", "", "(wall)", "",
                "useful", "ms", "useful", "(wall)", "", "useful", "economy", "naive");
    nlohmann::json rows = nlohmann::json::array();
    double first_economy = 0, first_naive = 0;
    for (int count : counts) {
        scene.lights.assign(all_lights.begin(), all_lights.begin() + count);
        std::vector<std::vector<double>> wall(modes.size()), gpu(modes.size());
        for (int i = -warmup; i < frames; ++i) {
            double time = 10.0 * std::max(i, 0) / frames;
            FrameView view = view_at(scene.camera, time, width, height);
            for (std::size_t m = 0; m < modes.size(); ++m) {
                TimedFrame t = render_timed(*modes[m].renderer, target, view, toggles, timer);
                if (i >= 0) {
                    wall[m].push_back(t.cpu_ms);
                    gpu[m].push_back(t.gpu_ms);
                }
            }
        }
        std::vector<Cell> cells(modes.size());
        for (std::size_t m = 0; m < modes.size(); ++m) {
            FrameView view = view_at(scene.camera, 0.0, width, height);
            view.count_fragments = true;
            target.bind();
            cells[m].work = modes[m].renderer->render(view, toggles);
            cells[m].wall_ms = median(wall[m]);
            cells[m].gpu_ms = median(gpu[m]);
        }
        if (count == counts.front()) {
            first_economy = cells[0].wall_ms;
            first_naive = cells[2].wall_ms;
        }
        std::printf("%6d | %10.1f %8d %8s | %10.1f %8s | %10.1f %8d %8s | %6.2fx %6.2fx\n", count,
                    cells[0].wall_ms, cells[0].work.draws, ratio(cells[0].work).c_str(),
                    cells[1].wall_ms, ratio(cells[1].work).c_str(), cells[2].wall_ms,
                    cells[2].work.draws, ratio(cells[2].work).c_str(),
                    cells[0].wall_ms / first_economy, cells[2].wall_ms / first_naive);
        std::fflush(stdout);
        nlohmann::json row = {{"lights", count}};
        for (std::size_t m = 0; m < modes.size(); ++m)
            row[modes[m].name] = {{"wall_ms", cells[m].wall_ms},
                                  {"gpu_ms", cells[m].gpu_ms},
                                  {"passes", cells[m].work.passes},
                                  {"draws", cells[m].work.draws},
                                  {"triangles", cells[m].work.triangles},
                                  {"fragments_shaded", cells[m].work.fragments_shaded},
                                  {"fragments_useful", cells[m].work.fragments_useful}};
        rows.push_back(row);
    }
    std::printf(
        "\ngrowth: wall time relative to the first row. shaded/useful: fragments the light\n"
        "passes shaded per fragment a light actually reached and faced (1.00 is ideal).\n"
        "no-cluster: the economy without per-light culling of triangle clusters.\n");
    if (args.has("--json")) {
        nlohmann::json report = {{"scene", "generated hall"},
                                 {"objects", scene.objects.size()},
                                 {"triangles", triangles},
                                 {"renderer", gl::renderer_string()},
                                 {"size", {width, height}},
                                 {"frames", frames},
                                 {"rows", rows}};
        std::string path = args.value("--json", "");
        std::ofstream out(path + ".tmp");
        out << report.dump(2) << "\n";
        out.close();
        if (!out || std::rename((path + ".tmp").c_str(), path.c_str()) != 0) {
            std::fprintf(stderr, "lanterne bench: cannot write %s\n", path.c_str());
            return exit_failure;
        }
    }
    return exit_ok;
}

} // namespace lanterne::app
