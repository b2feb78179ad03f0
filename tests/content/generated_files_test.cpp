// What make_content writes is what content/ holds: the generators' textures,
// pixel for pixel, and their models and MTL, byte for byte. A change to a
// generator that would change the committed content fails here.
#include "base/diagnostics.h"
#include "content/content.h"
#include "io/image_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace lanterne;

namespace {

const std::string kContent = LANTERNE_SOURCE_DIR "/content";

std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

TEST(GeneratedContent, TexturesAreTheCommittedOnes) {
    const std::vector<content::TextureFile> textures = content::textures();
    ASSERT_EQ(textures.size(), 11u);
    for (const content::TextureFile& t : textures) {
        SCOPED_TRACE(t.file);
        Diagnostics diag;
        const Image committed = load_image(kContent + "/textures/" + t.file, t.file, "", diag);
        ASSERT_TRUE(diag.empty());
        ASSERT_EQ(committed.width, t.width);
        ASSERT_EQ(committed.height, t.height);
        ASSERT_EQ(t.rgb.size(), std::size_t(t.width) * t.height * 3);
        std::size_t differing = 0;
        for (std::size_t i = 0; i < std::size_t(t.width) * t.height; ++i)
            for (int c = 0; c < 3; ++c)
                differing += t.rgb[3 * i + c] != committed.rgba[4 * i + c];
        EXPECT_EQ(differing, 0u);
    }
}

TEST(GeneratedContent, ModelsAreTheCommittedOnes) {
    std::vector<content::ModelFile> models;
    std::string error;
    ASSERT_TRUE(content::model_files(&models, &error)) << error;
    ASSERT_EQ(models.size(), 9u);
    for (const content::ModelFile& m : models) {
        SCOPED_TRACE(m.file);
        EXPECT_TRUE(m.text == file_text(kContent + "/models/" + m.file));
    }
}

} // namespace
