// What the programs report, written in one place: frame statistics, error
// figures against the reference, bench statistics and the bench chart, as JSON
// (keys fixed: tests and scripts read them) and SVG. No GL: it reads the plain
// structs the renderer and the comparison return.
#pragma once

#include "base/files.h"
#include "frontend/frontend.h"
#include "reference/reference.h"
#include "scene/image.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace lanterne::report {

// ---- statistics ----

double median(std::vector<double> values);
// The `q` quantile of `values` (0.25: the first quartile), interpolated between the
// two nearest; 0 for none.
double quantile(std::vector<double> values, double q);
// "12.34" shaded per useful fragment, "inf" when none was useful but some shaded,
// "-" when none was shaded.
std::string shaded_per_useful(const FrameStats& work);

// passes, draws, triangles, fragments_shaded, fragments_useful, shadow_triangles,
// stencil_fragments, shadow_folds, shadow_overflows.
nlohmann::json work_json(const FrameStats& work);
// name, skipped, skip_reason, draws, triangles, fragments_shaded, fragments_useful, scissor,
// shadow_volumes, depth_fail_volumes, shadow_triangles, stencil_fragments, shadow_folds,
// shadow_overflows ([{"object", "depth"}]).
nlohmann::json light_json(const LightStats& light);
nlohmann::json programs_json(const std::vector<ProgramReport>& programs);

// ---- error figures ----

std::string black_mismatch_rule();
// Capture's "error" object: the figures null when the comparison is invalid, so
// that no number reads as a score.
nlohmann::json error_json(const ErrorReport& error);
// Errors of several frames of one setting as one: RMSE from the mean squared
// error, PSNR from it (100 only when every frame is identical), max and p99 the
// worst frame's, counts summed. Invalid when any frame is, with the first
// invalid frame's reason and time ("at t=1.250: ..."), and no figures then.
ErrorReport pool_errors(const std::vector<ErrorReport>& errors, const std::vector<double>& times);

// ---- capture ----

// A frame compared with the reference: the figures, and the heat map of the
// float render (a NaN shows there as full error where the 8-bit frame hides it).
struct FrameComparison {
    ErrorReport error;
    std::vector<std::uint8_t> heat_map; // RGBA8, top row first
};
// `pixels`: the frame as displayed (RGBA8); `unclamped`: a float render of it.
FrameComparison compare_frame(const std::vector<std::uint8_t>& pixels,
                              const std::vector<float>& unclamped, const ReferenceImage& reference);

// One frame of the capture report.
struct CapturedFrame {
    std::string file, name;
    double time = 0.0, gpu_ms = -1.0, cpu_ms = 0.0;
    FrameStats timed; // the timed render: passes, draws, triangles
    FrameStats work;  // the counting render: fragments and lights
};
// Lights of a frame listed in full by default (capture --report-lights N|all): a
// frame's entry holds the first of them in scene order under "lights", and, when
// there are more, the rest summed under "lights_not_listed" (lights_summary_json),
// so that an entry's size is bounded whatever the scene holds.
constexpr std::size_t kReportLightsDefault = 16;
constexpr std::size_t kReportLightsAll = static_cast<std::size_t>(-1);
nlohmann::json captured_frame_json(const CapturedFrame& frame,
                                   std::size_t listed_lights = kReportLightsDefault);
// The lights from `first` on, summed: count, skipped, skip_reasons ({reason: count}),
// draws, triangles, fragments_shaded, fragments_useful, light_volumes,
// shadow_volumes, depth_fail_volumes, shadow_triangles, stencil_fragments,
// shadow_folds, shadow_overflows (casters that may overflow, counted).
nlohmann::json lights_summary_json(const std::vector<LightStats>& lights, std::size_t first);
// Adds the comparison to a frame's entry: "error", the NaN and Inf counts of
// both images, the reference's seconds and the heat map's file.
void add_comparison(nlohmann::json& entry, const ErrorReport& error, double reference_seconds,
                    const std::string& heat_map_file);

// ---- bench ----

// One setting of `lanterne bench`, measured.
struct BenchRow {
    std::string tier;
    int attenuation_size = 0; // 0: computed in the program
    // bench --modes: "economy" or "naive" (--no-economy), and the row's own
    // mipmaps ("auto", "on", "off", as --mipmaps), with which its error is
    // measured too. Empty mode: a tier row, timed with mipmaps and compared without.
    std::string mode, mipmaps;
    int antialias = 1; // samples per pixel (RenderSettings::antialias, as the GL gave)
    std::vector<double> gpu_ms, wall_ms;
    std::vector<ErrorReport> errors;
    std::vector<double> error_times; // the scene time of each of `errors`
    FrameStats work;                 // counters of one frame

    std::string label() const; // "tutorial 64", "tutorial 64 aa4", "naive, mipmaps off"
    ErrorReport pooled() const { return pool_errors(errors, error_times); }
    // Error figures exist: frames were compared and every comparison is valid.
    bool measured() const;
};
// The row's figures, "label" first (as the table and pareto_json's "dominated_by"
// name it).
nlohmann::json bench_row_json(const BenchRow& row);

// Where a bench row stands on the Pareto front of error (pooled PSNR) against time
// (median wall ms). Row B dominates row A when B's median wall ms <= A's and B's PSNR
// >= A's, one of them strictly: two rows of equal ms and equal PSNR dominate neither
// the other. A row without a valid comparison (no frames compared, or one invalid)
// takes no part: neither dominated nor dominating. Of several dominators, "the"
// dominator is the fastest (the lowest median wall ms), then the closer to the
// reference (the higher PSNR), then the first in the rows' order.
// Wall times are noisy (5-15% between runs on a shared machine) and the error is
// not (the same frames, rendered the same): a dominated row says by how much, and
// `within_noise` when the dominator's median lies inside the row's middle half (its
// first to third quartile of wall ms), so that "dominated" there rests on the error
// alone and the time may as well be equal.
struct ParetoMark {
    bool compared = false; // a valid comparison: the row takes part
    bool dominated = false;
    std::size_t by = 0;        // the dominator's index, when dominated
    double time_ratio = 0.0;   // the dominator's median wall ms over the row's
    double psnr_gain = 0.0;    // the dominator's PSNR less the row's, dB
    bool within_noise = false; // the dominator's median inside the row's middle half
    bool front() const { return compared && !dominated; }
};
std::vector<ParetoMark> pareto_marks(const std::vector<const BenchRow*>& rows);
std::vector<ParetoMark> pareto_marks(const std::vector<BenchRow>& rows);
// The table's pareto column: "front", "dominated by fast (0.65x the time, +1.20 dB)",
// "(0.97x the time, within noise, +1.20 dB)" when so, "-" for a row not compared.
std::string pareto_text(const ParetoMark& mark, const std::vector<const BenchRow*>& rows);
// The row's JSON keys: "pareto" ("front", "dominated", null when not compared),
// "dominated_by" (the dominator's label or null), and for a dominated row
// "dominated_by_time_ratio", "dominated_by_psnr_gain_db" and "within_noise".
nlohmann::json pareto_json(const ParetoMark& mark, const std::vector<const BenchRow*>& rows);
// Error against time of the rows with a valid comparison, text escaped, so any scene
// name gives a valid document. The Pareto front (pareto_marks) filled and joined by
// a step line in order of time, the line bounding what the front dominates; the
// dominated rows hollow, their labels grey.
std::string bench_chart_svg(const std::vector<const BenchRow*>& rows, const std::string& title);
// Whether a GL_RENDERER string names a software rasterizer (Mesa's llvmpipe,
// softpipe and swrast, whose classic driver says "Software Rasterizer", Google's
// SwiftShader), any case: there a timer query times
// the CPU's rasterizing, and its milliseconds compare with no GPU's.
bool is_software_renderer(const std::string& renderer);

// A label of the chart: the point it names and its box (top left, width, height in
// SVG units; 12 px sans-serif text, kChartLabelCharWidth a character).
struct ChartLabel {
    double point_x = 0, point_y = 0;
    double x = 0, y = 0, width = 0, height = 0;
};
// Wider than the average character of a 12 px sans-serif font (about 6.6 px), so that
// a box holds its text whatever the viewer's font.
constexpr double kChartLabelCharWidth = 7.0, kChartLabelHeight = 15.0;
// Boxes for `texts` beside their `points` (x, y), no two overlapping: each to the
// right of its point and centred on it, then, in order of the points from the top,
// nudged down past the boxes already placed (up from `bottom` when it would pass it).
// bench_chart_svg draws a leader line to a label moved off its point.
std::vector<ChartLabel> layout_chart_labels(const std::vector<std::pair<double, double>>& points,
                                            const std::vector<std::string>& texts, double top,
                                            double bottom);
// Text safe inside SVG/XML elements and attribute values.
std::string xml_escape(const std::string& text);

// ---- golden images (lanterne compare, the golden tests) ----

// The channels a comparison reads. `lanterne compare` compares image files, whose
// alpha is part of what was written: all four. The golden tests compare rendered
// frames, whose alpha is whatever the blending of the light passes leaves there and
// is never displayed: color only.
enum class Channels { Rgb = 3, Rgba = 4 };

// The figures of two RGBA8 pixel arrays of one size, over the pixels `mask` keeps
// (every pixel without one).
struct PixelFigures {
    std::size_t pixels = 0;         // pixels compared
    int max_diff = 0;               // largest channel difference, in levels
    double mean_diff = 0.0;         // mean channel difference over the channels read
    std::size_t pixels_beyond = 0;  // pixels with a channel differing by more than `beyond`
    std::size_t pixels_changed = 0; // pixels with any channel differing
    double fraction_beyond = 0.0;
};
// The one comparison of images: `lanterne compare` (through diff_images) and the
// golden tests both measure with it. `pixel_max`, when given, receives each pixel's
// largest channel difference (0 outside the mask).
PixelFigures compare_pixels(const std::vector<std::uint8_t>& expected,
                            const std::vector<std::uint8_t>& actual, Channels channels, int beyond,
                            const std::vector<bool>* mask = nullptr,
                            std::vector<int>* pixel_max = nullptr);

// Filament renderdiff-style limits: a pixel fails when any channel differs by
// more than `max_diff` levels (of 255); the image fails when more than
// `max_fraction` of its pixels fail. The defaults ask for identical images.
struct DiffLimits {
    int max_diff = 0;
    double max_fraction = 0.0;
};

struct ImageDiff {
    bool comparable = false; // false: the sizes differ, `reason` says how
    std::string reason;
    int max_diff = 0;       // largest channel difference, in levels
    double mean_diff = 0.0; // mean channel difference over all channels, in levels
    std::size_t pixels = 0, pixels_beyond = 0;
    double fraction_beyond = 0.0;
    bool within = false;                  // comparable and within the limits
    std::vector<std::uint8_t> difference; // RGBA8, the expected image's size
};
// The difference image shows the expected image dimmed, each differing pixel
// brightened by its difference (amplified so one level shows) and each pixel
// beyond `max_diff` in pure red, so where and how much stand out together.
// Through compare_pixels, over `channels`: all four for `lanterne compare`.
ImageDiff diff_images(const Image& expected, const Image& actual, const DiffLimits& limits,
                      Channels channels = Channels::Rgba);
// One image's entry of the summary: name, status ("pass", "fail", "missing",
// "unexpected", "size mismatch"), the figures and the difference image's file.
nlohmann::json image_diff_json(const std::string& name, const ImageDiff& diff,
                               const std::string& difference_file);

// ---- shards (capture --frames A-B, lanterne merge-reports) ----

// Reads a report with the limits of a scene (base/limits.h): a regular file of at most
// kMaxJsonBytes, opened without blocking, nested at most kMaxJsonDepth deep (checked
// before parsing: 100,000 levels would overflow the stack of the copy, 30,000 make a
// 1.8 GB dump). False with `error` ("PATH: cannot read: is a FIFO ...",
// "PATH:1:267: invalid JSON: nested deeper than 256 arrays and objects").
bool read_report(const std::string& path, nlohmann::json* report, std::string* error);

// The keys of a capture report that measure time: they differ between any two
// runs, so a merge can leave them out to compare runs byte for byte.
const std::vector<std::string>& timing_keys();
// Joins capture reports of parts of one frame list into the report of the
// whole: each frame entry carries its "index" in the whole list and the header
// "frames_total"; every key but "frames" must agree across the parts (the same
// scene, renderer, settings and programs), and the parts must hold every index
// of the whole exactly once. Frames come out in index order, so the result
// depends only on the frame entries and not on how the list was split.
// `without_timing` drops timing_keys() from every frame. False with `error`
// naming the report and the key at fault.
bool merge_capture_reports(const std::vector<std::string>& names,
                           const std::vector<nlohmann::json>& reports, bool without_timing,
                           nlohmann::json* merged, std::string* error);

// ---- files ----

// The capture report as it grows (capture --report): every key of `header`, then
// "frames", one entry per line, written as each frame is finished; the file is a
// valid JSON object after every frame (GrowingFile), at a cost of the entry's
// size, and a killed capture leaves the report of the frames it finished.
class CaptureReport {
  public:
    bool open(const std::string& path, const nlohmann::json& header, std::string* error);
    bool add_frame(const nlohmann::json& entry, std::string* error);
    bool close(std::string* error) { return file_.close(error); }
    std::size_t frames() const { return frames_; }
    GrowingFile& file() { return file_; }

    // The texts it writes: the head (the header's keys and "frames": [), an entry
    // (after `frames_before` others) and the tail.
    static std::string head_text(const nlohmann::json& header);
    static std::string entry_text(const nlohmann::json& entry, std::size_t frames_before);
    static const std::string& tail_text();

  private:
    GrowingFile file_;
    std::size_t frames_ = 0;
};

// The JSON as the reports write it (two-space indent, a final newline), atomically;
// by default to a path the user named (base/files.h: a FIFO or device written in place).
bool write_json(const std::string& path, const nlohmann::json& json, std::string* error,
                OutputName name = OutputName::Named);

// The player's status block: the numbers the title bar shows, for the setups
// (tiling, full screen) that hide the title.
struct PlayerStatus {
    double fps = 0.0, frame_ms = 0.0;
    int passes = 0, draws = 0;
    Quality quality = Quality::Fast;
    RenderToggles toggles;
    bool paused = false;
    double time_scale = 1.0, scene_time = 0.0;
    double speed = 0.0; // flying speed, scene units per second
};
// One line each: frame, tier and time, then the toggles (those off and the debug
// views on). Context-free, so the unit tests read it.
std::vector<std::string> status_lines(const PlayerStatus& status);

} // namespace lanterne::report
