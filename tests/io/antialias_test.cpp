// The scene key "antialias" (issue 21: edges without stairs): 1, 2, 4 or 8 samples,
// every other value rejected with the allowed ones named, a typo of the key
// answered with the key.
#include "io/io.h"
#include "io/key_table.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace lanterne;

namespace {

struct Parsed {
    Scene scene;
    std::vector<std::string> errors; // "pointer: message"
};

Parsed parse_text(const std::string& json) {
    test::TempDir dir;
    Diagnostics diag;
    Parsed p;
    p.scene = parse_scene(dir.write("scene.json", json), diag);
    for (const Diagnostic& d : diag.items())
        p.errors.push_back(d.path + ": " + d.message);
    return p;
}

} // namespace

TEST(Antialias, DefaultIsOneSample) {
    Parsed p = parse_text("{}");
    EXPECT_TRUE(p.errors.empty());
    EXPECT_EQ(p.scene.antialias, 1);
}

TEST(Antialias, EachAllowedCountIsRead) {
    for (int samples : {1, 2, 4, 8}) {
        Parsed p = parse_text("{\"antialias\": " + std::to_string(samples) + "}");
        EXPECT_TRUE(p.errors.empty()) << samples;
        EXPECT_EQ(p.scene.antialias, samples);
    }
}

TEST(Antialias, OtherValuesAreRejectedNamingTheAllowedOnes) {
    for (const char* value : {"3", "16", "0", "2.5", "1e300"}) {
        Parsed p = parse_text(std::string("{\"antialias\": ") + value + "}");
        ASSERT_EQ(p.errors.size(), 1u) << value;
        EXPECT_NE(p.errors[0].find("/antialias: "), std::string::npos) << p.errors[0];
        EXPECT_EQ(p.scene.antialias, 1) << value;
        if (std::string(value) != "0") { // 0 is said to be not positive
            EXPECT_NE(p.errors[0].find("must be 1, 2, 4 or 8 samples per pixel, got "),
                      std::string::npos)
                << p.errors[0];
        }
    }
    Parsed text = parse_text(R"({"antialias": "4"})");
    ASSERT_EQ(text.errors.size(), 1u);
    EXPECT_EQ(text.errors[0].rfind("/antialias: ", 0), 0u) << text.errors[0];
}

TEST(Antialias, ATypoOfTheKeyGetsTheKeySuggested) {
    Parsed p = parse_text(R"({"antialais": 4})");
    ASSERT_EQ(p.errors.size(), 1u);
    EXPECT_EQ(p.errors[0], "/antialais: unknown key \"antialais\"; did you mean \"antialias\"?");
}

TEST(Antialias, TheKeyTableDescribesIt) {
    const key_table::Key& key = key_table::scene_table()["antialias"];
    EXPECT_EQ(key.default_json, "1");
    ASSERT_TRUE(key.range.has_value());
    EXPECT_EQ(key.range->hi, 8.0);
}
