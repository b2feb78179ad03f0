// The reference's supersampling (issue 21: edges without stairs): the standard
// sample positions, rays through a point of a pixel, and pixels that average their
// samples' displayable linear values before the output encoding, as a GL resolve.
#include "geometry/camera.h"
#include "reference/reference.h"
#include "scene/color.h"
#include "support/quad_scene.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>
#include <vector>

using namespace lanterne;

namespace {

// The quad lit by the ambient alone (0.5 on a white material), seen from z = 2 with
// 90 degrees of view: in a 5x5 image its right edge is at x = 0.75 of column 3.
Scene ambient_quad(ColorEncoding output) {
    return test::ambient_quad_scene(0.5f, output);
}

CameraState front_camera() {
    CameraState c;
    c.position = {0.0, 0.0, 2.0};
    c.target = {0.0, 0.0, 0.0};
    c.fov_y_deg = 90.0;
    return c;
}

constexpr int kSize = 5;
constexpr std::size_t kEdge = 2 * kSize + 3; // row 2, column 3: the quad covers x < 0.75

} // namespace

TEST(SamplePositions, StandardTablesAreDirect3DsInGlTerms) {
    // Mesa's llvmpipe reports exactly these (gl test MultisampleGl.SamplePositions).
    const std::vector<glm::dvec2> four = standard_sample_positions(4);
    const std::vector<glm::dvec2> expected = {
        {0.375, 0.125}, {0.875, 0.375}, {0.125, 0.625}, {0.625, 0.875}};
    EXPECT_EQ(four, expected);
    for (int n : {2, 4, 8}) {
        const std::vector<glm::dvec2> p = standard_sample_positions(n);
        ASSERT_EQ(p.size(), std::size_t(n));
        glm::dvec2 mean(0.0);
        std::set<std::pair<double, double>> distinct;
        for (const glm::dvec2& s : p) {
            EXPECT_GT(s.x, 0.0);
            EXPECT_LT(s.x, 1.0);
            EXPECT_GT(s.y, 0.0);
            EXPECT_LT(s.y, 1.0);
            mean += s / double(n);
            distinct.insert({s.x, s.y});
        }
        EXPECT_EQ(distinct.size(), std::size_t(n)); // no two samples in one place
        EXPECT_NEAR(mean.x, 0.5, 1.0 / 16.0) << n;  // centered within a 16th
        EXPECT_NEAR(mean.y, 0.5, 1.0 / 16.0) << n;
    }
    EXPECT_EQ(standard_sample_positions(8)[7], glm::dvec2(0.5 + 7 / 16.0, 0.5 - 7 / 16.0));
    EXPECT_EQ(standard_sample_positions(2)[0], glm::dvec2(0.75, 0.75));
    EXPECT_TRUE(standard_sample_positions(1).empty());
    EXPECT_TRUE(standard_sample_positions(3).empty());
}

TEST(SamplePositions, TheGlsPositionsAreUsedWhenItReportsThemAll) {
    const std::vector<float> reported = {0.25f, 0.25f, 0.75f, 0.75f};
    const std::vector<glm::dvec2> two = {{0.25, 0.25}, {0.75, 0.75}};
    EXPECT_EQ(sample_positions_for(2, reported), two);
    // Too few pairs for the count: the table's.
    EXPECT_EQ(sample_positions_for(4, reported), standard_sample_positions(4));
    EXPECT_TRUE(sample_positions_for(1, reported).empty());
}

TEST(SamplePositions, ARayThroughAPointOfAPixelCountsYUpFromItsBottom) {
    CameraState camera = front_camera();
    const PixelRays rays(camera, 4, 4);
    const CameraRay center = rays.through(1, 1), half = rays.through(1, 1, {0.5, 0.5});
    EXPECT_NEAR(glm::length(center.direction - half.direction), 0.0, 1e-12);
    // Image rows run down, GL's sample y up: a low y is nearer the next row.
    EXPECT_LT(rays.through(1, 1, {0.5, 0.1}).direction.y,
              rays.through(1, 1, {0.5, 0.9}).direction.y);
    EXPECT_NEAR(glm::length(rays.through(1, 1, {0.5, 0.0}).direction -
                            rays.through(1, 2, {0.5, 1.0}).direction),
                0.0, 1e-12);
    EXPECT_LT(rays.through(1, 1, {0.1, 0.5}).direction.x,
              rays.through(1, 1, {0.9, 0.5}).direction.x);
}

TEST(Supersampling, AnEdgePixelIsTheMeanOfItsSamples) {
    const Scene scene = ambient_quad(ColorEncoding::Linear);
    const ReferenceImage one = render_reference(scene, front_camera(), 0.0, kSize, kSize);
    EXPECT_EQ(one.samples, 1);
    EXPECT_TRUE(one.exclude_silhouettes);
    EXPECT_NEAR(one.rgb[3 * kEdge], 0.5, 1e-12); // its center is on the quad
    ReferenceOptions options;
    options.sample_positions = standard_sample_positions(4);
    const ReferenceImage four = render_reference(scene, front_camera(), 0.0, kSize, kSize, options);
    EXPECT_EQ(four.samples, 4);
    EXPECT_FALSE(four.exclude_silhouettes);
    // x 0.375, 0.125 and 0.625 are on the quad, 0.875 beyond its edge at 0.75.
    EXPECT_NEAR(four.rgb[3 * kEdge], 0.375, 1e-12);
    EXPECT_EQ(four.object[kEdge], 0);
    const std::size_t inside = 2 * kSize + 2, outside = 2 * kSize + 4;
    EXPECT_NEAR(four.rgb[3 * inside], 0.5, 1e-12);
    EXPECT_EQ(four.rgb[3 * outside], 0.0);
    EXPECT_EQ(four.object[outside], -1);
}

TEST(Supersampling, AveragesLinearValuesThenEncodes) {
    const Scene scene = ambient_quad(ColorEncoding::Srgb);
    ReferenceOptions options;
    options.sample_positions = standard_sample_positions(4);
    const ReferenceImage four = render_reference(scene, front_camera(), 0.0, kSize, kSize, options);
    // sRGB of the mean (0.375), not the mean of sRGB values (0.75 * srgb(0.5)).
    EXPECT_NEAR(four.rgb[3 * kEdge], linear_to_srgb(0.375), 1e-12);
    EXPECT_GT(std::abs(four.rgb[3 * kEdge] - 0.75 * linear_to_srgb(0.5)), 0.02);
}

TEST(Supersampling, SilhouettesAreComparedOnlyWhenSupersampled) {
    const Scene scene = ambient_quad(ColorEncoding::Linear);
    const ReferenceImage one = render_reference(scene, front_camera(), 0.0, kSize, kSize);
    ReferenceOptions options;
    options.sample_positions = standard_sample_positions(4);
    const ReferenceImage four = render_reference(scene, front_camera(), 0.0, kSize, kSize, options);
    std::vector<float> frame_one(kSize * kSize * 4, 1.0f), frame_four = frame_one;
    for (std::size_t i = 0; i < std::size_t(kSize * kSize); ++i)
        for (int c = 0; c < 3; ++c) {
            frame_one[4 * i + c] = float(one.rgb[3 * i + c]);
            frame_four[4 * i + c] = float(four.rgb[3 * i + c]);
        }
    const ErrorReport e1 = compare_with_reference(frame_one, one);
    const ErrorReport e4 = compare_with_reference(frame_four, four);
    EXPECT_GT(e1.excluded_pixels, 0u); // the quad's outline
    EXPECT_EQ(e4.excluded_pixels, 0u);
    EXPECT_EQ(e4.compared_pixels, std::size_t(kSize * kSize));
}
