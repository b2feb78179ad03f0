// The camera module (engine/camera): the reference's pixel rays against the
// GPU path's projection and view matrices.
#include "geometry/camera.h"

#include <gtest/gtest.h>

using namespace lanterne;

// A ray through a pixel center projects back onto that center: the reference's
// rays and the GPU path's matrices describe the same camera.
TEST(Camera, PixelRaysProjectBackToTheirPixelCenters) {
    CameraState camera;
    camera.position = {1.0, 2.0, 3.0};
    camera.target = {0.0, 1.0, -1.0};
    camera.up = {0.0, 1.0, 0.0};
    camera.fov_y_deg = 50.0;
    camera.near = 0.1;
    camera.far = 50.0;
    const int width = 64, height = 48;
    const PixelRays rays(camera, width, height);
    const glm::dmat4 view = view_matrix(camera);
    const glm::dmat4 clip = projection_matrix(camera, double(width) / height) * view;
    for (const glm::ivec2 pixel : {glm::ivec2(0, 0), glm::ivec2(63, 47), glm::ivec2(10, 20),
                                   glm::ivec2(32, 24), glm::ivec2(0, 47)}) {
        const CameraRay ray = rays.through(pixel.x, pixel.y);
        EXPECT_EQ(ray.origin, camera.position);
        for (double depth : {0.5, 3.7, 40.0}) {
            const glm::dvec3 p = ray.origin + ray.direction * depth;
            // The ray parameter is the view depth.
            EXPECT_NEAR((view * glm::dvec4(p, 1.0)).z, -depth, 1e-9 * depth);
            const glm::dvec4 c = clip * glm::dvec4(p, 1.0);
            const double x = (c.x / c.w * 0.5 + 0.5) * width;
            const double y_from_top = (0.5 - c.y / c.w * 0.5) * height;
            EXPECT_NEAR(x, pixel.x + 0.5, 1e-9);
            EXPECT_NEAR(y_from_top, pixel.y + 0.5, 1e-9);
        }
    }
}

// The drawing projection keeps projection_matrix's x, y and w, so every pixel sees
// the same point; only depth changes: the near plane at -1 (standard) or 1 (reversed,
// clip depth 0 to 1), the far plane at far_plane_depth, and a point at infinity (a
// shadow volume's extruded vertex, w = 0) exactly on the far boundary, z = w.
TEST(Camera, TheDrawingProjectionPutsInfinityOnItsFarBoundary) {
    CameraState camera;
    camera.position = {1.0, 2.0, 3.0};
    camera.target = {0.0, 1.0, -1.0};
    camera.near = 1e-6;
    camera.far = 1e9;
    const double aspect = 4.0 / 3.0;
    const glm::dmat4 frustum = projection_matrix(camera, aspect);
    for (DepthRange range : {DepthRange::Standard, DepthRange::Reversed}) {
        const glm::dmat4 p = drawing_projection(camera, aspect, range);
        const bool reversed = range == DepthRange::Reversed;
        for (int row : {0, 1, 3})
            for (int column = 0; column < 4; ++column)
                EXPECT_EQ(p[column][row], frustum[column][row]);
        auto window_depth = [&](const glm::dvec4& view_point) {
            const glm::dvec4 c = p * view_point;
            const double ndc = c.z / c.w;
            return reversed ? ndc : 0.5 * ndc + 0.5;
        };
        EXPECT_NEAR(window_depth({0.0, 0.0, -camera.near, 1.0}), reversed ? 1.0 : 0.0, 1e-12);
        // The far plane's depth is the buffer's clear value.
        const double far_depth = window_depth({0.3, -0.2, -camera.far, 1.0});
        EXPECT_NEAR(far_depth, far_plane_depth(camera, range), 1e-12 * far_depth + 1e-15);
        EXPECT_DOUBLE_EQ(far_plane_depth(camera, range), reversed ? 1e-15 : 1.0 - 1e-15);
        // Nearer is less (standard) or greater (reversed), all the way out.
        double last = window_depth({0.0, 0.0, -camera.near, 1.0});
        for (double depth = 1e-5; depth <= 1e9; depth *= 10.0) {
            const double d = window_depth({0.0, 0.0, -depth, 1.0});
            EXPECT_TRUE(reversed ? d < last : d >= last) << depth;
            last = d;
        }
        // A direction in front of the eye: on the boundary, inside the clip volume.
        const glm::dvec4 infinity = p * glm::dvec4(0.2, 0.1, -1.0, 0.0);
        EXPECT_GT(infinity.w, 0.0);
        EXPECT_EQ(infinity.z, reversed ? 0.0 : infinity.w);
        // The eye: w = 0 and outside the near plane, so it is clipped, never divided by.
        const glm::dvec4 eye = p * glm::dvec4(0.0, 0.0, 0.0, 1.0);
        EXPECT_EQ(eye.w, 0.0);
        EXPECT_TRUE(reversed ? eye.z > eye.w : eye.z < -eye.w);
    }
}
