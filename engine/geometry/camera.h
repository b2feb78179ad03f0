// The camera's geometry, in one place: the projection and view matrices the
// GPU path draws with, and the rays through pixel centers the reference traces,
// so the two see the same frustum.
#pragma once

#include <glm/glm.hpp>

namespace lanterne {

// Where a camera is and what it sees, at one time (scene/state.h: camera_at).
struct CameraState {
    glm::dvec3 position{0.0}, target{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};
    double fov_y_deg = 60.0, near = 0.05, far = 100.0;
};

// The projection and view matrices of a camera for a viewport's aspect ratio. The
// projection is GL's (clip depth -1 to 1, near to far): the frustum the front end
// culls with and the reference traces.
glm::dmat4 projection_matrix(const CameraState& camera, double aspect);
glm::dmat4 view_matrix(const CameraState& camera);

// How depth is laid: Standard, clip depth -1 at near to 1 at infinity (24-bit fixed
// point buffers); Reversed, clip depth 1 at near to 0 at infinity, for a clip depth
// range of 0 to 1 (ARB_clip_control) and a floating-point depth buffer, whose
// relative precision is then the same at every distance.
enum class DepthRange { Standard, Reversed };

// The projection the passes draw with: projection_matrix's x, y and w, with the far
// plane at infinity, so that a shadow volume's vertices at infinity (w = 0) lie on
// it, inside the clip volume, with no depth clamping, and the near plane clips (a
// vertex at the eye would have w = 0). The far plane is kept by the depth buffer's
// clear value instead (far_plane_depth).
glm::dmat4 drawing_projection(const CameraState& camera, double aspect, DepthRange range);
// The window depth of the far plane in drawing_projection: the ambient pass's depth
// test against a buffer cleared to it drops what lies beyond.
double far_plane_depth(const CameraState& camera, DepthRange range);

struct CameraRay {
    glm::dvec3 origin{0.0};
    // Not unit length: its view-space z is -1, so a ray parameter is a view depth.
    glm::dvec3 direction{0.0, 0.0, -1.0};
};

// Rays through the pixel centers of a width x height image, rows from the top
// (image order, not GL's). Set up once per frame: each ray is then a few
// multiplications, with no matrix inverse per pixel.
class PixelRays {
  public:
    PixelRays(const CameraState& camera, int width, int height);
    CameraRay through(int x, int y) const;
    // Through a point of pixel (x, y) other than its center: `offset` within the
    // pixel as GL gives a sample position (GL_SAMPLE_POSITION), 0 to 1 from the
    // pixel's lower-left corner, y up; (0.5, 0.5) is the center.
    CameraRay through(int x, int y, glm::dvec2 offset) const;

  private:
    glm::dvec3 origin_;
    glm::dmat3 view_to_world_;
    double tan_half_ = 0.0, aspect_ = 1.0;
    int width_ = 0, height_ = 0;
};

} // namespace lanterne
