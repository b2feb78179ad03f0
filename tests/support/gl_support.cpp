#include "support/gl_support.h"

#include "backend/backend.h"
#include "gl/gl.h"
#include "io/image_file.h"
#include "io/io.h"
#include "report/report.h"
#include "scene/state.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

namespace lanterne::test {

namespace {

// The tests' own hidden window, so that they compile nothing from programs/: the
// compatibility profile the ARB programs need, depth and stencil as the player's
// window has them (the light passes shade each pixel once through the stencil).
class HiddenContext {
  public:
    HiddenContext() = default;
    HiddenContext(const HiddenContext&) = delete;
    HiddenContext& operator=(const HiddenContext&) = delete;
    ~HiddenContext() {
        if (window_) {
            glfwDestroyWindow(window_);
            glfwTerminate();
        }
    }

    bool open(std::string* error) {
        static std::string last_glfw_error;
        glfwSetErrorCallback([](int, const char* message) { last_glfw_error = message; });
        // A busy Xvfb under a parallel test run refuses a connection now and then.
        bool initialized = glfwInit();
        for (int attempt = 0; !initialized && std::getenv("DISPLAY") && attempt < 10; ++attempt) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            initialized = glfwInit();
        }
        if (!initialized) {
            *error = "cannot initialize GLFW: " + last_glfw_error +
                     " (is there a display? headless: run under xvfb-run)";
            return false;
        }
        glfwDefaultWindowHints();
        glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
        glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
        glfwWindowHint(GLFW_DEPTH_BITS, 24);
        glfwWindowHint(GLFW_STENCIL_BITS, 8);
        window_ = glfwCreateWindow(64, 64, "lanterne gl tests", nullptr, nullptr);
        if (!window_) {
            glfwTerminate();
            *error = "cannot create an OpenGL window: " + last_glfw_error;
            return false;
        }
        glfwMakeContextCurrent(window_);
        return gl::init_glew(error);
    }

  private:
    GLFWwindow* window_ = nullptr;
};

// The context lives for the whole test binary.
class ContextEnvironment : public ::testing::Environment {
  public:
    // Without a context every test would be skipped, and a skipped test passes:
    // fail the whole binary instead.
    void SetUp() override {
        std::string error;
        if (!context_.open(&error)) {
            std::fprintf(stderr, "gl tests: no OpenGL context: %s\n", error.c_str());
            std::exit(1);
        }
        std::vector<std::string> missing = missing_gl_capabilities();
        if (!missing.empty()) {
            std::fprintf(stderr, "gl tests: the driver lacks %s\n", missing.front().c_str());
            std::exit(1);
        }
    }

  private:
    HiddenContext context_;
};

const ::testing::Environment* const context_environment =
    ::testing::AddGlobalTestEnvironment(new ContextEnvironment);

} // namespace

std::string source_path(const std::string& relative) {
    return std::string(LANTERNE_SOURCE_DIR) + "/" + relative;
}

std::string data_path(const std::string& relative) {
    return std::string(LANTERNE_TEST_DATA) + "/" + relative;
}

Scene load(const std::string& path) {
    Diagnostics diag;
    Scene scene = load_scene(path, diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    return scene;
}

namespace {

// Renders one frame into a fresh target of `format` and returns what `read`
// takes from it; empty when the renderer cannot be built.
template <typename Read>
auto render_into(const Scene& scene, const RenderSettings& settings, const FrameView& view,
                 const RenderToggles& toggles, FrameStats* stats, GLenum format, Read read)
    -> decltype(read(std::declval<const gl::RenderTarget&>())) {
    Diagnostics diag;
    std::unique_ptr<Renderer> renderer = Renderer::create(scene, settings, diag);
    EXPECT_TRUE(renderer) << diag.to_string();
    if (!renderer)
        return {};
    gl::RenderTarget target;
    std::string error;
    EXPECT_TRUE(target.create(view.width, view.height, format, &error)) << error;
    target.bind();
    FrameStats frame = renderer->render(view, toggles);
    if (stats)
        *stats = frame;
    EXPECT_EQ(gl::take_error(), GLenum(GL_NO_ERROR));
    auto out = read(target);
    gl::RenderTarget::bind_default();
    return out;
}

} // namespace

Picture render_frame(const Scene& scene, const RenderSettings& settings, const FrameView& view,
                     const RenderToggles& toggles, FrameStats* stats) {
    Picture picture;
    picture.rgba = render_into(scene, settings, view, toggles, stats,
                               gl::output_color_format(scene.color.output == ColorEncoding::Srgb),
                               [](const gl::RenderTarget& t) { return t.read_rgba8(); });
    if (!picture.rgba.empty()) {
        picture.width = view.width;
        picture.height = view.height;
    }
    return picture;
}

std::vector<float> render_frame_float(const Scene& scene, const RenderSettings& settings,
                                      const FrameView& view, const RenderToggles& toggles) {
    return render_into(scene, settings, view, toggles, nullptr, GL_RGBA32F,
                       [](const gl::RenderTarget& t) { return t.read_rgba32f(); });
}

Picture render(const Scene& scene, double time, int width, int height,
               const RenderToggles& toggles) {
    return render_frame(scene, settings_of(scene),
                        {camera_at(scene.camera, time), width, height, time}, toggles);
}

std::vector<bool> object_mask(const Scene& scene, const std::string& object, int width,
                              int height) {
    Scene masked = scene;
    masked.lights.clear();
    masked.ambient = glm::vec3(0.0f);
    for (Material& m : masked.materials)
        m.emissive = {};
    // One extra material so shared materials do not light other objects.
    Material glow;
    glow.name = "mask glow";
    glow.emissive.kind = Slot::Kind::Constant;
    glow.emissive.constant = glm::vec3(1.0f);
    masked.materials.push_back(glow);
    int glow_index = int(masked.materials.size()) - 1;
    bool found = false;
    for (Object& o : masked.objects)
        if (o.name == object) {
            found = true;
            std::fill(o.submesh_materials.begin(), o.submesh_materials.end(), glow_index);
        }
    EXPECT_TRUE(found) << "no object named " << object;
    Picture p = render(masked, 0.0, width, height);
    std::vector<bool> mask(std::size_t(width) * height, false);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            mask[std::size_t(y) * width + x] = p.at(x, y, 0) > 128;
    return mask;
}

Difference compare(const Picture& a, const Picture& b, int over, const std::vector<bool>* mask) {
    Difference d;
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    if (a.rgba.size() != b.rgba.size())
        return d;
    const report::PixelFigures figures =
        report::compare_pixels(b.rgba, a.rgba, report::Channels::Rgb, over, mask);
    d.mean = figures.mean_diff;
    d.max = figures.max_diff;
    d.fraction_over = figures.fraction_beyond;
    d.pixels_changed = figures.pixels_changed;
    return d;
}

std::string save(const Picture& picture, const std::string& name) {
    std::filesystem::create_directories(LANTERNE_TEST_OUTPUT);
    std::string path = std::string(LANTERNE_TEST_OUTPUT) + "/" + name + ".png";
    std::string error;
    EXPECT_TRUE(
        write_png_atomic(path, picture.width, picture.height, 4, picture.rgba.data(), &error))
        << error;
    return path;
}

Picture difference_image(const Picture& a, const Picture& b) {
    Picture d = a;
    for (std::size_t i = 0; i < d.rgba.size() && i < b.rgba.size(); ++i)
        d.rgba[i] =
            (i % 4 == 3)
                ? 255
                : std::uint8_t(std::min(255, 8 * std::abs(int(a.rgba[i]) - int(b.rgba[i]))));
    return d;
}

} // namespace lanterne::test
