// Noticing that a scene's files changed on disk, for the player's live reload.
// Platform code, but no window: it lives in the engine so that the context-free
// tests can drive it with explicit calls and no sleeps.
//
// Each file has a snapshot of its identity, taken before the loader reads it, and
// is compared with it on its own: one file dated in the future masks nothing, a
// file moved back with an older mtime differs by inode and ctime, a deleted file
// differs by existing. On Linux, inotify watches the files' folders as well, so an
// edit that keeps size and times, a file created after a rename and an editor's
// write-by-rename are seen without waiting for a poll; elsewhere, or when inotify
// is unavailable, comparing the snapshots is all there is (polling).
#pragma once

#include "base/files.h"

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace lanterne {

// What stat says about a file; two equal identities mean "as good as unchanged".
// ctime is there because it cannot be set back: a copy that restores size and
// mtime (cp -p, tar, rsync -t) still moves it.
struct FileIdentity {
    bool exists = false;
    // Confined, a name that resolves outside the folder: nothing else is known of it.
    bool outside = false;
    std::int64_t mtime_ns = 0;
    std::int64_t ctime_ns = 0;
    std::uint64_t size = 0;
    std::uint64_t inode = 0;
    std::uint64_t device = 0;

    bool operator==(const FileIdentity& other) const;
    bool operator!=(const FileIdentity& other) const { return !(*this == other); }
};
FileIdentity identify(const std::string& path);

// Whether a file snapshotted only after it was read may hold a version the read
// did not see: it is missing, or its ctime (its last change, data or metadata, as
// the kernel's clock stamped it: an mtime dated ahead or set back does not count)
// is not older than `read_started` (less a margin for the coarse clock the kernel
// stamps files with). A file unchanged since before the read needs no second read.
bool may_have_changed_since(const FileIdentity& identity,
                            std::chrono::system_clock::time_point read_started);

class FileWatcher {
  public:
    enum class Mode { Notify, Poll };
    // Notify when the platform offers it, else Poll; Poll on request (the tests
    // cover both).
    explicit FileWatcher(Mode wanted = Mode::Notify);
    ~FileWatcher();
    FileWatcher(const FileWatcher&) = delete;
    FileWatcher& operator=(const FileWatcher&) = delete;

    Mode mode() const { return mode_; }
    // Loading confined to a folder (play --confine): a watched file that resolves
    // outside it is watched by that fact alone. Nothing outside is examined (its
    // target's edits are no change, no folder outside gets an inotify watch), and the
    // file counts as changed when it resolves inside again (restored after a swap).
    void confine(const Confinement& confinement) { confinement_ = confinement; }
    // How many folders inotify watches now (0 when polling).
    std::size_t watched_folders() const { return folders_.size(); }

    // Watches exactly `files` from now on. A file already watched keeps its
    // snapshot (taken before the load that just read it, so an edit written while
    // it was loading still counts); a new one is snapshotted now. Returns the new
    // ones: they were read before their snapshot, so a careful caller loads once
    // more (that load has them all snapshotted first).
    std::vector<std::string> watch(const std::vector<std::string>& files);
    // A fresh snapshot of every watched file, and the changes seen so far
    // forgotten: call just before loading the files again.
    void rearm();
    // The watched files that changed since their snapshot, sorted: those whose
    // identity differs, and in Notify mode those named by an event. When none is
    // known yet, waits up to `timeout_ms` for an event (Notify mode; Poll mode
    // only compares). Stays true for a file until rearm().
    std::vector<std::string> changes(int timeout_ms = 0);

  private:
    FileIdentity snapshot(const std::string& path) const;
    void watch_folder(const std::string& folder);
    void read_events(int timeout_ms);

    Mode mode_ = Mode::Poll;
    Confinement confinement_;
    int notify_fd_ = -1;
    // By the path as given; the key of `by_location` is its absolute, normal form.
    std::map<std::string, FileIdentity> snapshots_;
    std::map<std::string, std::string> by_location_;
    std::map<int, std::string> folders_; // inotify watch -> absolute folder
    std::set<std::string> notified_;     // paths as given, named by events since rearm()
};

} // namespace lanterne
