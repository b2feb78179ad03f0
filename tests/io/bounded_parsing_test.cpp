// Parsing hostile JSON (issue 11): work linear in the file and messages bounded
// whatever the input: a huge key is echoed cut with its size, the errors of a file
// stop at kMaxErrorsPerFile with a count of the rest, duplicate keys keep their
// first place and last value, and suggestions still find ordinary typos.
#include "base/diagnostics.h"
#include "io/io.h"
#include "scene/scene.h"
#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace lanterne;

namespace {

using test::TempFile;

// The largest to_string() a file's errors may take: kMaxErrorsPerFile lines of a
// short file name, a pointer cut at kMaxPointerBytes and a message, plus the count line.
constexpr std::size_t kBound = (kMaxErrorsPerFile + 1) * 1024;

std::string last_line(const std::string& text) {
    std::size_t end = text.size() - 1; // before the final newline
    std::size_t start = text.rfind('\n', end - 1);
    return text.substr(start == std::string::npos ? 0 : start + 1, end - start - 1);
}

TEST(BoundedParsing, AFiveMegabyteUnknownKeyIsEchoedCutWithItsSize) {
    const std::string key(5 * 1024 * 1024, 'k');
    TempFile file("{\"" + key + "\": 1}");
    Diagnostics diag;
    parse_scene(file.path(), diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string().substr(0, 2000);
    const std::string text = diag.to_string();
    EXPECT_LT(text.size(), 1000u);
    EXPECT_NE(text.find("unknown key \"" + key.substr(0, kMaxEchoBytes) + "...\" (5242880 bytes)"),
              std::string::npos)
        << text;
    EXPECT_EQ(text.find("did you mean"), std::string::npos) << text;
}

TEST(BoundedParsing, TenThousandDuplicateKeysDeepAreCountedPastTheLimit) {
    // 100 levels of 50-character keys: a 5,100-byte pointer at every duplicate.
    const std::string level(50, 'x');
    std::string json = "{\"materials\": {\"m\": ";
    for (int i = 0; i < 100; ++i)
        json += "{\"" + level + "\": ";
    json += "{";
    for (int i = 0; i < 10000; ++i)
        json += std::string(i ? "," : "") + "\"k\": " + std::to_string(i);
    json += "}";
    for (int i = 0; i < 100; ++i)
        json += "}";
    json += "}}";
    TempFile file(json);
    Diagnostics diag;
    parse_scene(file.path(), diag);
    // 9,999 duplicates and the unknown key under "m".
    EXPECT_EQ(diag.size(), 10000u);
    EXPECT_EQ(diag.items().size(), kMaxErrorsPerFile);
    const std::string text = diag.to_string();
    EXPECT_LT(text.size(), kBound);
    EXPECT_EQ(last_line(text), "... and 9900 more errors in " + file.path());
    EXPECT_NE(diag.items()[0].message.find("duplicate key \"k\""), std::string::npos);
}

// Nesting costs the parser memory per level and lengthens every pointer below it:
// past kMaxJsonDepth the file is refused at the bracket, before it is parsed.
TEST(BoundedParsing, NestingDeeperThanTheLimitIsRefusedAtItsBracket) {
    const auto nested = [](std::size_t depth) {
        return "{\"extra\": " + std::string(depth - 1, '[') + std::string(depth - 1, ']') + "}";
    };
    {
        TempFile file(nested(kMaxJsonDepth));
        Diagnostics diag;
        parse_scene(file.path(), diag);
        EXPECT_FALSE(diag.contains("nested deeper")) << diag.to_string();
    }
    TempFile file("\n" + nested(kMaxJsonDepth + 1));
    Diagnostics diag;
    parse_scene(file.path(), diag);
    ASSERT_EQ(diag.size(), 1u) << diag.to_string().substr(0, 2000);
    EXPECT_EQ(diag.items()[0].line, 2);
    EXPECT_EQ(diag.items()[0].column, int(std::string("{\"extra\": ").size() + kMaxJsonDepth));
    EXPECT_EQ(diag.items()[0].message, "invalid JSON: nested deeper than 256 arrays and objects");

    // Brackets in strings and comments are not nesting.
    const std::string brackets(3 * kMaxJsonDepth, '[');
    TempFile quiet("{\"name\": \"" + brackets + "\", // " + brackets + "\n /* " + brackets +
                   " */ \"ambient\": 0.1}");
    Diagnostics quiet_diag;
    parse_scene(quiet.path(), quiet_diag);
    EXPECT_FALSE(quiet_diag.contains("nested deeper")) << quiet_diag.to_string();
}

// Past the cap a duplicate is only counted: ten thousand or ten million cost no memory.
TEST(BoundedParsing, DuplicatesPastTheCapAreCountedNotKept) {
    std::string json = "{\"materials\": {\"m\": {\"diffuse\": [1, 1, 1]";
    for (int i = 0; i < 200000; ++i)
        json += ", \"diffuse\": [1, 1, 1]";
    json += "}}}";
    TempFile file(json);
    Diagnostics diag;
    parse_scene(file.path(), diag);
    EXPECT_EQ(diag.size(), 200000u);
    EXPECT_EQ(diag.items().size(), kMaxErrorsPerFile);
    EXPECT_EQ(last_line(diag.to_string()), "... and " + std::to_string(200000 - kMaxErrorsPerFile) +
                                               " more errors in " + file.path());
}

TEST(BoundedParsing, AHundredThousandUnknownKeysAreCountedPastTheLimit) {
    std::string json = "{";
    for (int i = 0; i < 100000; ++i)
        json += std::string(i ? "," : "") + "\"unknown" + std::to_string(i) + "\": 0";
    json += "}";
    TempFile file(json);
    Diagnostics diag;
    parse_scene(file.path(), diag);
    EXPECT_EQ(diag.size(), 100000u);
    const std::string text = diag.to_string();
    EXPECT_LT(text.size(), kBound);
    EXPECT_EQ(last_line(text), "... and 99900 more errors in " + file.path());
    EXPECT_TRUE(diag.contains(": /unknown99: unknown key \"unknown99\"")) << text;
}

TEST(BoundedParsing, ARepeatedKeyKeepsItsFirstPlaceAndItsLastValue) {
    TempFile file(R"({"materials": {"b": {"diffuse": [1, 0, 0]}, "a": {},
                                    "b": {"diffuse": [0, 1, 0]}}})");
    Diagnostics diag;
    Scene scene = parse_scene(file.path(), diag);
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_EQ(diag.items()[0].path, "/materials/b");
    EXPECT_NE(diag.items()[0].message.find("duplicate key \"b\""), std::string::npos);
    ASSERT_EQ(scene.materials.size(), 2u);
    EXPECT_EQ(scene.materials[0].name, "b");
    EXPECT_EQ(scene.materials[1].name, "a");
    EXPECT_EQ(scene.materials[0].diffuse.constant, glm::vec3(0.0f, 1.0f, 0.0f));
}

TEST(BoundedParsing, EightyThousandMaterialsKeepTheFileOrder) {
    std::string json = "{\"materials\": {";
    for (int i = 0; i < 80000; ++i)
        json += std::string(i ? "," : "") + "\"m" + std::to_string(79999 - i) + "\": {}";
    json += "}, \"objects\": [{\"mesh\": \"a.obj\", \"material\": \"m5\"}]}";
    TempFile file(json);
    Diagnostics diag;
    Scene scene = parse_scene(file.path(), diag);
    EXPECT_TRUE(diag.empty()) << diag.to_string();
    ASSERT_EQ(scene.materials.size(), 80000u);
    EXPECT_EQ(scene.materials.front().name, "m79999");
    EXPECT_EQ(scene.materials.back().name, "m0");
    ASSERT_EQ(scene.objects.size(), 1u);
    EXPECT_EQ(scene.objects[0].material, 79999 - 5);
}

TEST(BoundedParsing, SuggestionsStillFindOrdinaryTypos) {
    TempFile file(R"({"materails": {"stone": {}},
                      "objects": [{"mesh": "a.obj", "material": "stoen"}]})");
    Diagnostics diag;
    parse_scene(file.path(), diag);
    EXPECT_TRUE(diag.contains("/materails: unknown key \"materails\"; did you mean \"materials\"?"))
        << diag.to_string();
    EXPECT_EQ(closest_match("stoen", {"wood", "stone", "stones"}), "stone");
    EXPECT_EQ(closest_match("diffuse_color", {"diffuse", "normal"}), "");
    EXPECT_EQ(closest_match("xyz", {}), "");
    // Past kMaxSuggestedBytes no suggestion is sought, even for a near miss.
    const std::string name(kMaxSuggestedBytes, 'n');
    EXPECT_EQ(closest_match(name + "o", {name}), "");
    EXPECT_EQ(closest_match(name.substr(1) + "o", {name}), name);
}

TEST(BoundedParsing, EveryFieldOfADiagnosticIsCut) {
    Diagnostics diag;
    diag.error("scene.json", "/" + std::string(10000, 'p'), std::string(100000, 'm'));
    const Diagnostic& d = diag.items()[0];
    EXPECT_EQ(d.path, "/" + std::string(kMaxPointerBytes - 1, 'p') + "... (10001 bytes)");
    EXPECT_EQ(d.message, std::string(kMaxMessageBytes, 'm') + "... (100000 bytes)");
    EXPECT_EQ(excerpt("short"), "short");
    // Never half of a UTF-8 sequence: "é" is 2 bytes.
    EXPECT_EQ(excerpt("aé", 2), "a... (3 bytes)");
}

TEST(BoundedParsing, WarningsAreCountedPastTheLimitToo) {
    Diagnostics diag;
    for (std::size_t i = 0; i < kMaxErrorsPerFile + 3; ++i)
        diag.warning({"model.obj", int(i + 1), 0}, "odd statement");
    EXPECT_EQ(diag.warnings().size(), kMaxErrorsPerFile);
    EXPECT_EQ(last_line(diag.warnings_to_string()),
              "warning: ... and 3 more warnings in model.obj");
    EXPECT_TRUE(diag.empty());
}

} // namespace
