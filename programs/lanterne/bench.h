// lanterne bench: what the files of the command share. bench.cpp measures,
// bench_table.cpp prints the table and writes it out, bench_scale.cpp is --scale.
#pragma once

#include "prologue.h"

#include "backend/backend.h"
#include "frontend/frontend.h"
#include "renderer/renderer.h"
#include "report/report.h"

#include <memory>
#include <vector>

namespace lanterne::app {

// The options of the run; the scene, toggles and context are the prologue's.
struct Bench : Prologue {
    Bench() : Prologue("bench") {}
    int width = 1280, height = 720;
    int frames = 30, warmup = 3, error_frames = 3;
    bool modes = false;
    std::vector<int> antialias{2, 4, 8}; // the multisampled rows (--antialias N: N alone)
    RenderSettings::LightVolumes light_volumes = RenderSettings::LightVolumes::Auto;
    RenderSettings::ReversedDepth reversed_depth = RenderSettings::ReversedDepth::Auto;
};

// One setting: its renderers and what was measured of it.
struct Setting {
    RenderSettings settings;
    std::unique_ptr<Renderer> timed;      // mipmapped, as played
    std::unique_ptr<Renderer> comparable; // without mipmaps, as the reference samples
    report::BenchRow row;
    // --modes compares filterings too, so each row is compared as it is timed.
    Renderer& compared() { return comparable ? *comparable : *timed; }
};

// Every tier and every attenuation size of the tutorial tier, then the antialiased
// rows; false when a renderer could not be built.
bool build_settings(const Scene& scene, const Bench& b, std::vector<Setting>& settings);
// --modes: the scene's own tier with the economy in each --mipmaps setting and
// without it (naive), with and without mipmaps; the last is the tutorial's pipeline.
bool build_mode_settings(const Scene& scene, const Bench& b, std::vector<Setting>& settings);
// The table; false when a comparison is invalid (named on stderr).
bool print_rows(const std::vector<Setting>& settings);
// The --modes table; false when a comparison is invalid (named on stderr).
bool print_mode_rows(const std::vector<Setting>& settings);
// The lines above the table: the space the error is measured in, and on a software
// rasterizer that its gpu ms are no GPU's.
void print_notes(const Scene& scene);
// The lines under the table: black mismatches, the work of a frame, the legend.
void print_summary(const Bench& b, const std::vector<Setting>& settings);
// --json and --chart are neither a file of the scene nor each other; false after
// saying so.
bool bench_outputs_clear(Bench& b);
// --json and --chart.
int write_outputs(const Bench& b, const std::vector<Setting>& settings);

// bench --scale, after bench parsed the shared options.
int run_scale_bench(Prologue& p, int width, int height, RenderSettings::LightVolumes light_volumes);

} // namespace lanterne::app
