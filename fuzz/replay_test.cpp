// Replays every seed of fuzz/corpus/<target>/ and every crasher of
// fuzz/crashers/<target>/ through the entry points the fuzz targets call, so that CI
// catches a regression without fuzzing (under `scripts/test --sanitize`, with stb and
// tinyobjloader instrumented too). A crash or a sanitizer report fails the test and
// names the file on stderr.
#include "entry_points.h"

#include "io/key_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using lanterne::fuzz::Target;

const fs::path kFuzzDir = LANTERNE_FUZZ_DIR;

std::vector<fs::path> files_in(const fs::path& dir) {
    std::vector<fs::path> files;
    if (fs::is_directory(dir))
        for (const fs::directory_entry& entry : fs::directory_iterator(dir))
            if (entry.is_regular_file())
                files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

std::string bytes_of(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void replay(const Target& target, const std::vector<fs::path>& files) {
    for (const fs::path& file : files) {
        // On stderr before the run: a crash ends the process before gtest can say where.
        std::fprintf(stderr, "replaying %s\n", file.string().c_str());
        const std::string bytes = bytes_of(file);
        EXPECT_EQ(target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0)
            << file;
    }
}

class FuzzReplay : public testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, Corpus) {
    const std::vector<fs::path> seeds = files_in(kFuzzDir / "corpus" / GetParam().name);
    ASSERT_FALSE(seeds.empty()) << "no seeds in " << (kFuzzDir / "corpus" / GetParam().name);
    replay(GetParam(), seeds);
}

TEST_P(FuzzReplay, Crashers) {
    replay(GetParam(), files_in(kFuzzDir / "crashers" / GetParam().name));
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, testing::ValuesIn(lanterne::fuzz::targets()),
                         [](const testing::TestParamInfo<Target>& info) {
                             return std::string(info.param.name);
                         });

// Every folder under fuzz/corpus and fuzz/crashers is a target's, so that no crasher
// is committed where the replay does not look.
TEST(FuzzReplayFolders, EachNamesATarget) {
    std::set<std::string> names;
    for (const Target& target : lanterne::fuzz::targets())
        names.insert(target.name);
    for (const char* kind : {"corpus", "crashers"})
        for (const fs::directory_entry& entry : fs::directory_iterator(kFuzzDir / kind))
            EXPECT_TRUE(names.count(entry.path().filename().string())) << entry.path();
}

// The dictionaries spell every key of the key tables, so a new key is fuzzed too.
void expect_dictionary_has_keys(const std::string& dictionary,
                                const std::vector<const lanterne::key_table::Table*>& tables) {
    const std::string text = bytes_of(kFuzzDir / "dict" / dictionary);
    ASSERT_FALSE(text.empty()) << dictionary;
    for (const lanterne::key_table::Table* table : tables)
        for (const lanterne::key_table::Key& key : table->keys)
            EXPECT_NE(text.find("\"\\\"" + key.name + "\\\"\""), std::string::npos)
                << dictionary << " lacks the key \"" << key.name << "\" of " << table->name;
}

TEST(FuzzDictionaries, SceneSpellsEveryKey) {
    using namespace lanterne::key_table;
    expect_dictionary_has_keys(
        "scene.dict", {&scene_table(), &color_table(), &camera_table(), &camera_animation_table(),
                       &orbit_table(), &position_path_table(), &color_path_table(), &pulse_table(),
                       &material_table(), &material_encoding_table(), &program_table(),
                       &object_table(), &light_table(), &light_animation_table()});
}

TEST(FuzzDictionaries, CaptureScriptSpellsEveryKey) {
    using namespace lanterne::key_table;
    expect_dictionary_has_keys("capture_script.dict",
                               {&capture_table(), &frame_table(), &frame_camera_table()});
}

} // namespace
