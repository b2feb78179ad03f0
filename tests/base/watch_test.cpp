// The live reload's watcher, in both modes: inotify events and snapshot compares
// each find every change on their own (see the report of issue 10 for the faults
// planted), and no test waits on a clock: times are set explicitly.
#include "base/watch.h"

#include "base/files.h"

#include "support/temp_file.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

namespace lanterne {
namespace {

namespace fs = std::filesystem;
using Strings = std::vector<std::string>;

void set_mtime(const std::string& path, fs::file_time_type when) {
    fs::last_write_time(path, when);
}

class WatchTest : public ::testing::TestWithParam<FileWatcher::Mode> {
  protected:
    test::TempDir dir;
    std::string scene = dir.write("scene.json", "{}");
    std::string mesh = dir.write("models/box.obj", "v 0 0 0\n");
    std::string texture = dir.write("textures/stone.png", "png bytes");
    const fs::file_time_type now = fs::file_time_type::clock::now();
};

TEST_P(WatchTest, UntouchedFilesAreNotReported) {
    FileWatcher watcher(GetParam());
    watcher.watch({scene, mesh, texture});
    EXPECT_EQ(watcher.changes(), Strings{});
}

TEST_P(WatchTest, AnAssetDatedInTheFutureMasksNoLaterEdit) {
    set_mtime(texture, now + std::chrono::hours(24));
    set_mtime(mesh, now - std::chrono::hours(1));
    FileWatcher watcher(GetParam());
    watcher.watch({scene, mesh, texture});
    // Edited now: older than the texture, newer than its own snapshot.
    dir.write("models/box.obj", "v 1 0 0\n");
    set_mtime(mesh, now);
    EXPECT_EQ(watcher.changes(1000), Strings{mesh});
}

TEST_P(WatchTest, AFileMovedBackWithAnOlderMtimeIsSeen) {
    const std::string older = dir.write("textures/stone_old.png", "old bytes");
    set_mtime(older, now - std::chrono::hours(48));
    set_mtime(texture, now - std::chrono::hours(1));
    FileWatcher watcher(GetParam());
    watcher.watch({scene, mesh, texture});
    fs::rename(older, texture);
    EXPECT_EQ(watcher.changes(1000), Strings{texture});
}

TEST_P(WatchTest, DeletionAndRenameAreSeen) {
    FileWatcher watcher(GetParam());
    watcher.watch({scene, mesh, texture});
    fs::remove(mesh);
    fs::rename(texture, dir.path("textures/renamed.png"));
    EXPECT_EQ(watcher.changes(1000), (Strings{mesh, texture}));
}

TEST_P(WatchTest, AFileCreatedAfterARenameIsSeen) {
    fs::rename(texture, dir.path("textures/away.png"));
    FileWatcher watcher(GetParam());
    watcher.watch({scene, mesh, texture}); // the scene names a texture that is missing
    EXPECT_EQ(watcher.changes(), Strings{});
    // An editor's write-by-rename: a temporary renamed over the name.
    const std::string temporary = dir.write("textures/.stone.png.swp", "new bytes");
    fs::rename(temporary, texture);
    EXPECT_EQ(watcher.changes(1000), Strings{texture});
}

TEST_P(WatchTest, AnEditWrittenWhileLoadingIsSeenAfterTheLoad) {
    FileWatcher watcher(GetParam());
    watcher.watch({scene, mesh});
    watcher.rearm(); // the reload starts: snapshots before reading
    // The user saves the mesh again while the loader is still reading.
    dir.write("models/box.obj", "v 2 0 0\n");
    set_mtime(mesh, now + std::chrono::seconds(1));
    // The load is done, and it named a texture the last one did not.
    EXPECT_EQ(watcher.watch({scene, mesh, texture}), Strings{texture});
    EXPECT_EQ(watcher.changes(1000), Strings{mesh});
}

TEST_P(WatchTest, RearmForgetsWhatTheReloadRead) {
    FileWatcher watcher(GetParam());
    watcher.watch({scene, mesh});
    dir.write("scene.json", "{\"objects\": []}");
    ASSERT_EQ(watcher.changes(1000), Strings{scene});
    EXPECT_EQ(watcher.changes(), Strings{scene}) << "a change stays until the reload";
    watcher.rearm();
    EXPECT_EQ(watcher.changes(), Strings{});
}

TEST_P(WatchTest, ACopyThatRestoresSizeAndMtimeIsSeen) {
    set_mtime(texture, now - std::chrono::hours(1));
    const fs::file_time_type kept = fs::last_write_time(texture);
    FileWatcher watcher(GetParam());
    watcher.watch({texture});
    dir.write("textures/stone.png", "PNG BYTES"); // same size, in place: same inode
    set_mtime(texture, kept);                     // as cp -p or rsync -t leave it
    EXPECT_EQ(watcher.changes(1000), Strings{texture});
}

TEST_P(WatchTest, FilesNoLongerNamedAreForgotten) {
    FileWatcher watcher(GetParam());
    watcher.watch({scene, mesh});
    fs::remove(mesh);
    EXPECT_EQ(watcher.watch({scene}), Strings{});
    EXPECT_EQ(watcher.changes(), Strings{});
}

// play --confine (issue 20): a watched file replaced by a symlink outside the folder,
// then restored. The player hands the watcher every file of the scene, one that
// resolves outside too; the watcher examines nothing outside (an edit there is no
// change) and sees the file come back. Before: the player dropped the file from the
// watch while it resolved outside, so its return was never seen and the scene never
// reloaded (without --confine it did).
TEST_P(WatchTest, AConfinedFileThatBrieflyResolvedOutsideIsSeenWhenItComesBack) {
    test::TempDir elsewhere;
    const std::string outside = elsewhere.write("box.obj", "v 9 9 9\n");
    Confinement confinement;
    std::string error;
    ASSERT_TRUE(Confinement::create(dir.root().string(), &confinement, &error)) << error;
    FileWatcher watcher(GetParam());
    watcher.confine(confinement);
    watcher.watch({scene, mesh});
    fs::rename(mesh, mesh + ".saved");
    fs::create_symlink(outside, mesh);
    EXPECT_EQ(watcher.changes(1000), Strings{mesh});
    // The reload that fails on the file outside: the player watches the same files.
    watcher.rearm();
    watcher.watch({scene, mesh});
    elsewhere.write("box.obj", "v 8 8 8\n");
    set_mtime(outside, now + std::chrono::hours(1));
    EXPECT_EQ(watcher.changes(), Strings{}) << "nothing outside decides a reload";
    fs::rename(mesh + ".saved", mesh);
    EXPECT_EQ(watcher.changes(1000), Strings{mesh});
}

INSTANTIATE_TEST_SUITE_P(Modes, WatchTest,
                         ::testing::Values(FileWatcher::Mode::Notify, FileWatcher::Mode::Poll),
                         [](const auto& info) {
                             return info.param == FileWatcher::Mode::Notify ? "Notify" : "Poll";
                         });

TEST(Watch, OnlyFilesChangedSinceTheirReadBeganNeedASecondRead) {
    test::TempDir dir;
    const auto before = std::chrono::system_clock::now();
    const std::string file = dir.write("a.obj", "v 0 0 0\n");
    // A read that began a second from now, after every change below: no second read.
    const auto later = std::chrono::system_clock::now() + std::chrono::seconds(1);
    const auto dated = [&](std::chrono::system_clock::duration offset) {
        fs::last_write_time(file, fs::file_time_type::clock::now() + offset);
        return identify(file);
    };
    EXPECT_FALSE(may_have_changed_since(identify(file), later));
    EXPECT_TRUE(may_have_changed_since(identify(file), before)) << "written after the read began";
    // Dated a day ahead (a zip from another time zone): its mtime says nothing of
    // when it changed. Before the fix the player read such a scene twice at start.
    EXPECT_FALSE(may_have_changed_since(dated(std::chrono::hours(24)), later))
        << "dated in the future, unchanged since the read";
    // Given an old date after the read began (cp -p, tar): changed all the same.
    EXPECT_TRUE(may_have_changed_since(dated(-std::chrono::hours(1)), before))
        << "dated back after the read began";
    fs::remove(file);
    EXPECT_TRUE(may_have_changed_since(identify(file), later)) << "missing";
}

TEST(Watch, LinuxGetsInotify) {
#ifdef __linux__
    EXPECT_EQ(FileWatcher(FileWatcher::Mode::Notify).mode(), FileWatcher::Mode::Notify);
#endif
    EXPECT_EQ(FileWatcher(FileWatcher::Mode::Poll).mode(), FileWatcher::Mode::Poll);
}

// A player that moves its scene's files from folder to folder keeps one watch per
// folder in use, not one per folder ever used.
TEST(Watch, FoldersNoLongerUsedAreUnwatched) {
    FileWatcher watcher(FileWatcher::Mode::Notify);
    if (watcher.mode() != FileWatcher::Mode::Notify)
        GTEST_SKIP() << "no inotify here";
    test::TempDir dir;
    std::vector<std::string> files;
    for (const char* folder : {"d1", "d2", "d3"})
        files.push_back(dir.write(std::string(folder) + "/f.txt", "x"));
    for (const std::string& f : files) {
        watcher.watch({f});
        EXPECT_EQ(watcher.watched_folders(), 1u) << f;
    }
    watcher.watch(files);
    EXPECT_EQ(watcher.watched_folders(), 3u);
    watcher.watch({files[0]});
    EXPECT_EQ(watcher.watched_folders(), 1u);
}

} // namespace
} // namespace lanterne
