// Capture scripts: size, frames, names, camera overrides, and their errors.
#include "io/io.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace lanterne;
namespace fs = std::filesystem;

namespace {

std::string data(const std::string& relative) {
    return (fs::path(LANTERNE_TEST_DATA) / relative).lexically_normal().string();
}

using test::TempFile;

Camera scene_camera() {
    Camera c;
    c.position = {1, 2, 3};
    c.target = {0, 1, 0};
    c.up = {0, 1, 0};
    c.fov_y_deg = 50;
    c.near = 0.2;
    c.far = 80;
    c.motion.orbit = Orbit{};
    return c;
}

struct Parsed {
    CaptureScript script;
    Diagnostics diag;
    std::vector<std::string> errors; // "pointer: message"
};

Parsed parse_text(const std::string& json, const Camera& camera = scene_camera()) {
    TempFile file(json);
    Parsed p;
    p.script = parse_capture_script(file.path(), camera, p.diag);
    for (const Diagnostic& d : p.diag.items()) {
        EXPECT_EQ(d.file, file.path());
        p.errors.push_back(d.path + ": " + d.message);
    }
    return p;
}

void expect_vec(const glm::dvec3& actual, const glm::dvec3& expected) {
    EXPECT_DOUBLE_EQ(actual.x, expected.x);
    EXPECT_DOUBLE_EQ(actual.y, expected.y);
    EXPECT_DOUBLE_EQ(actual.z, expected.z);
}

TEST(CaptureScript, ParsesFramesAndCameraOverrides) {
    Diagnostics diag;
    CaptureScript s = parse_capture_script(data("scenes/capture/basic.json"), scene_camera(), diag);
    ASSERT_TRUE(diag.empty()) << diag.to_string();
    EXPECT_EQ(s.width, 320);
    EXPECT_EQ(s.height, 200);
    ASSERT_EQ(s.frames.size(), 3u);

    EXPECT_EQ(s.frames[0].name, "start");
    EXPECT_DOUBLE_EQ(s.frames[0].time, 0.0);
    EXPECT_FALSE(s.frames[0].has_camera);

    const CaptureFrame& f = s.frames[1];
    EXPECT_EQ(f.name, "frame_0001");
    EXPECT_DOUBLE_EQ(f.time, 1.5);
    ASSERT_TRUE(f.has_camera);
    expect_vec(f.camera.position, {0, 2, 5});
    EXPECT_DOUBLE_EQ(f.camera.fov_y_deg, 30.0);
    // Keys not given keep the scene camera's; the scene camera's motion is dropped.
    expect_vec(f.camera.target, {0, 1, 0});
    expect_vec(f.camera.up, {0, 1, 0});
    EXPECT_DOUBLE_EQ(f.camera.near.value_or(-1.0), 0.2);
    EXPECT_DOUBLE_EQ(f.camera.far.value_or(-1.0), 80.0);
    EXPECT_FALSE(f.camera.motion.orbit.has_value());
    EXPECT_FALSE(f.camera.motion.path.has_value());

    EXPECT_EQ(s.frames[2].name, "frame_0002");
    EXPECT_DOUBLE_EQ(s.frames[2].time, 3.0);
    EXPECT_FALSE(s.frames[2].has_camera);
}

TEST(CaptureScript, Defaults) {
    Parsed p = parse_text(R"({"frames": [{}, {"time": 2}]})");
    ASSERT_TRUE(p.errors.empty()) << p.diag.to_string();
    EXPECT_EQ(p.script.width, 640);
    EXPECT_EQ(p.script.height, 480);
    ASSERT_EQ(p.script.frames.size(), 2u);
    EXPECT_EQ(p.script.frames[0].name, "frame_0000");
    EXPECT_DOUBLE_EQ(p.script.frames[0].time, 0.0);
    EXPECT_EQ(p.script.frames[1].name, "frame_0001");
    EXPECT_DOUBLE_EQ(p.script.frames[1].time, 2.0);

    // A full camera override.
    Parsed full = parse_text(R"({"size": [16384, 1], "frames": [{"camera": {
        "position": [5, 6, 7], "target": [1, 1, 1], "up": [0, 0, 1], "fov_y_deg": 90,
        "near": 1, "far": 2}}]})");
    ASSERT_TRUE(full.errors.empty()) << full.diag.to_string();
    EXPECT_EQ(full.script.width, 16384);
    EXPECT_EQ(full.script.height, 1);
    const Camera& c = full.script.frames[0].camera;
    expect_vec(c.position, {5, 6, 7});
    expect_vec(c.target, {1, 1, 1});
    expect_vec(c.up, {0, 0, 1});
    EXPECT_DOUBLE_EQ(c.fov_y_deg, 90.0);
    EXPECT_DOUBLE_EQ(c.near.value_or(-1.0), 1.0);
    EXPECT_DOUBLE_EQ(c.far.value_or(-1.0), 2.0);

    // An integral float is an integer.
    Parsed floats = parse_text(R"({"size": [640.0, 360], "frames": [{"name": "a.b-c_D9"}]})");
    ASSERT_TRUE(floats.errors.empty()) << floats.diag.to_string();
    EXPECT_EQ(floats.script.width, 640);
    EXPECT_EQ(floats.script.height, 360);
    EXPECT_EQ(floats.script.frames[0].name, "a.b-c_D9");
}

TEST(CaptureScript, AllErrorsReported) {
    const std::string file = data("scenes/capture/errors.json");
    Diagnostics diag;
    EXPECT_NO_THROW(parse_capture_script(file, scene_camera(), diag));
    const std::vector<std::string> expected = {
        "/frams: unknown key \"frams\"; did you mean \"frames\"?",
        "/size/0: must be a positive integer at most 16384, got 0",
        "/size/1: must be a positive integer at most 16384, got 20000",
        "/frames/0/time: must be a number, got \"soon\"",
        "/frames/0/name: must be a file name of letters, digits, '-', '_' and '.', got \"a/b\"",
        "/frames/1/camera/positon: unknown key \"positon\"; did you mean \"position\"?",
        "/frames/1/camera/fov_y_deg: must be a number in (0, 180), got 0",
        "/frames/2/name: duplicate frame name \"ok\" (also at /frames/1/name)",
        "/frames/3/tiem: unknown key \"tiem\"; did you mean \"time\"?",
    };
    ASSERT_EQ(diag.size(), expected.size()) << diag.to_string();
    // Each at its line and column (issue 21); the places are tested in errors_test.
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const Diagnostic& d = diag.items()[i];
        EXPECT_EQ(d.file, file);
        EXPECT_GT(d.line, 0) << d.to_string();
        EXPECT_EQ(d.path + ": " + d.message, expected[i]);
    }
}

TEST(CaptureScript, Errors) {
    struct Case {
        std::string json;
        std::vector<std::string> errors;
    };
    const Case cases[] = {
        {R"({})", {": missing required key \"frames\""}},
        {R"({"frames": []})", {"/frames: must be a non-empty array of frames, got []"}},
        {R"({"frames": {}})", {"/frames: must be a non-empty array of frames, got {}"}},
        {R"({"frames": [3]})", {"/frames/0: must be an object, got 3"}},
        {R"({"size": "big", "frames": [{}]})",
         {"/size: must be an array of 2 positive integers [width, height], each at most 16384, got "
          "\"big\""}},
        {R"({"size": [640], "frames": [{}]})",
         {"/size: must be an array of 2 positive integers [width, height], each at most 16384, got "
          "[640]"}},
        {R"({"size": [640.5, -1], "frames": [{}]})",
         {"/size/0: must be a positive integer at most 16384, got 640.5",
          "/size/1: must be a positive integer at most 16384, got -1"}},
        {R"({"frames": [{"time": null}]})", {"/frames/0/time: must be a number, got null"}},
        {R"({"frames": [{"name": ""}]})",
         {"/frames/0/name: must be a file name of letters, digits, '-', '_' and '.', got \"\""}},
        {R"({"frames": [{"name": ".."}]})",
         {"/frames/0/name: must be a file name of letters, digits, '-', '_' and '.', got \"..\""}},
        {R"({"frames": [{"name": "a b"}]})",
         {"/frames/0/name: must be a file name of letters, digits, '-', '_' and '.', got \"a b\""}},
        {R"({"frames": [{"name": "a\\b"}]})",
         {"/frames/0/name: must be a file name of letters, digits, '-', '_' and '.', got "
          "\"a\\\\b\""}},
        {R"({"frames": [{"name": 7}]})",
         {"/frames/0/name: must be a file name of letters, digits, '-', '_' and '.', got 7"}},
        {R"({"frames": [{"name": "frame_0001"}, {}]})",
         {"/frames/1: duplicate frame name \"frame_0001\" (also at /frames/0/name)"}},
        {R"({"frames": [{"camera": null}]})", {"/frames/0/camera: must be an object, got null"}},
        {R"({"frames": [{"camera": {"animation": {}}}]})",
         {"/frames/0/camera/animation: unknown key \"animation\""}},
        {R"({"frames": [{"camera": {"far": 0.1}}]})",
         {"/frames/0/camera/far: must be greater than near (0.2), got 0.1"}},
        {R"({"frames": [{"camera": {"near": -1}}]})",
         {"/frames/0/camera/near: must be a positive number, got -1"}},
        {R"({"frames": [{"camera": {"up": [0, 0, 0]}}]})",
         {"/frames/0/camera/up: must be a non-zero vector, got [0,0,0]"}},
        {R"({"frames": [{"camera": {"position": [0, 1, 0]}}]})",
         {"/frames/0/camera: position and target must differ"}},
        {R"({"frames": [{"camera": {"position": "x"}}]})",
         {"/frames/0/camera/position: must be an array of 3 numbers, got \"x\""}},
        {R"([1])", {": the capture script must be a JSON object, got [1]"}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.json);
        Parsed p;
        EXPECT_NO_THROW(p = parse_text(c.json));
        EXPECT_EQ(p.errors, c.errors);
    }
}

TEST(CaptureScript, MalformedAndMissingFiles) {
    TempFile bad("{\"frames\": [\n  {\"time\": 1,,}\n]}");
    Diagnostics diag;
    parse_capture_script(bad.path(), scene_camera(), diag);
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_EQ(diag.items()[0].file, bad.path());
    EXPECT_EQ(diag.items()[0].line, 2);
    EXPECT_EQ(diag.items()[0].column, 14);
    EXPECT_EQ(diag.items()[0].path, "");
    EXPECT_EQ(diag.items()[0].message.rfind("invalid JSON: syntax error", 0), 0u)
        << diag.items()[0].message;

    Diagnostics missing;
    const std::string path = data("scenes/capture/no_such_script.json");
    CaptureScript s = parse_capture_script(path, scene_camera(), missing);
    ASSERT_EQ(missing.size(), 1u);
    EXPECT_EQ(missing.items()[0].to_string(), path + ": cannot read capture script: no such file");
    EXPECT_TRUE(s.frames.empty());
}

} // namespace
