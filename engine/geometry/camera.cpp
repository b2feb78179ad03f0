#include "geometry/camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace lanterne {

glm::dmat4 projection_matrix(const CameraState& camera, double aspect) {
    return glm::perspective(glm::radians(camera.fov_y_deg), aspect, camera.near, camera.far);
}

glm::dmat4 drawing_projection(const CameraState& camera, double aspect, DepthRange range) {
    glm::dmat4 p = projection_matrix(camera, aspect);
    const double near = camera.near;
    if (range == DepthRange::Standard) {
        // z_clip = -z - 2 near, w_clip = -z: window depth 1 - near / depth, 1 at
        // infinity. For w = 0 the two rows give the same number (the -2 near is w's).
        p[2][2] = -1.0;
        p[3][2] = -2.0 * near;
    } else {
        // z_clip = near, w_clip = -z: window depth near / depth, 0 at infinity, and
        // exactly 0 for w = 0 whatever the rounding of x, y and z.
        p[2][2] = 0.0;
        p[3][2] = near;
    }
    return p;
}

double far_plane_depth(const CameraState& camera, DepthRange range) {
    const double ratio = camera.near / camera.far;
    return range == DepthRange::Standard ? 1.0 - ratio : ratio;
}

glm::dmat4 view_matrix(const CameraState& camera) {
    return glm::lookAt(camera.position, camera.target, camera.up);
}

PixelRays::PixelRays(const CameraState& camera, int width, int height)
    : origin_(camera.position), view_to_world_(glm::dmat3(glm::inverse(view_matrix(camera)))),
      tan_half_(std::tan(glm::radians(camera.fov_y_deg) * 0.5)),
      aspect_(double(width) / double(height)), width_(width), height_(height) {}

CameraRay PixelRays::through(int x, int y, glm::dvec2 offset) const {
    // Image row y is GL row height - 1 - y; the offset's y counts up from its bottom.
    const double ndc_y = 1.0 - (y + 1.0 - offset.y) / height_ * 2.0;
    const double ndc_x = (x + offset.x) / width_ * 2.0 - 1.0;
    const glm::dvec3 dir_view(ndc_x * tan_half_ * aspect_, ndc_y * tan_half_, -1.0);
    return {origin_, view_to_world_ * dir_view};
}

CameraRay PixelRays::through(int x, int y) const {
    const double ndc_y = 1.0 - (y + 0.5) / height_ * 2.0;
    const double ndc_x = (x + 0.5) / width_ * 2.0 - 1.0;
    const glm::dvec3 dir_view(ndc_x * tan_half_ * aspect_, ndc_y * tan_half_, -1.0);
    return {origin_, view_to_world_ * dir_view};
}

} // namespace lanterne
