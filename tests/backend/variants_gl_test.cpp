// Every program the generator can make is compiled by the driver, in every
// tier and feature combination, so a variant no example scene uses cannot
// rot; a few are kept as text snapshots (tests/data/programs/) so that a change
// to the generator shows in review. LANTERNE_UPDATE_SNAPSHOTS=1 rewrites them.
#include "support/gl_support.h"

#include "gl/gl.h"
#include "shaders/programs.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace lanterne::test {
namespace {

const Quality tiers[] = {Quality::Fast, Quality::Tutorial, Quality::Precise};
const Source sources[] = {Source::None, Source::Texture, Source::Constant};

void expect_compiles(GLenum target, const std::string& source, const std::string& name) {
    gl::ProgramError error;
    gl::ArbProgram program = gl::compile_arb_program(target, source, name, &error);
    EXPECT_TRUE(program) << name << ": " << error.to_string() << "\n" << source;
    EXPECT_GT(gl::native_instruction_count(target, program), 0) << name;
}

TEST(Variants, EveryLightProgramCompilesInEveryTier) {
    int compiled = 0;
    const LightType types[] = {LightType::Point, LightType::Spot, LightType::Directional};
    for (Quality q : tiers)
        for (LightType type : types) {
            expect_compiles(GL_VERTEX_PROGRAM_ARB, light_vertex_program(q, type),
                            std::string("light vertex ") + quality_name(q));
            for (Source normal : sources)
                for (Source diffuse : {Source::Texture, Source::Constant})
                    for (Source height : sources)
                        for (Source gloss : sources)
                            for (bool attenuation : {true, false}) {
                                LightFeatures f;
                                f.light = type;
                                f.quality = q;
                                f.normal = normal;
                                f.diffuse = diffuse;
                                f.height = height;
                                f.gloss = gloss;
                                f.attenuation = attenuation;
                                expect_compiles(GL_FRAGMENT_PROGRAM_ARB, light_fragment_program(f),
                                                f.describe());
                                ++compiled;
                            }
        }
    EXPECT_EQ(compiled, 3 * 3 * 3 * 2 * 3 * 3 * 2);
}

TEST(Variants, EveryAmbientAndUtilityProgramCompiles) {
    expect_compiles(GL_VERTEX_PROGRAM_ARB, ambient_vertex_program(), "ambient vertex");
    for (Source diffuse : {Source::Texture, Source::Constant})
        for (Source emissive : sources) {
            AmbientFeatures f;
            f.diffuse = diffuse;
            f.emissive = emissive;
            expect_compiles(GL_FRAGMENT_PROGRAM_ARB, ambient_fragment_program(f), f.describe());
        }
    for (LightType type : {LightType::Point, LightType::Spot, LightType::Directional})
        expect_compiles(GL_FRAGMENT_PROGRAM_ARB, useful_fragment_program(type), "useful fragments");
    expect_compiles(GL_VERTEX_PROGRAM_ARB, marker_vertex_program(), "marker vertex");
    expect_compiles(GL_VERTEX_PROGRAM_ARB, shadow_volume_vertex_program(), "shadow volume vertex");
    expect_compiles(GL_VERTEX_PROGRAM_ARB, shadow_volume_vertex_program(true),
                    "directional shadow volume vertex");
    expect_compiles(GL_FRAGMENT_PROGRAM_ARB, marker_fragment_program(), "marker fragment");
}

struct Snapshot {
    const char* file; // under tests/data/programs/
    std::string text;
};

std::vector<Snapshot> snapshots() {
    LightFeatures stone; // the tutorial's stone: every map
    stone.quality = Quality::Tutorial;
    stone.normal = stone.diffuse = stone.height = stone.gloss = Source::Texture;
    LightFeatures fast_stone = stone;
    fast_stone.quality = Quality::Fast;
    LightFeatures gold; // constants only, as parameters
    gold.quality = Quality::Precise;
    gold.gloss = Source::Constant;
    AmbientFeatures glowing;
    glowing.diffuse = Source::Texture;
    glowing.emissive = Source::Texture;
    return {{"light_vertex_tutorial.arb", light_vertex_program(Quality::Tutorial)},
            {"light_vertex_fast.arb", light_vertex_program(Quality::Fast)},
            {"light_vertex_world.arb",
             light_vertex_program(Quality::Fast, LightType::Point, false, false)},
            {"light_fragment_tutorial_stone.arb", light_fragment_program(stone)},
            {"light_fragment_fast_stone.arb", light_fragment_program(fast_stone)},
            {"light_fragment_precise_gold.arb", light_fragment_program(gold)},
            {"ambient_fragment_emissive.arb", ambient_fragment_program(glowing)}};
}

TEST(Variants, GeneratedTextMatchesItsSnapshot) {
    for (const Snapshot& s : snapshots()) {
        const std::string path = data_path(std::string("programs/") + s.file);
        if (std::getenv("LANTERNE_UPDATE_SNAPSHOTS")) {
            std::ofstream(path, std::ios::binary) << s.text;
            continue;
        }
        std::ifstream in(path, std::ios::binary);
        ASSERT_TRUE(in) << path << " is missing (LANTERNE_UPDATE_SNAPSHOTS=1 writes it)";
        std::stringstream committed;
        committed << in.rdbuf();
        EXPECT_EQ(s.text, committed.str())
            << s.file << ": the generator's output changed; if that is intended, rewrite the "
            << "snapshots with LANTERNE_UPDATE_SNAPSHOTS=1 and review the diff";
    }
}

} // namespace
} // namespace lanterne::test
