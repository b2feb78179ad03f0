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
