#include "support/gl_support.h"
#include "support/scene_edits.h"

#include "backend/backend.h"
#include "gl/context.h"
#include "gl/gl.h"
#include "io/image_file.h"
#include "io/io.h"
#include "renderer/renderer.h"
#include "report/report.h"
#include "scene/state.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace lanterne::test {

namespace {

// The context lives for the whole test binary.
class ContextEnvironment : public ::testing::Environment {
  public:
    // Without a context every test would be skipped, and a skipped test passes:
    // fail the whole binary instead.
    void SetUp() override {
        std::string error;
        if (!context_.open(64, 64, "lanterne gl tests", false, &error)) {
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
    // The player's hidden window, so that the tests' context is the one it renders in.
    gl::WindowContext context_;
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
    bool found = false;
    build_onto(masked, [&](SceneBuilder& builder) {
        const int glow_index = builder.add_material(glow);
        for (Object& o : masked.objects)
            if (o.name == object) {
                found = true;
                o.material = glow_index; // finish() gives every submesh the glow
            }
    });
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

void expect_same(const Picture& a, const Picture& b, const std::string& what) {
    Difference d = compare(a, b);
    EXPECT_LT(d.mean, golden_max_mean) << what;
    EXPECT_LT(d.fraction_over, golden_max_fraction_over_8) << what;
    EXPECT_LE(d.max, golden_max_difference) << what;
    if (d.fraction_over >= golden_max_fraction_over_8) {
        save(a, what + "_a");
        save(b, what + "_b");
        save(difference_image(a, b), what + "_diff");
    }
}

RenderSettings tier(Quality quality) {
    RenderSettings settings;
    settings.quality = quality;
    settings.mipmaps = false;
    return settings;
}

} // namespace lanterne::test
