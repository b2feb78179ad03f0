// Numerical limits of scene values (issue 7): what single-precision GPU math cannot
// represent is refused at load, at the value's JSON pointer; an animated camera must
// keep off its target at every time; an orbit axis of any non-zero scale has a
// direction.
#include "io/io.h"
#include "scene/scene.h"
#include "scene/state.h"
#include "support/temp_file.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace lanterne;
namespace fs = std::filesystem;

namespace {

using test::TempFile;

struct Parsed {
    Scene scene;
    Diagnostics diag;
    std::vector<std::string> errors; // "pointer: message"
};

Parsed parse_text(const std::string& json) {
    TempFile file(json);
    Parsed p;
    p.scene = parse_scene(file.path(), p.diag);
    for (const Diagnostic& d : p.diag.items()) {
        EXPECT_EQ(d.file, file.path()) << d.to_string();
        p.errors.push_back(d.path + ": " + d.message);
    }
    return p;
}

std::vector<std::string> capture_errors(const std::string& json) {
    TempFile file(json);
    Diagnostics diag;
    parse_capture_script(file.path(), Camera{}, diag);
    std::vector<std::string> errors;
    for (const Diagnostic& d : diag.items())
        errors.push_back(d.path + ": " + d.message);
    return errors;
}

// Exact decimal text of a double, for writing computed values into JSON.
std::string num(double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

std::string vec(const glm::dvec3& v) {
    return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]";
}

bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

struct Case {
    std::string json;
    std::string error; // "pointer: message"; empty: the scene is accepted
};

void expect_cases(const std::vector<Case>& cases) {
    for (const Case& c : cases) {
        SCOPED_TRACE(c.json);
        Parsed p = parse_text(c.json);
        if (c.error.empty())
            EXPECT_TRUE(p.errors.empty()) << p.diag.to_string();
        else
            EXPECT_EQ(p.errors, std::vector<std::string>{c.error});
    }
}

const std::string kTooLarge = "(so that its square stays finite in single precision)";
const std::string kTooSmall = "(so that its square stays a normal single-precision number)";

} // namespace

// ---------------------------------------------------------------------------
// Lengths and coordinates: |v| <= 1e18, positive lengths and scales >= 1e-18
// ---------------------------------------------------------------------------

TEST(SceneLimits, CoordinatesAtMost1e18) {
    const std::string magnitude = ": must have a magnitude of at most 1e+18 " + kTooLarge;
    expect_cases({
        {R"({"lights": [{"position": [0, 1e19, 0]}]})",
         "/lights/0/position/1" + magnitude + ", got 1e+19"},
        {R"({"lights": [{"position": [0, -1e18, 1e18]}]})", ""},
        {R"({"objects": [{"mesh": "a.obj", "position": [-1.5e18, 0, 0]}]})",
         "/objects/0/position/0" + magnitude + ", got -1.5e+18"},
        {R"({"objects": [{"mesh": "a.obj", "position": [-1e18, 0, 0]}]})", ""},
        {R"({"camera": {"position": [0, 0, 2e18]}})",
         "/camera/position/2" + magnitude + ", got 2e+18"},
        {R"({"camera": {"target": [1e30, 0, 0]}})", "/camera/target/0" + magnitude + ", got 1e+30"},
        {R"({"camera": {"position": [1e18, 0, 0], "target": [-1e18, 0, 0]}})", ""},
        {R"({"lights": [{"animation": {"orbit": {"center": [1e19, 0, 0]}}}]})",
         "/lights/0/animation/orbit/center/0" + magnitude + ", got 1e+19"},
        {R"({"lights": [{"animation": {"orbit": {"radius": 1e19}}}]})",
         "/lights/0/animation/orbit/radius: must be at most 1e+18 " + kTooLarge + ", got 1e+19"},
        {R"({"lights": [{"animation": {"orbit": {"center": [1e18, 0, 0], "radius": 1e18}}}]})", ""},
        {R"({"lights": [{"animation": {"path": {"keys": [[0, 0, 0, 0], [1, 0, -1e20, 0]]}}}]})",
         "/lights/0/animation/path/keys/1/2" + magnitude + ", got -1e+20"},
        {R"({"lights": [{"animation": {"path": {"keys": [[0, 0, 0, 0], [1, 0, -1e18, 0]]}}}]})",
         ""},
        {R"({"camera": {"far": 1e19}})", "/camera/far" + magnitude + ", got 1e+19"},
        {R"({"camera": {"far": 1e18}})", ""},
        // Times are double-precision only (animation is evaluated on the CPU).
        {R"({"lights": [{"animation": {"path": {"keys": [[-1e300, 0, 0, 0], [1e300, 0, 0, 0]]}}}]})",
         ""},
    });
}

TEST(SceneLimits, PositiveLengthsAndScalesAtLeast1eMinus18) {
    expect_cases({
        {R"({"lights": [{"radius": 1e-19}]})",
         "/lights/0/radius: must be at least 1e-18 " + kTooSmall + ", got 1e-19"},
        {R"({"lights": [{"radius": 1e-18}]})", ""},
        {R"({"lights": [{"radius": 2e18}]})",
         "/lights/0/radius: must be at most 1e+18 " + kTooLarge + ", got 2e+18"},
        {R"({"lights": [{"radius": 1e18}]})", ""},
        {R"({"camera": {"near": 1e-50}})",
         "/camera/near: must be at least 1e-18 " + kTooSmall + ", got 1e-50"},
        {R"({"camera": {"near": 1e-18}})", ""},
        {R"({"objects": [{"mesh": "a.obj", "scale": 1e-19}]})",
         "/objects/0/scale: must have a magnitude of at least 1e-18 " + kTooSmall + ", got 1e-19"},
        {R"({"objects": [{"mesh": "a.obj", "scale": [1, -1e19, 1]}]})",
         "/objects/0/scale/1: must have a magnitude of at most 1e+18 " + kTooLarge +
             ", got -1e+19"},
        {R"({"objects": [{"mesh": "a.obj", "scale": [1e-18, -1e18, 1]}]})", ""},
        // Zero keeps its own message.
        {R"({"objects": [{"mesh": "a.obj", "scale": 0}]})",
         "/objects/0/scale: must be a non-zero number, got 0"},
    });
}

// ---------------------------------------------------------------------------
// Light power: color x intensity x (1 + |pulse amplitude|) <= 1e30
// ---------------------------------------------------------------------------

TEST(SceneLimits, LightPowerAtMost1e30) {
    const std::string head = "/lights/0: light power too large: color * intensity * pulse peak "
                             "(1 + |amplitude|) = ";
    const std::string tail = "; it must be at most 1e+30 so that the light passes stay finite in "
                             "single precision; lower the intensity or the color";
    expect_cases({
        {R"({"lights": [{"color": [1, 1, 1], "intensity": 1e300}]})",
         head + "1 (/lights/0/color/0) * 1e+300 * 1 = 1e+300" + tail},
        {R"({"lights": [{"intensity": 1e300}]})",
         head + "1 (the default color) * 1e+300 * 1 = 1e+300" + tail},
        {R"({"lights": [{"color": [1e20, 1, 1], "intensity": 1e20}]})",
         head + "1e+20 (/lights/0/color/0) * 1e+20 * 1 = 1e+40" + tail},
        {R"({"lights": [{"color": [1, 1e300, 1], "intensity": 1e300}]})",
         head + "1e+300 (/lights/0/color/1) * 1e+300 * 1 = more than 1e+308" + tail},
        {R"({"lights": [{"color": [1e15, 1, 1e15], "intensity": 1e15}]})", ""},
        // The pulse's peak counts: 1e29 * (1 + 9) is at the limit, 1 + |-10| past it.
        {R"({"lights": [{"intensity": 1e29, "animation": {"pulse": {"amplitude": 9}}}]})", ""},
        {R"({"lights": [{"intensity": 1e29, "animation": {"pulse": {"amplitude": -10}}}]})",
         head + "1 (the default color) * 1e+29 * 11 = 1.1e+30" + tail},
        // Every key of a color path counts, named by its pointer.
        {R"({"lights": [{"intensity": 10, "animation": {"color": {"keys": [[0, 1, 1, 1],
             [1, 0, 1e30, 0]]}}}]})",
         head + "1e+30 (/lights/0/animation/color/keys/1/2) * 10 * 1 = 1e+31" + tail},
        {R"({"lights": [{"intensity": 1, "animation": {"color": {"keys": [[0, 1, 1, 1],
             [1, 0, 1e30, 0]]}}}]})",
         ""},
        // A dark light is fine, however bright its color.
        {R"({"lights": [{"color": [1e300, 1e300, 1e300], "intensity": 0}]})", ""},
    });
}

// ---------------------------------------------------------------------------
// Values the GPU takes as floats, where 0 is invalid: normal floats
// ---------------------------------------------------------------------------

TEST(SceneLimits, SpecularPowerAndUvScaleAreNormalFloats) {
    const std::string normal = "(the smallest normal single-precision number; smaller becomes 0 "
                               "on the GPU)";
    expect_cases({
        {R"({"materials": {"m": {"specular_power": 1e-50}}})",
         "/materials/m/specular_power: must be at least 1.1754943508222875e-38 " + normal +
             ", got 1e-50"},
        {R"({"materials": {"m": {"specular_power": 1.1754943508222875e-38}}})", ""},
        {R"({"materials": {"m": {"specular_power": 1e39}}})",
         "/materials/m/specular_power: must be a number within single-precision range, got "
         "1e+39"},
        {R"({"objects": [{"mesh": "a.obj", "uv_scale": [1e-50, 1]}]})",
         "/objects/0/uv_scale/0: must have a magnitude of at least 1.1754943508222875e-38 " +
             normal + ", got 1e-50"},
        {R"({"objects": [{"mesh": "a.obj", "uv_scale": -1e-40}]})",
         "/objects/0/uv_scale: must have a magnitude of at least 1.1754943508222875e-38 " + normal +
             ", got -1e-40"},
        {R"({"objects": [{"mesh": "a.obj", "uv_scale": [-1e-30, 3e38]}]})", ""},
        {R"({"objects": [{"mesh": "a.obj", "uv_scale": [1, 1e39]}]})",
         "/objects/0/uv_scale/1: must be a number within single-precision range, got 1e+39"},
        {R"({"materials": {"m": {"parallax_scale": 1e19}}})",
         "/materials/m/parallax_scale: must have a magnitude of at most 1e+18 (so that the "
         "parallax offset stays finite in single precision), got 1e+19"},
        {R"({"materials": {"m": {"parallax_scale": 1e18, "parallax_bias": -1e18}}})", ""},
        // Slot colors and the ambient are floats already.
        {R"({"materials": {"m": {"emissive": [0, 1e39, 0]}}})",
         "/materials/m/emissive/1: must be a number within single-precision range, got 1e+39"},
    });
}

// ---------------------------------------------------------------------------
// The perspective projection fits single precision
// ---------------------------------------------------------------------------

TEST(SceneLimits, FieldOfViewKeepsTheProjectionScaleBelow1e18) {
    const std::string message = "/camera/fov_y_deg: is too small: the projection scale "
                                "1/tan(fov_y_deg / 2) = ";
    const std::string hint =
        " must be below 1e+18 to fit single precision; use at least 1.2e-16 degrees, got ";
    expect_cases({
        {R"({"camera": {"fov_y_deg": 1e-40}})", message + "1.14591559e+42" + hint + "1e-40"},
        // 1/tan(0.55e-16 degrees) = 1.04e18.
        {R"({"camera": {"fov_y_deg": 1.1e-16}})", message + "1.04174145e+18" + hint + "1.1e-16"},
        {R"({"camera": {"fov_y_deg": 1.2e-16}})", ""},
        {R"({"camera": {"fov_y_deg": 179.99999999999997}})", ""},
    });
}

TEST(SceneLimits, CaptureFrameCamerasMeetTheSameLimits) {
    EXPECT_EQ(capture_errors(R"({"frames": [{"camera": {"fov_y_deg": 1e-40, "near": 1e-50,
        "position": [0, 0, 1e19]}}]})"),
              (std::vector<std::string>{
                  "/frames/0/camera/position/2: must have a magnitude of at most 1e+18 " +
                      kTooLarge + ", got 1e+19",
                  "/frames/0/camera/fov_y_deg: is too small: the projection scale 1/tan(fov_y_deg "
                  "/ 2) = 1.14591559e+42 must be below 1e+18 to fit single precision; use at "
                  "least 1.2e-16 degrees, got 1e-40",
                  "/frames/0/camera/near: must be at least 1e-18 " + kTooSmall + ", got 1e-50",
              }));
    EXPECT_TRUE(capture_errors(R"({"frames": [{"camera": {"fov_y_deg": 1e-15, "near": 1e-18,
        "far": 1e18}}]})")
                    .empty());
    // A frame camera must not sit on its target either.
    EXPECT_EQ(capture_errors(R"({"frames": [{"camera": {"position": [0, 1, 1e-12]}}]})"),
              (std::vector<std::string>{"/frames/0/camera: position and target are only 1e-12 "
                                        "apart, too close for a view direction; they must be "
                                        "more than 1e-09 apart"}));
}

// ---------------------------------------------------------------------------
// A camera keeps off its target, at rest and at every time of its motion
// ---------------------------------------------------------------------------

TEST(SceneLimits, CameraAtRestTooCloseToItsTarget) {
    expect_cases({
        {R"({"camera": {"position": [0, 1, 1e-10]}})",
         "/camera: position and target are only 1e-10 apart, too close for a view direction; "
         "they must be more than 1e-09 apart"},
        // Underflow must not make a tiny distance read 0 or pass.
        {R"({"camera": {"position": [1e-200, 0, 1], "target": [0, 0, 1]}})",
         "/camera: position and target are only 1e-200 apart, too close for a view direction; "
         "they must be more than 1e-09 apart"},
        // Relative, not absolute: a scene scaled down by 1e-12 keeps its camera.
        {R"({"camera": {"position": [0, 5e-12, 5e-12], "target": [0, 0, 0], "near": 1e-15,
             "far": 1e-10}})",
         ""},
        // Relative to the magnitudes: 1 apart at 1e10 is 1e-10 of them, and fine.
        {R"({"camera": {"position": [1e10, 0, 1], "target": [1e10, 0, 0]}})",
         "/camera: position and target are only 1 apart, too close for a view direction; they "
         "must be more than 10 apart"},
        {R"({"camera": {"position": [1e10, 0, 11], "target": [1e10, 0, 0]}})", ""},
        {R"({"camera": {"position": [0, 1, 1e-6]}})", ""},
    });
}

TEST(SceneLimits, LinearCameraPathThroughItsTargetIsRejectedWithTheTime) {
    // From (-2, 1, 0) at t = 0 to (2, 1, 0) at t = 4: through the target (0, 1, 0) at t = 2.
    Parsed p = parse_text(R"({"camera": {"animation": {"path": {
        "keys": [[0, -2, 1, 0], [4, 2, 1, 0]]}}}})");
    ASSERT_EQ(p.errors.size(), 1u) << p.diag.to_string();
    EXPECT_EQ(p.errors[0], "/camera/animation/path: the camera comes within 0 of its target "
                           "[0, 1, 0] at t = 2 s (between keys 0 and 1), too close for a view "
                           "direction (it must stay more than 2.23606798e-09 away); move the "
                           "path's keys "
                           "or the target");
    EXPECT_FALSE(p.scene.camera.motion.path) << "rejected: no path to render";

    // Passing 1e-3 away is fine.
    EXPECT_TRUE(parse_text(R"({"camera": {"animation": {"path": {
        "keys": [[0, -2, 1.001, 0], [4, 2, 1.001, 0]]}}}})")
                    .errors.empty());
    // A key on the target (a step path shows only keys): the key's time.
    Parsed step = parse_text(R"({"camera": {"animation": {"path": {"interpolation": "step",
        "keys": [[0, -2, 1.001, 0], [3.5, 0, 1, 0], [4, 2, 1, 0]]}}}})");
    ASSERT_EQ(step.errors.size(), 1u) << step.diag.to_string();
    EXPECT_TRUE(contains(step.errors[0], "at t = 3.5 s (key 1)")) << step.errors[0];
    // The same keys stepped over the target's neighbourhood only: fine.
    EXPECT_TRUE(parse_text(R"({"camera": {"animation": {"path": {"interpolation": "step",
        "keys": [[0, -2, 1, 0], [4, 2, 1, 0]]}}}})")
                    .errors.empty());
}

TEST(SceneLimits, CatmullRomCameraPathThroughItsTargetIsRejected) {
    Path path;
    path.interpolation = Interpolation::CatmullRom;
    path.keys = {{0.0, {-2, 0, 0}}, {1.0, {-1, 1, 0}}, {2.0, {1, 1.5, 0.5}}, {3.0, {2, 0, 0}}};
    // A point of the middle segment halfway between two of the 256 samples, which are
    // ~0.01 apart along the curve: only the refinement finds it within 1e-9.
    const double s = (100.0 + 0.37) / 256.0;
    const glm::dvec3 target = path_value(path, 1.0 + s);
    ASSERT_GT(glm::length(path_value(path, 1.0 + 100.0 / 256.0) - target), 1e-3);

    std::string keys = "[";
    for (std::size_t i = 0; i < path.keys.size(); ++i)
        keys += (i ? ", [" : "[") + num(path.keys[i].time) + ", " + num(path.keys[i].value.x) +
                ", " + num(path.keys[i].value.y) + ", " + num(path.keys[i].value.z) + "]";
    keys += "]";
    auto scene = [&](const glm::dvec3& t) {
        return R"({"camera": {"position": [0, 5, 5], "target": )" + vec(t) +
               R"(, "animation": {"path": {"interpolation": "catmull-rom", "keys": )" + keys +
               "}}}}";
    };
    Parsed p = parse_text(scene(target));
    ASSERT_EQ(p.errors.size(), 1u) << p.diag.to_string();
    const std::string& e = p.errors[0];
    EXPECT_TRUE(contains(e, "/camera/animation/path: the camera comes within ")) << e;
    EXPECT_TRUE(contains(e, " s (between keys 1 and 2)")) << e;
    const std::size_t at = e.find("at t = ");
    ASSERT_NE(at, std::string::npos) << e;
    EXPECT_NEAR(std::strtod(e.c_str() + at + 7, nullptr), 1.0 + s, 1e-8) << e;

    // 1e-3 off the curve: fine.
    EXPECT_TRUE(parse_text(scene(target + glm::dvec3(0, 0, 1e-3))).errors.empty());
}

TEST(SceneLimits, CameraOrbitThroughItsTargetIsRejectedWithTheTime) {
    // About +Y through (0, 1, 0), radius 2, starting at +X (the rest position): X turns
    // towards -Z, so the camera is at +Z = (0, 1, 2) three quarters of 8 s later.
    Parsed p = parse_text(R"({"camera": {"position": [2, 1, 0], "target": [0, 1, 2],
        "animation": {"orbit": {"center": [0, 1, 0], "period_s": 8}}}})");
    ASSERT_EQ(p.errors.size(), 1u) << p.diag.to_string();
    EXPECT_EQ(p.errors[0], "/camera/animation/orbit: the camera comes within 0 of its target "
                           "[0, 1, 2] at t = 6 s, too close for a view direction (it must stay "
                           "more than 3e-09 away); move the orbit's center, axis or "
                           "radius, or the target");
    EXPECT_FALSE(p.scene.camera.motion.orbit);

    // The phase moves the time: starting at -Z, half a turn from +Z, it gets there at 4 s.
    Parsed phased = parse_text(R"({"camera": {"position": [2, 1, 0], "target": [0, 1, 2],
        "animation": {"orbit": {"center": [0, 1, 0], "period_s": 8, "phase_deg": 90}}}})");
    ASSERT_EQ(phased.errors.size(), 1u) << phased.diag.to_string();
    EXPECT_TRUE(contains(phased.errors[0], "at t = 4 s")) << phased.errors[0];

    // Passing 1e-3 away (inside the circle, or above its plane) is fine.
    EXPECT_TRUE(parse_text(R"({"camera": {"position": [2, 1, 0], "target": [0, 1, 1.999],
        "animation": {"orbit": {"center": [0, 1, 0], "period_s": 8}}}})")
                    .errors.empty());
    EXPECT_TRUE(parse_text(R"({"camera": {"position": [2, 1, 0], "target": [0, 1.001, 2],
        "animation": {"orbit": {"center": [0, 1, 0], "period_s": 8}}}})")
                    .errors.empty());

    // An orbit of radius 0 about the target's height keeps the camera on it from t = 0.
    Parsed still = parse_text(R"({"camera": {"position": [0, 1, 3], "target": [0, 1, 0],
        "animation": {"orbit": {"center": [0, 1, 0], "radius": 0}}}})");
    ASSERT_EQ(still.errors.size(), 1u) << still.diag.to_string();
    EXPECT_TRUE(contains(still.errors[0], "within 0 of its target [0, 1, 0] at t = 0 s"))
        << still.errors[0];

    // The default orbit (center on the axis through the target) never reaches it.
    EXPECT_TRUE(parse_text(R"({"camera": {"position": [2, 1, 0], "target": [0, 1, 2],
        "animation": {"orbit": {}}}})")
                    .errors.empty());
}

TEST(SceneLimits, CameraAtNeverGivesADegenerateView) {
    auto check = [](const Camera& camera, double time) {
        CameraState s = camera_at(camera, time);
        glm::dmat4 view = glm::lookAt(s.position, s.target, s.up);
        for (int c = 0; c < 4; ++c)
            EXPECT_TRUE(finite(glm::dvec3(view[c]))) << "column " << c;
        EXPECT_GT(glm::length(s.target - s.position), 0.0);
        return s;
    };
    Camera on_target; // unvalidated input: the camera on its target
    on_target.position = on_target.target;
    CameraState s = check(on_target, 0.0);
    EXPECT_EQ(glm::normalize(s.target - s.position), glm::dvec3(0, 0, -1));

    Camera tiny; // a view direction 1e-200 long keeps its direction
    tiny.target = {0, 0, 0};
    tiny.position = {1e-200, 0, 0};
    s = check(tiny, 0.0);
    EXPECT_EQ(glm::normalize(s.target - s.position), glm::dvec3(-1, 0, 0));

    Camera through; // a path through the target
    through.motion.path = Path{};
    through.motion.path->keys = {{0.0, {-2, 1, 0}}, {4.0, {2, 1, 0}}};
    check(through, 2.0);

    Camera tiny_up; // an up vector that squares to 0
    tiny_up.up = {0, 1e-200, 0};
    s = check(tiny_up, 0.0);
    EXPECT_EQ(s.up, glm::dvec3(0, 1, 0));
}

// ---------------------------------------------------------------------------
// Orbit axes of any non-zero scale
// ---------------------------------------------------------------------------

TEST(SceneLimits, TinyOrbitAxisMovesLikeAUnitOne) {
    Parsed p = parse_text(R"({"lights": [
        {"animation": {"orbit": {"axis": [1e-200, 0, 0], "radius": 2, "period_s": 7}}},
        {"animation": {"orbit": {"axis": [1, 0, 0], "radius": 2, "period_s": 7}}},
        {"animation": {"orbit": {"axis": [1e-300, 0, 4e-301], "radius": 2, "period_s": 7}}},
        {"animation": {"orbit": {"axis": [1e300, 0, 4e299], "radius": 2, "period_s": 7}}},
        {"animation": {"orbit": {"axis": [1, 0, 0.4], "radius": 2, "period_s": 7}}},
        {"animation": {"orbit": {"axis": [5e-324, 0, 0], "radius": 2, "period_s": 7}}}]})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    for (double t : {0.0, 0.3, 1.75, 3.5, 6.9, 100.0}) {
        SCOPED_TRACE(t);
        const glm::dvec3 unit = light_at(p.scene.lights[1], t).position;
        EXPECT_EQ(light_at(p.scene.lights[0], t).position, unit);
        EXPECT_EQ(light_at(p.scene.lights[5], t).position, unit); // the least subnormal
        // Not +Y: about X the orbit stays in the YZ plane.
        EXPECT_EQ(unit.x, 0.0);
        const glm::dvec3 tilted = light_at(p.scene.lights[4], t).position;
        for (int i : {2, 3}) {
            const glm::dvec3 q = light_at(p.scene.lights[static_cast<std::size_t>(i)], t).position;
            EXPECT_NEAR(q.x, tilted.x, 1e-12);
            EXPECT_NEAR(q.y, tilted.y, 1e-12);
            EXPECT_NEAR(q.z, tilted.z, 1e-12);
        }
    }

    // A camera orbit likewise: no "too far from the orbit axis", the same motion.
    Parsed tiny = parse_text(R"({"camera": {"position": [0, 1, 4], "target": [0, 1, 0],
        "up": [0, 1e-200, 0], "animation": {"orbit": {"axis": [1e-200, 0, 0], "period_s": 9}}}})");
    Parsed unit = parse_text(R"({"camera": {"position": [0, 1, 4], "target": [0, 1, 0],
        "up": [0, 1, 0], "animation": {"orbit": {"axis": [1, 0, 0], "period_s": 9}}}})");
    ASSERT_TRUE(tiny.errors.empty()) << tiny.diag.to_string();
    ASSERT_TRUE(unit.errors.empty()) << unit.diag.to_string();
    for (double t : {0.0, 1.0, 2.25, 4.5, 8.0}) {
        SCOPED_TRACE(t);
        CameraState a = camera_at(tiny.scene.camera, t), b = camera_at(unit.scene.camera, t);
        EXPECT_EQ(a.position, b.position);
        EXPECT_TRUE(finite(a.position));
        EXPECT_EQ(glm::lookAt(a.position, a.target, a.up), glm::lookAt(b.position, b.target, b.up));
    }
}

TEST(SceneLimits, ZeroOrbitAxisIsRejected) {
    expect_cases({
        {R"({"lights": [{"animation": {"orbit": {"axis": [0, 0, 0]}}}]})",
         "/lights/0/animation/orbit/axis: must be a non-zero vector, got [0,0,0]"},
        {R"({"lights": [{"animation": {"orbit": {"axis": [0, -0.0, 0]}}}]})",
         "/lights/0/animation/orbit/axis: must be a non-zero vector, got [0,0,0]"},
        {R"({"camera": {"animation": {"orbit": {"axis": [0, 0, 0]}}}})",
         "/camera/animation/orbit/axis: must be a non-zero vector, got [0,0,0]"},
        {R"({"camera": {"up": [0, 0, 0]}})", "/camera/up: must be a non-zero vector, got [0,0,0]"},
    });
}
