// Captures as regression tests, without a context: the image difference behind
// `lanterne compare` and the merge of shard reports behind `merge-reports`.
#include "report/report.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace lanterne {
namespace {

using nlohmann::json;

Image flat(int width, int height, std::uint8_t value) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgba.assign(std::size_t(width) * height * 4, value);
    for (std::size_t i = 3; i < image.rgba.size(); i += 4)
        image.rgba[i] = 255;
    return image;
}

TEST(ImageDiff, IdenticalImagesPassTheDefaultLimits) {
    report::ImageDiff d = report::diff_images(flat(4, 3, 90), flat(4, 3, 90), {});
    EXPECT_TRUE(d.comparable);
    EXPECT_TRUE(d.within);
    EXPECT_EQ(d.max_diff, 0);
    EXPECT_EQ(d.mean_diff, 0.0);
    EXPECT_EQ(d.pixels, 12u);
    EXPECT_EQ(d.pixels_beyond, 0u);
}

TEST(ImageDiff, FiguresAndLimitsFollowRenderdiff) {
    Image expected = flat(10, 10, 100), actual = expected;
    actual.rgba[0] = 107;        // pixel 0: red 7 levels off
    actual.rgba[4 * 5 + 2] = 97; // pixel 5: blue 3 levels off
    report::ImageDiff exact = report::diff_images(expected, actual, {});
    EXPECT_EQ(exact.max_diff, 7);
    EXPECT_DOUBLE_EQ(exact.mean_diff, 10.0 / 400.0);
    EXPECT_EQ(exact.pixels_beyond, 2u);
    EXPECT_DOUBLE_EQ(exact.fraction_beyond, 0.02);
    EXPECT_FALSE(exact.within);
    // Three levels pass a pixel, not seven: one pixel in a hundred fails.
    report::ImageDiff loose = report::diff_images(expected, actual, {5, 0.0});
    EXPECT_EQ(loose.pixels_beyond, 1u);
    EXPECT_FALSE(loose.within);
    EXPECT_TRUE(report::diff_images(expected, actual, {5, 0.01}).within);
    EXPECT_FALSE(report::diff_images(expected, actual, {2, 0.01}).within);
    EXPECT_TRUE(report::diff_images(expected, actual, {7, 0.0}).within);
    // The failing pixel shows in pure red, the one within the limits brightened,
    // an equal one dimmed.
    const std::vector<std::uint8_t>& shown = loose.difference;
    ASSERT_EQ(shown.size(), 400u);
    EXPECT_EQ((std::vector<std::uint8_t>(shown.begin(), shown.begin() + 4)),
              (std::vector<std::uint8_t>{255, 0, 0, 255}));
    EXPECT_GT(shown[4 * 5], shown[4 * 1]);
    EXPECT_EQ(shown[4 * 1], 25);
}

// The golden tests compare frames by color (their alpha is never shown);
// `lanterne compare` compares files, alpha included.
TEST(ImageDiff, AlphaCountsOnlyWhereTheComparisonReadsIt) {
    Image expected = flat(2, 2, 100), actual = expected;
    actual.rgba[3] = 200; // pixel 0: only its alpha differs
    report::PixelFigures color =
        report::compare_pixels(expected.rgba, actual.rgba, report::Channels::Rgb, 8);
    EXPECT_EQ(color.pixels, 4u);
    EXPECT_EQ(color.max_diff, 0);
    EXPECT_EQ(color.pixels_changed, 0u);
    EXPECT_EQ(color.mean_diff, 0.0);
    report::PixelFigures all =
        report::compare_pixels(expected.rgba, actual.rgba, report::Channels::Rgba, 8);
    EXPECT_EQ(all.max_diff, 55);
    EXPECT_EQ(all.pixels_beyond, 1u);
    EXPECT_EQ(all.pixels_changed, 1u);
    EXPECT_DOUBLE_EQ(all.mean_diff, 55.0 / 16.0);
    report::ImageDiff files = report::diff_images(expected, actual, {});
    EXPECT_EQ(files.max_diff, 55);
    EXPECT_FALSE(files.within);
    EXPECT_TRUE(report::diff_images(expected, actual, {}, report::Channels::Rgb).within);
}

TEST(ImageDiff, AMaskLimitsThePixelsCompared) {
    Image expected = flat(2, 1, 50), actual = expected;
    actual.rgba[0] = 60; // pixel 0 differs, pixel 1 not
    const std::vector<bool> second{false, true}, first{true, false};
    report::PixelFigures outside =
        report::compare_pixels(expected.rgba, actual.rgba, report::Channels::Rgb, 8, &second);
    EXPECT_EQ(outside.pixels, 1u);
    EXPECT_EQ(outside.max_diff, 0);
    report::PixelFigures inside =
        report::compare_pixels(expected.rgba, actual.rgba, report::Channels::Rgb, 8, &first);
    EXPECT_EQ(inside.max_diff, 10);
    EXPECT_DOUBLE_EQ(inside.mean_diff, 10.0 / 3.0);
    EXPECT_DOUBLE_EQ(inside.fraction_beyond, 1.0);
}

TEST(ImageDiff, SizesThatDifferAreNotComparable) {
    report::ImageDiff d = report::diff_images(flat(4, 3, 0), flat(3, 4, 0), {255, 1.0});
    EXPECT_FALSE(d.comparable);
    EXPECT_FALSE(d.within);
    EXPECT_EQ(d.reason, "expected 4x3, got 3x4");
    EXPECT_EQ(report::image_diff_json("a", d, "")["status"], "size mismatch");
}

json capture_report(std::size_t total, std::vector<std::size_t> indices) {
    json frames = json::array();
    for (std::size_t i : indices)
        frames.push_back({{"index", i},
                          {"name", "frame_" + std::to_string(i)},
                          {"gpu_ms", 1.0 + double(i)},
                          {"cpu_ms", 2.0},
                          {"passes", 3}});
    return {{"scene", "s.json"},
            {"renderer", "llvmpipe"},
            {"frames_total", total},
            {"programs", json::array()},
            {"frames", frames}};
}

TEST(MergeReports, ShardsInAnyOrderMergeAsTheWholeRun) {
    json whole = capture_report(5, {0, 1, 2, 3, 4});
    std::vector<json> shards{capture_report(5, {3, 4}), capture_report(5, {0}),
                             capture_report(5, {1, 2})};
    json merged, merged_whole;
    std::string error;
    ASSERT_TRUE(report::merge_capture_reports({"c", "a", "b"}, shards, false, &merged, &error))
        << error;
    EXPECT_EQ(merged, whole);
    ASSERT_TRUE(report::merge_capture_reports({"w"}, {whole}, true, &merged_whole, &error))
        << error;
    ASSERT_TRUE(report::merge_capture_reports({"c", "a", "b"}, shards, true, &merged, &error));
    EXPECT_EQ(merged.dump(2), merged_whole.dump(2));
    EXPECT_FALSE(merged["frames"][0].contains("gpu_ms"));
    EXPECT_FALSE(merged["frames"][0].contains("cpu_ms"));
    EXPECT_EQ(merged["frames"][4]["passes"], 3);
}

TEST(MergeReports, GapsOverlapsAndStrangersAreNamed) {
    json merged;
    std::string error;
    EXPECT_FALSE(report::merge_capture_reports(
        {"a", "b"}, {capture_report(6, {0, 1}), capture_report(6, {4})}, false, &merged, &error));
    EXPECT_EQ(error, "frames 2-3, 5 of 6 in no report: a part is missing or was interrupted");
    EXPECT_FALSE(report::merge_capture_reports(
        {"a", "b"}, {capture_report(3, {0, 1}), capture_report(3, {1, 2})}, false, &merged,
        &error));
    EXPECT_EQ(error, "b: /frames/0/index: frame 1 is in a too: the parts overlap");
    json other = capture_report(3, {2});
    other["renderer"] = "a GPU";
    EXPECT_FALSE(report::merge_capture_reports({"a", "b"}, {capture_report(3, {0, 1}), other},
                                               false, &merged, &error));
    EXPECT_EQ(error.rfind("b: /renderer: \"a GPU\" differs from a's \"llvmpipe\"", 0), 0u) << error;
    EXPECT_FALSE(report::merge_capture_reports(
        {"a", "b"}, {capture_report(3, {0, 1}), capture_report(4, {2})}, false, &merged, &error));
    EXPECT_EQ(error.rfind("b: /frames_total: 4 differs", 0), 0u) << error;
    EXPECT_FALSE(
        report::merge_capture_reports({"a"}, {capture_report(2, {0, 2})}, false, &merged, &error));
    EXPECT_EQ(error, "a: /frames/1/index: 2 is past the last frame (1)");
    // A count far beyond the entries given is a gap, not an allocation of that size.
    EXPECT_FALSE(report::merge_capture_reports({"a"}, {capture_report(10000000000000, {0})}, false,
                                               &merged, &error));
    EXPECT_EQ(error, "a: /frames_total: 10000000000000 frames, but the reports hold 1 entries: "
                     "some frames are missing");
    json old = capture_report(1, {0});
    old.erase("frames_total");
    EXPECT_FALSE(report::merge_capture_reports({"a"}, {old}, false, &merged, &error));
    EXPECT_EQ(error.rfind("a: /frames_total: missing", 0), 0u) << error;
}

} // namespace
} // namespace lanterne
