// --confine DIR on every command that loads a scene: a file outside DIR is exit 2,
// named where the scene, MTL or script names it, before any window or context
// opens; what is outside is never quoted. No GL needed. (play shows a scene whose
// assets fail in its window, as it does any broken scene; only a scene file outside
// the folder stops it before the window.)
#include "support/cli.h"

#include <string>

namespace lanterne::cli_test {
namespace {

const std::string kOutside = "that loading is confined to";
const std::string kSecret = "SECRET-CONTENT-never-echoed";

// dir_/shared is the folder; dir_ holds files outside it.
class Confine : public Scratch {
  protected:
    void SetUp() override {
        Scratch::SetUp();
        shared = dir_ / "shared";
        fs::create_directories(shared);
        fs::copy_file(data("assets/scene_quad.obj"), shared / "quad.obj");
        fs::copy_file(data("assets/scene_light.fp"), shared / "light.fp");
        fs::copy_file(data("assets/scene_quad.obj"), dir_ / "secret.obj");
        // A program that does not compile: the GL loader's error quotes its line.
        write("secret.vp", "!!ARBvp1.0\n" + kSecret + " result.position;\nEND\n");
    }
    std::string scene_in_shared(const std::string& objects_and_materials) {
        return write("shared/scene.json",
                     R"({"camera": {}, "lights": [{"position": [0, 0, 1]}], )" +
                         objects_and_materials + "}");
    }
    std::string confine() const { return " --confine " + shared.string(); }
    fs::path shared;
};

TEST_F(Confine, ASceneWhollyInsideChecksAsWithout) {
    const std::string scene = scene_in_shared(R"("objects": [{"mesh": "quad.obj"}])");
    Result r = run("check " + scene + confine());
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_CONTAINS(r.output, ": ok: 1 objects");
}

TEST_F(Confine, AMeshOutsideIsExitTwoAtItsPointerOnEveryCommand) {
    const std::string scene = scene_in_shared(R"("objects": [{"mesh": "../secret.obj"}])");
    const std::string message = scene + ":1:74: /objects/0/mesh: cannot read OBJ \"" +
                                (dir_ / "secret.obj").string() + "\": is outside the folder \"" +
                                shared.string() + "\" " + kOutside;
    const std::string out = (dir_ / "out").string();
    for (const std::string& command :
         {"check " + scene, "capture " + scene + " --quiet --out " + out,
          "reference " + scene + " --size 8x8 --out " + out + ".png",
          "bench " + scene + " --frames 1 --quiet"}) {
        Result r = run(command + confine());
        EXPECT_EQ(r.status, 2) << command << "\n" << r.output;
        EXPECT_CONTAINS(r.output, message);
        // Unconfined, the escape loads: the scene's author is trusted by default.
        if (command.rfind("check", 0) == 0) {
            const Result unconfined = run(command);
            EXPECT_EQ(unconfined.status, 0) << unconfined.output;
        }
    }
    EXPECT_FALSE(fs::exists(dir_ / "out"));
    EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

TEST_F(Confine, TheSceneFileOutsideIsRefusedBeforeAnyWindow) {
    fs::copy_file(data("assets/scene_quad.obj"), dir_ / "quad.obj");
    const std::string scene = write("scene.json", R"({"objects": [{"mesh": "quad.obj"}]})");
    for (const std::string command : {"check", "play"}) {
        Result r = run(command + " " + scene + confine());
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_CONTAINS(r.output, scene + ": ");
        EXPECT_CONTAINS(r.output, "is outside the folder \"" + shared.string() + "\" " + kOutside);
    }
}

TEST_F(Confine, ACaptureScriptOutsideIsRefused) {
    const std::string scene = scene_in_shared(R"("objects": [{"mesh": "quad.obj"}])");
    const std::string script = write("script.json", "{\"frames\": " + kSecret + "}");
    Result r = run("capture " + scene + " --script " + script + " --quiet --out " +
                   (dir_ / "out").string() + confine());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, script + ": cannot read capture script: is outside the folder");
    EXPECT_EQ(r.output.find(kSecret), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Confine, AProgramOutsideIsRefusedAndNeverQuoted) {
    const std::string scene = scene_in_shared(
        R"("materials": {"m": {"program": {"vertex": "../secret.vp", "fragment": "light.fp"}}},
           "objects": [{"mesh": "quad.obj", "material": "m"}])");
    for (const std::string& command :
         {"check " + scene, "capture " + scene + " --quiet --out " + (dir_ / "out").string()}) {
        Result r = run(command + confine());
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_CONTAINS(r.output, scene +
                                      ":1:95: /materials/m/program/vertex: cannot read vertex "
                                      "program \"" +
                                      (dir_ / "secret.vp").string() + "\": is outside the folder");
        EXPECT_EQ(r.output.find(kSecret), std::string::npos) << r.output;
    }
}

TEST_F(Confine, AnMtlMapOutsideIsExitTwoAtItsLine) {
    write("shared/m.obj", "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    const std::string mtl = write("shared/m.mtl", "newmtl a\nmap_Kd ../secret.png\n");
    fs::copy_file(data("assets/scene_diffuse.png"), dir_ / "secret.png");
    const std::string scene = scene_in_shared(R"("objects": [{"mesh": "m.obj"}])");
    Result r = run("check " + scene + confine());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, mtl + ":2: map_Kd \"../secret.png\" is outside the folder");
}

TEST_F(Confine, AFolderThatDoesNotExistIsExitTwo) {
    const std::string scene = scene_in_shared(R"("objects": [{"mesh": "quad.obj"}])");
    const std::string missing = (dir_ / "no-such-folder").string();
    const std::string out = (dir_ / "out").string();
    for (const std::string command : {"check", "capture", "reference", "bench", "play"}) {
        const std::string outputs = command == "reference" ? " --out " + out + ".png"
                                    : command == "capture" ? " --out " + out
                                                           : "";
        Result r = run(command + " " + scene + outputs + " --confine " + missing);
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_CONTAINS(r.output, "lanterne " + command + ": --confine: cannot confine to \"" +
                                      missing + "\": no such folder");
    }
}

TEST_F(Confine, TheFolderGivenThroughASymlinkConfines) {
    fs::create_directory_symlink(shared, dir_ / "link");
    const std::string inside = scene_in_shared(R"("objects": [{"mesh": "quad.obj"}])");
    Result r = run("check " + inside + " --confine " + (dir_ / "link").string());
    EXPECT_EQ(r.status, 0) << r.output;
    const std::string escape = scene_in_shared(R"("objects": [{"mesh": "../secret.obj"}])");
    r = run("check " + escape + " --confine " + (dir_ / "link").string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_CONTAINS(r.output, kOutside);
}

TEST(ConfineHelp, EveryCommandThatLoadsASceneOffersIt) {
    for (const char* command : {"check", "capture", "reference", "bench", "play"}) {
        Result r = run(std::string(command) + " --help");
        EXPECT_EQ(r.status, 0) << r.output;
        EXPECT_CONTAINS(r.output, "--confine DIR");
    }
}

} // namespace
} // namespace lanterne::cli_test
