// The report module: JSON of statistics and error figures, pooled errors, the
// bench chart and its escaping.
#include "report/report.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace lanterne {
namespace {

ErrorReport figures(double rmse, double psnr, double max_abs, double p99) {
    ErrorReport e;
    e.rmse = rmse;
    e.psnr = psnr;
    e.max_abs = max_abs;
    e.p99 = p99;
    e.compared_pixels = 10;
    e.excluded_pixels = 2;
    e.shadow_boundary_pixels = 1;
    return e;
}

TEST(Report, WritesAReportNamingAFileThatIsNotUtf8) {
    // Linux file names are bytes: "\xe9" is Latin-1 e-acute, invalid as UTF-8.
    test::TempDir dir;
    const std::string report_path = dir.path("report.json");
    const nlohmann::json report = {{"scene", "sc\xe8ne.json"},
                                   {"frames", {{{"file", "out/caf\xe9.png"}}}}};
    std::string error;
    ASSERT_TRUE(report::write_json(report_path, report, &error)) << error;
    std::ifstream in(report_path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.find("\"sc\xef\xbf\xbdne.json\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"out/caf\xef\xbf\xbd.png\""), std::string::npos) << text;
    EXPECT_NO_THROW(nlohmann::json::parse(text));
}

TEST(Report, MedianOfOddEvenAndNone) {
    EXPECT_EQ(report::median({3, 1, 2}), 2.0);
    EXPECT_EQ(report::median({4, 1, 3, 2}), 2.5);
    EXPECT_EQ(report::median({}), 0.0);
}

TEST(Report, ShadedPerUseful) {
    FrameStats w;
    EXPECT_EQ(report::shaded_per_useful(w), "-");
    w.fragments_shaded = 5;
    EXPECT_EQ(report::shaded_per_useful(w), "inf");
    w.fragments_useful = 2;
    EXPECT_EQ(report::shaded_per_useful(w), "2.50");
}

TEST(Report, PooledErrorIsTheRmsOfTheFramesAndTheWorstMax) {
    ErrorReport a = figures(0.03, 30.46, 0.2, 0.05), b = figures(0.04, 27.96, 0.5, 0.04);
    b.black_mismatch_pixels = 3;
    ErrorReport p = report::pool_errors({a, b}, {1.0, 2.0});
    ASSERT_TRUE(p.valid());
    EXPECT_NEAR(p.rmse, std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2), 1e-15);
    EXPECT_NEAR(p.psnr, -20.0 * std::log10(p.rmse), 1e-12);
    EXPECT_EQ(p.max_abs, 0.5);
    EXPECT_EQ(p.p99, 0.05);
    EXPECT_EQ(p.compared_pixels, 20u);
    EXPECT_EQ(p.excluded_pixels, 4u);
    EXPECT_EQ(p.shadow_boundary_pixels, 2u);
    EXPECT_EQ(p.black_mismatch_pixels, 3u);
}

TEST(Report, PooledPsnrIs100OnlyWhenEveryFrameIsIdentical) {
    ErrorReport same = figures(0.0, 100.0, 0.0, 0.0);
    EXPECT_EQ(report::pool_errors({same, same}, {0, 1}).psnr, 100.0);
    ErrorReport tiny = figures(1e-9, 99.99, 1e-9, 0.0);
    EXPECT_EQ(report::pool_errors({same, tiny}, {0, 1}).psnr, 99.99);
}

TEST(Report, PooledErrorIsInvalidWithTheFirstInvalidFramesReasonAndTime) {
    ErrorReport good = figures(0.01, 40, 0.1, 0.02), bad, worse;
    bad.invalid_reason = "the frame has 3 NaN";
    bad.nan_count = 3;
    worse.invalid_reason = "no pixel compared";
    ErrorReport p = report::pool_errors({good, bad, worse}, {0.5, 1.25, 2.0});
    EXPECT_FALSE(p.valid());
    EXPECT_EQ(p.invalid_reason, "at t=1.250: the frame has 3 NaN");
    EXPECT_TRUE(std::isnan(p.rmse));
    EXPECT_TRUE(std::isnan(p.psnr));
    EXPECT_EQ(p.nan_count, 3u);
    EXPECT_FALSE(within_bounds(p, 0.0));
}

TEST(Report, ErrorJsonHasNullFiguresWhenInvalid) {
    nlohmann::json valid = report::error_json(figures(0.01, 40, 0.1, 0.02));
    EXPECT_EQ(valid["valid"], true);
    EXPECT_TRUE(valid["invalid_reason"].is_null());
    EXPECT_EQ(valid["rmse"], 0.01);
    EXPECT_EQ(valid["compared_pixels"], 10);
    EXPECT_EQ(valid["black_mismatch_rule"], report::black_mismatch_rule());
    for (const char* key :
         {"valid", "invalid_reason", "rmse", "psnr", "max_abs", "p99", "compared_pixels",
          "excluded_pixels", "shadow_boundary_pixels", "excluded_reason", "black_mismatch_pixels",
          "black_mismatch_rule", "space"})
        EXPECT_TRUE(valid.contains(key)) << key;
    EXPECT_EQ(valid.size(), 13u);
    EXPECT_EQ(valid["shadow_boundary_pixels"], 1);
    EXPECT_EQ(valid["space"], "linear output");
    ErrorReport srgb = figures(0.01, 40, 0.1, 0.02);
    srgb.space = ColorEncoding::Srgb;
    EXPECT_EQ(report::error_json(srgb)["space"], "srgb output");
    ErrorReport bad;
    bad.invalid_reason = "no pixel compared";
    nlohmann::json invalid = report::error_json(bad);
    EXPECT_EQ(invalid["valid"], false);
    EXPECT_EQ(invalid["invalid_reason"], "no pixel compared");
    for (const char* key : {"rmse", "psnr", "max_abs", "p99"})
        EXPECT_TRUE(invalid[key].is_null()) << key;
    EXPECT_NE(report::black_mismatch_rule().find("32/255"), std::string::npos);
}

TEST(Report, AddComparisonPutsTheCountsBesideTheError) {
    ErrorReport e = figures(0.01, 40, 0.1, 0.02);
    e.nan_count = 1;
    e.reference_inf_count = 2;
    nlohmann::json entry = {{"name", "start"}};
    report::add_comparison(entry, e, 1.5, "out/start_error.png");
    EXPECT_EQ(entry["nan_count"], 1);
    EXPECT_EQ(entry["inf_count"], 0);
    EXPECT_EQ(entry["reference_nan_count"], 0);
    EXPECT_EQ(entry["reference_inf_count"], 2);
    EXPECT_EQ(entry["reference_seconds"], 1.5);
    EXPECT_EQ(entry["heat_map"], "out/start_error.png");
    EXPECT_EQ(entry["error"]["rmse"], 0.01);
}

TEST(Report, LightAndFrameStatistics) {
    LightStats light;
    light.name = "key";
    light.draws = 2;
    light.scissor[2] = 64;
    EXPECT_EQ(report::light_json(light),
              nlohmann::json::parse(R"({"name": "key", "skipped": false, "skip_reason": "",
                  "draws": 2, "triangles": 0, "fragments_shaded": 0, "fragments_useful": 0,
                  "scissor": [0, 0, 64, 0], "light_volume": false, "shadow_volumes": 0,
                  "depth_fail_volumes": 0,
                  "shadow_triangles": 0, "stencil_fragments": 0, "shadow_folds": 0,
                  "shadow_overflows": []})"));
    light.shadow_folds = 2;
    light.shadow_overflows = {{3, 90, "plates"}};
    EXPECT_EQ(report::light_json(light)["shadow_folds"], 2);
    EXPECT_EQ(report::light_json(light)["shadow_overflows"],
              nlohmann::json::parse(R"([{"object": "plates", "depth": 90}])"));
    light.skipped = "outside the view";
    EXPECT_EQ(report::light_json(light)["skipped"], true);
    EXPECT_EQ(report::light_json(light)["skip_reason"], "outside the view");

    report::CapturedFrame frame;
    frame.file = "out/a.png";
    frame.name = "a";
    frame.time = 2.5;
    frame.timed.passes = 3;
    frame.timed.draws = 16;
    frame.work.fragments_shaded = 100;
    frame.work.fragments_useful = 80;
    frame.work.lights = {light};
    nlohmann::json entry = report::captured_frame_json(frame);
    EXPECT_EQ(entry["passes"], 3);
    EXPECT_EQ(entry["draws"], 16);
    EXPECT_EQ(entry["time"], 2.5);
    EXPECT_EQ(entry["fragments_useful"], 80);
    EXPECT_EQ(entry["lights"].size(), 1u);
    EXPECT_EQ(entry["shadow_overflows"], 0);
    EXPECT_EQ(entry.size(), 12u);
    EXPECT_EQ(report::work_json(frame.work).size(), 9u);
}

TEST(Report, ProgramsJson) {
    nlohmann::json p = report::programs_json({{"light", "gloss+height", "fragment", 41}});
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(p[0]["native_instructions"], 41);
    EXPECT_EQ(p[0]["features"], "gloss+height");
}

report::BenchRow row(const std::string& tier, int size, double wall, double rmse) {
    report::BenchRow r;
    r.tier = tier;
    r.attenuation_size = size;
    r.wall_ms = {wall};
    r.gpu_ms = {wall / 2};
    r.errors = {figures(rmse, -20 * std::log10(rmse), 0.3, 0.01)};
    r.error_times = {0.5};
    return r;
}

TEST(Report, BenchRowJsonIsNullWithoutComparedFrames) {
    report::BenchRow measured = row("tutorial", 64, 10, 0.01);
    EXPECT_EQ(measured.label(), "tutorial 64");
    nlohmann::json j = report::bench_row_json(measured);
    EXPECT_EQ(j["valid"], true);
    EXPECT_EQ(j["attenuation_size"], 64);
    EXPECT_EQ(j["wall_ms"], 10.0);
    EXPECT_EQ(j["black_mismatch_pixels"], 0);
    EXPECT_EQ(j["shadow_boundary_pixels"], 1);
    EXPECT_EQ(j["antialias"], 1);
    EXPECT_EQ(j["label"], "tutorial 64");
    EXPECT_EQ(j.size(), 24u);

    report::BenchRow none = row("precise", 0, 10, 0.01);
    none.errors.clear();
    none.error_times.clear();
    EXPECT_EQ(none.label(), "precise");
    none.antialias = 4;
    EXPECT_EQ(none.label(), "precise aa4");
    EXPECT_EQ(report::bench_row_json(none)["antialias"], 4);
    j = report::bench_row_json(none);
    EXPECT_TRUE(j["attenuation_size"].is_null());
    EXPECT_TRUE(j["valid"].is_null());
    EXPECT_TRUE(j["rmse"].is_null());
    EXPECT_TRUE(j["black_mismatch_pixels"].is_null());
    EXPECT_TRUE(j["invalid_reason"].is_null());
}

// A row of several frames: its wall ms `walls` (the median and quartiles from them).
report::BenchRow timed_row(const std::string& tier, int size, std::vector<double> walls,
                           double rmse) {
    report::BenchRow r = row(tier, size, 0, rmse);
    r.wall_ms = std::move(walls);
    return r;
}

// Issue 22: the Pareto front of bench's rows, PSNR against median wall ms. A simple
// front: fast and cheap, precise and close, the tutorial between them; the tutorial
// 16 both slower and farther than the tutorial 64.
TEST(Pareto, ASimpleFrontAndTheRowsItDominates) {
    std::vector<report::BenchRow> rows = {row("fast", 0, 5, 0.04), row("tutorial", 16, 11, 0.03),
                                          row("tutorial", 64, 10, 0.02),
                                          row("precise", 0, 30, 0.005)};
    const std::vector<report::ParetoMark> marks = report::pareto_marks(rows);
    ASSERT_EQ(marks.size(), 4u);
    EXPECT_TRUE(marks[0].front());
    EXPECT_TRUE(marks[2].front());
    EXPECT_TRUE(marks[3].front());
    ASSERT_TRUE(marks[1].dominated);
    EXPECT_EQ(marks[1].by, 2u);
    EXPECT_DOUBLE_EQ(marks[1].time_ratio, 10.0 / 11.0);
    // -20 log10(0.02) + 20 log10(0.03): 3.52 dB.
    EXPECT_NEAR(marks[1].psnr_gain, 20 * std::log10(1.5), 1e-9);
    std::vector<const report::BenchRow*> pointers;
    for (const report::BenchRow& r : rows)
        pointers.push_back(&r);
    EXPECT_EQ(report::pareto_text(marks[0], pointers), "front");
    EXPECT_EQ(report::pareto_text(marks[1], pointers),
              "dominated by tutorial 64 (0.91x the time, +3.52 dB)");
    nlohmann::json j = report::pareto_json(marks[1], pointers);
    EXPECT_EQ(j["pareto"], "dominated");
    EXPECT_EQ(j["dominated_by"], "tutorial 64");
    EXPECT_EQ(j["within_noise"], false);
    j = report::pareto_json(marks[3], pointers);
    EXPECT_EQ(j["pareto"], "front");
    EXPECT_TRUE(j["dominated_by"].is_null());
}

// Equal ms and equal PSNR: neither dominates the other, both stay on the front. Equal
// ms and a better PSNR, or equal PSNR and fewer ms, is enough to dominate.
TEST(Pareto, EqualPointsDominateNeitherTheOther) {
    std::vector<report::BenchRow> rows = {row("tutorial", 32, 10, 0.02),
                                          row("tutorial", 64, 10, 0.02)};
    std::vector<report::ParetoMark> marks = report::pareto_marks(rows);
    EXPECT_TRUE(marks[0].front());
    EXPECT_TRUE(marks[1].front());
    rows = {row("tutorial", 32, 10, 0.02), row("tutorial", 64, 10, 0.019)};
    marks = report::pareto_marks(rows);
    EXPECT_TRUE(marks[0].dominated);
    EXPECT_EQ(marks[0].by, 1u);
    EXPECT_TRUE(marks[1].front());
    rows = {row("tutorial", 32, 10, 0.02), row("tutorial", 64, 9.5, 0.02)};
    marks = report::pareto_marks(rows);
    EXPECT_TRUE(marks[0].dominated);
    EXPECT_DOUBLE_EQ(marks[0].psnr_gain, 0.0);
    EXPECT_TRUE(marks[1].front());
}

// A row without a valid comparison is neither dominated nor dominating, whatever its
// time: an invalid frame (NaN) or no frames compared (--error-frames 0).
TEST(Pareto, RowsWithoutAValidComparisonTakeNoPart) {
    std::vector<report::BenchRow> rows = {row("fast", 0, 1, 0.001), row("tutorial", 64, 10, 0.02),
                                          row("precise", 0, 50, 0.5)};
    rows[0].errors[0].invalid_reason = "NaN in the frame";
    rows[2].errors.clear();
    rows[2].error_times.clear();
    const std::vector<report::ParetoMark> marks = report::pareto_marks(rows);
    EXPECT_FALSE(marks[0].compared);
    EXPECT_FALSE(marks[0].dominated);
    EXPECT_TRUE(marks[1].front()) << "dominated by an invalid row";
    EXPECT_FALSE(marks[2].compared);
    EXPECT_FALSE(marks[2].dominated);
    EXPECT_FALSE(marks[2].front());
    std::vector<const report::BenchRow*> pointers = {&rows[0], &rows[1], &rows[2]};
    EXPECT_EQ(report::pareto_text(marks[0], pointers), "-");
    EXPECT_TRUE(report::pareto_json(marks[2], pointers)["pareto"].is_null());
}

// Two rows dominate the tutorial 16: the named one is the fastest of them (not the
// closest to the reference), and of two equally fast the closer.
TEST(Pareto, OfTwoDominatorsTheFastestIsNamed) {
    std::vector<report::BenchRow> rows = {
        row("tutorial", 16, 20, 0.03), row("precise", 0, 19, 0.01), row("tutorial", 64, 12, 0.025)};
    std::vector<report::ParetoMark> marks = report::pareto_marks(rows);
    ASSERT_TRUE(marks[0].dominated);
    EXPECT_EQ(marks[0].by, 2u);
    EXPECT_TRUE(marks[1].front());
    EXPECT_TRUE(marks[2].front());
    rows = {row("tutorial", 16, 20, 0.03), row("tutorial", 32, 12, 0.028),
            row("tutorial", 64, 12, 0.025)};
    marks = report::pareto_marks(rows);
    EXPECT_EQ(marks[0].by, 2u);
    EXPECT_TRUE(marks[1].dominated);
    EXPECT_EQ(marks[1].by, 2u);
}

// Wall times are noisy: a dominator whose median lies within the row's first to third
// quartile is said to be "within noise"; one below the first quartile is not.
TEST(Pareto, ADominatorInsideTheRowsMiddleHalfIsWithinNoise) {
    std::vector<report::BenchRow> rows = {
        timed_row("economy", 0, {9.0, 9.5, 10.0, 10.5, 11.0}, 0.02), // quartiles 9.5, 10.5
        timed_row("naive", 0, {9.4, 9.6, 9.8, 10.0, 10.2}, 0.01)};   // median 9.8
    std::vector<report::ParetoMark> marks = report::pareto_marks(rows);
    ASSERT_TRUE(marks[0].dominated);
    EXPECT_TRUE(marks[0].within_noise);
    std::vector<const report::BenchRow*> pointers = {&rows[0], &rows[1]};
    EXPECT_EQ(report::pareto_text(marks[0], pointers),
              "dominated by naive (0.98x the time, within noise, +6.02 dB)");
    EXPECT_EQ(report::pareto_json(marks[0], pointers)["within_noise"], true);
    rows[1].wall_ms = {9.0, 9.2, 9.4, 9.6, 9.8}; // median 9.4, under the row's 9.5
    marks = report::pareto_marks(rows);
    ASSERT_TRUE(marks[0].dominated);
    EXPECT_FALSE(marks[0].within_noise);
}

TEST(Report, Quantile) {
    EXPECT_DOUBLE_EQ(report::quantile({4, 1, 3, 2, 5}, 0.25), 2.0);
    EXPECT_DOUBLE_EQ(report::quantile({1, 2}, 0.75), 1.75);
    EXPECT_DOUBLE_EQ(report::quantile({7}, 0.25), 7.0);
    EXPECT_DOUBLE_EQ(report::quantile({}, 0.5), 0.0);
}

TEST(Report, XmlEscape) {
    EXPECT_EQ(report::xml_escape("R&D <test>.json \"a\" 'b'"),
              "R&amp;D &lt;test&gt;.json &quot;a&quot; &apos;b&apos;");
    EXPECT_EQ(report::xml_escape(std::string("a\x01"
                                             "b")),
              "a b");
    EXPECT_EQ(report::xml_escape("plain"), "plain");
}

TEST(Report, ChartEscapesTheTitle) {
    report::BenchRow fast = row("fast", 16, 10, 0.02), precise = row("precise", 0, 12, 0.01);
    std::string svg = report::bench_chart_svg({&fast, &precise}, "Error: R&D <test>.json");
    EXPECT_NE(svg.find("R&amp;D &lt;test&gt;.json"), std::string::npos) << svg;
    EXPECT_EQ(svg.find("R&D"), std::string::npos);
    EXPECT_EQ(svg.find("<test>"), std::string::npos);
    EXPECT_NE(svg.find("Pareto front"), std::string::npos);
    EXPECT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);
    // Both rows are on the front: neither is both faster and closer.
    EXPECT_EQ(svg.find("class=\"dominated\""), std::string::npos);
    EXPECT_EQ(svg.find("fill=\"#999\">"), std::string::npos);
}

// Issue 22: front points filled and joined by a step line in order of time, dominated
// points hollow with their labels grey, and a legend saying which is which.
TEST(Report, ChartFillsTheFrontAndDrawsTheDominatedHollow) {
    report::BenchRow fast = row("fast", 0, 10, 0.04), slow = row("tutorial", 16, 20, 0.03),
                     mid = row("tutorial", 64, 15, 0.02), precise = row("precise", 0, 30, 0.01);
    const std::string svg = report::bench_chart_svg({&precise, &slow, &fast, &mid}, "front");
    EXPECT_NE(svg.find("filled: Pareto front (no row both faster and closer to the reference); "
                       "hollow: dominated"),
              std::string::npos);
    // Three filled circles and one hollow, the hollow one's label grey.
    std::size_t filled = 0, hollow = 0;
    for (std::size_t at = svg.find("<circle"); at != std::string::npos;
         at = svg.find("<circle", at + 1)) {
        const std::string circle = svg.substr(at, svg.find("/>", at) - at);
        const bool front = circle.find("class=\"front\"") != std::string::npos;
        filled += front && circle.find("fill=\"#d33\"") != std::string::npos;
        hollow += !front && circle.find("fill=\"white\"") != std::string::npos &&
                  circle.find("stroke=") != std::string::npos;
    }
    EXPECT_EQ(filled, 3u) << svg;
    EXPECT_EQ(hollow, 1u) << svg;
    EXPECT_NE(svg.find("fill=\"#999\">tutorial 16</text>"), std::string::npos) << svg;
    EXPECT_NE(svg.find(">tutorial 64</text>"), std::string::npos);
    EXPECT_EQ(svg.find("fill=\"#999\">tutorial 64</text>"), std::string::npos);
    // The step line: three front points, two steps of two vertices each after the first,
    // x never decreasing and y (error down the page) never decreasing either.
    const std::size_t line = svg.find("<polyline class=\"front\"");
    ASSERT_NE(line, std::string::npos) << svg;
    const std::size_t from = svg.find("points=\"", line) + 8;
    std::istringstream in(svg.substr(from, svg.find('"', from) - from));
    std::vector<std::pair<double, double>> vertices;
    double vx = 0, vy = 0;
    char comma = 0;
    while (in >> vx >> comma >> vy)
        vertices.emplace_back(vx, vy);
    ASSERT_EQ(vertices.size(), 5u) << svg;
    for (std::size_t k = 1; k < vertices.size(); ++k) {
        EXPECT_GE(vertices[k].first, vertices[k - 1].first) << k;
        EXPECT_GE(vertices[k].second, vertices[k - 1].second) << k;
        // A step moves along one axis at a time: across, then down.
        EXPECT_TRUE(vertices[k].first == vertices[k - 1].first ||
                    vertices[k].second == vertices[k - 1].second)
            << k;
    }
    EXPECT_EQ(vertices[1].second, vertices[0].second) << "across first, then down";
}

// The box of the label `text` as the SVG draws it: its <text x y> (the baseline),
// kChartLabelCharWidth a character, kChartLabelHeight tall.
report::ChartLabel drawn_label(const std::string& svg, const std::string& text) {
    const std::size_t end = svg.find(">" + text + "</text>");
    EXPECT_NE(end, std::string::npos) << text;
    const std::size_t start = svg.rfind("<text", end);
    const std::size_t at_x = svg.find(" x=\"", start) + 4, at_y = svg.find(" y=\"", start) + 4;
    report::ChartLabel box;
    box.x = std::stod(svg.substr(at_x));
    box.y = std::stod(svg.substr(at_y)) - report::kChartLabelHeight + 3.5;
    box.width = report::kChartLabelCharWidth * double(text.size());
    box.height = report::kChartLabelHeight;
    return box;
}

bool overlap(const report::ChartLabel& a, const report::ChartLabel& b) {
    return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height &&
           b.y < a.y + a.height;
}

TEST(Report, SoftwareRenderersAreKnownByName) {
    for (const char* name : {"llvmpipe (LLVM 15.0.6, 256 bits)", "softpipe", "Software Rasterizer",
                             "Mesa X11 swrast", "Google SwiftShader", "LLVMPIPE"})
        EXPECT_TRUE(report::is_software_renderer(name)) << name;
    for (const char* name : {"NVIDIA GeForce RTX 3060/PCIe/SSE2", "AMD Radeon RX 6600 (radeonsi)",
                             "Mesa Intel(R) UHD Graphics 620 (KBL GT2)", ""})
        EXPECT_FALSE(report::is_software_renderer(name)) << name;
}

// Settings of nearly the same cost and error (the attenuation sizes of one tier, as
// bench measures them): their labels, as drawn, overlap none of the others.
TEST(Report, ChartLabelsOfClosePointsDoNotOverlap) {
    std::vector<report::BenchRow> rows = {
        row("tutorial", 16, 10.00, 0.0200), row("tutorial", 32, 10.02, 0.0199),
        row("tutorial", 64, 10.04, 0.0198), row("tutorial", 128, 10.01, 0.0201),
        row("fast", 16, 10.03, 0.0202),     row("precise", 0, 30.0, 0.0050)};
    std::vector<const report::BenchRow*> plotted;
    for (const report::BenchRow& r : rows)
        plotted.push_back(&r);
    const std::string svg = report::bench_chart_svg(plotted, "close");
    std::vector<report::ChartLabel> boxes;
    for (const report::BenchRow& r : rows)
        boxes.push_back(drawn_label(svg, r.label()));
    for (std::size_t i = 0; i < boxes.size(); ++i)
        for (std::size_t j = i + 1; j < boxes.size(); ++j)
            EXPECT_FALSE(overlap(boxes[i], boxes[j]))
                << rows[i].label() << " at y " << boxes[i].y << " and " << rows[j].label()
                << " at y " << boxes[j].y;
    // Labels moved off their points are joined to them.
    EXPECT_NE(svg.find("class=\"leader\""), std::string::npos);
}

// The layout itself: 20 points on one spot, the boxes stacked without overlap inside
// the plot's height; a lone point keeps its label centred on it.
TEST(Report, ChartLabelLayoutStacksBoxesInsideThePlot) {
    std::vector<std::pair<double, double>> points(20, {100.0, 200.0});
    std::vector<std::string> texts(20, "tutorial 64");
    const auto labels = report::layout_chart_labels(points, texts, 50.0, 400.0);
    for (std::size_t i = 0; i < labels.size(); ++i) {
        EXPECT_GE(labels[i].y, 50.0);
        EXPECT_LE(labels[i].y + labels[i].height, 400.0);
        for (std::size_t j = i + 1; j < labels.size(); ++j)
            EXPECT_FALSE(overlap(labels[i], labels[j])) << i << " and " << j;
    }
    const auto lone = report::layout_chart_labels({{100.0, 200.0}}, {"precise"}, 50.0, 400.0);
    EXPECT_DOUBLE_EQ(lone[0].y + lone[0].height / 2, 200.0);
    EXPECT_DOUBLE_EQ(lone[0].x, 108.0);
}

} // namespace
} // namespace lanterne
