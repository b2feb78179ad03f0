#include "base/watch.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

#ifdef __linux__
#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>
#endif

namespace lanterne {

namespace fs = std::filesystem;

bool FileIdentity::operator==(const FileIdentity& other) const {
    return exists == other.exists && outside == other.outside && mtime_ns == other.mtime_ns &&
           ctime_ns == other.ctime_ns && size == other.size && inode == other.inode &&
           device == other.device;
}

FileIdentity identify(const std::string& path) {
    FileIdentity id;
    struct stat s {};
    if (::stat(path.c_str(), &s) != 0)
        return id;
    id.exists = true;
    id.mtime_ns = std::int64_t(s.st_mtim.tv_sec) * 1000000000 + s.st_mtim.tv_nsec;
    id.ctime_ns = std::int64_t(s.st_ctim.tv_sec) * 1000000000 + s.st_ctim.tv_nsec;
    id.size = std::uint64_t(s.st_size);
    id.inode = std::uint64_t(s.st_ino);
    id.device = std::uint64_t(s.st_dev);
    return id;
}

bool may_have_changed_since(const FileIdentity& identity,
                            std::chrono::system_clock::time_point read_started) {
    if (!identity.exists)
        return true;
    // Linux stamps files from a clock that lags the real one by up to a tick (a few
    // milliseconds); 50 ms covers it with room.
    const auto margin = std::chrono::milliseconds(50);
    const std::int64_t started_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        (read_started - margin).time_since_epoch())
                                        .count();
    // The ctime, not the mtime: every write, rename or touch sets it to the clock, and
    // nothing sets it back or ahead. An mtime is whatever the file was given: dated in
    // the future (a zip made in another time zone) it would always look newer than the
    // read, and the player loaded every such scene twice; set back (cp -p, tar) after
    // the read began, it would look older.
    return identity.ctime_ns >= started_ns;
}

namespace {

// Events are matched by folder and name, so both sides use one spelling.
std::string location_of(const std::string& path) {
    std::error_code ec;
    fs::path absolute = fs::absolute(path, ec);
    return (ec ? fs::path(path) : absolute).lexically_normal().string();
}

} // namespace

FileWatcher::FileWatcher(Mode wanted) {
#ifdef __linux__
    if (wanted == Mode::Notify) {
        notify_fd_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
        if (notify_fd_ >= 0)
            mode_ = Mode::Notify;
    }
#else
    (void)wanted;
#endif
}

FileWatcher::~FileWatcher() {
#ifdef __linux__
    if (notify_fd_ >= 0)
        ::close(notify_fd_);
#endif
}

FileIdentity FileWatcher::snapshot(const std::string& path) const {
    if (confinement_.admits(path, nullptr))
        return identify(path);
    FileIdentity outside;
    outside.outside = true;
    return outside;
}

void FileWatcher::watch_folder(const std::string& folder) {
#ifdef __linux__
    // A folder outside the confinement is not watched: nothing there decides.
    if (notify_fd_ < 0 || !confinement_.admits(folder, nullptr))
        return;
    // The folder, not the file: a file deleted and written again, or replaced by a
    // rename, is a new inode that a watch on the old one would never report.
    const std::uint32_t mask = IN_CLOSE_WRITE | IN_MODIFY | IN_ATTRIB | IN_CREATE | IN_DELETE |
                               IN_MOVED_FROM | IN_MOVED_TO | IN_DELETE_SELF | IN_MOVE_SELF;
    // Adding a folder twice returns its first watch: no duplicates. A folder that
    // does not exist yet is left to the snapshots.
    int wd = inotify_add_watch(notify_fd_, folder.c_str(), mask);
    if (wd >= 0)
        folders_[wd] = folder;
#else
    (void)folder;
#endif
}

std::vector<std::string> FileWatcher::watch(const std::vector<std::string>& files) {
    std::map<std::string, FileIdentity> kept;
    std::vector<std::string> fresh;
    by_location_.clear();
    for (const std::string& f : files) {
        if (kept.count(f))
            continue;
        auto old = snapshots_.find(f);
        if (old != snapshots_.end()) {
            kept.insert(*old);
        } else {
            kept.emplace(f, snapshot(f));
            fresh.push_back(f);
        }
        const std::string location = location_of(f);
        by_location_[location] = f;
        watch_folder(fs::path(location).parent_path().string());
    }
    snapshots_ = std::move(kept);
#ifdef __linux__
    // Folders that hold none of the files any more: their watches go, so a player
    // switching between folders does not pile them up.
    std::set<std::string> needed;
    for (const auto& [location, file] : by_location_)
        needed.insert(fs::path(location).parent_path().string());
    for (auto it = folders_.begin(); it != folders_.end();) {
        if (needed.count(it->second)) {
            ++it;
            continue;
        }
        if (notify_fd_ >= 0)
            inotify_rm_watch(notify_fd_, it->first);
        it = folders_.erase(it);
    }
#endif
    std::set<std::string> still;
    for (const std::string& n : notified_)
        if (snapshots_.count(n))
            still.insert(n);
    notified_ = std::move(still);
    return fresh;
}

void FileWatcher::rearm() {
    // Events queued until now are about the versions the coming load reads.
    read_events(0);
    notified_.clear();
    for (auto& [path, identity] : snapshots_) {
        identity = snapshot(path);
        // A folder deleted and made again needs a new watch.
        watch_folder(fs::path(location_of(path)).parent_path().string());
    }
}

void FileWatcher::read_events(int timeout_ms) {
#ifdef __linux__
    if (notify_fd_ < 0)
        return;
    struct pollfd ready {
        notify_fd_, POLLIN, 0
    };
    if (::poll(&ready, 1, timeout_ms) <= 0)
        return;
    alignas(inotify_event) char buffer[16384];
    for (;;) {
        ssize_t n = ::read(notify_fd_, buffer, sizeof buffer);
        if (n <= 0)
            break;
        for (char* p = buffer; p < buffer + n;) {
            const auto* event = reinterpret_cast<const inotify_event*>(p);
            p += sizeof(inotify_event) + event->len;
            auto folder = folders_.find(event->wd);
            const bool lost_events = event->mask & IN_Q_OVERFLOW;
            const bool folder_gone = event->mask & (IN_DELETE_SELF | IN_MOVE_SELF | IN_IGNORED);
            if (lost_events || (folder_gone && folder != folders_.end())) {
                // Every file there (every file, after an overflow) may have changed.
                for (const auto& [location, path] : by_location_)
                    if (lost_events || fs::path(location).parent_path() == folder->second)
                        notified_.insert(path);
                if (!lost_events && (event->mask & IN_IGNORED))
                    folders_.erase(folder);
                continue;
            }
            if (folder == folders_.end() || event->len == 0)
                continue;
            auto file = by_location_.find((fs::path(folder->second) / event->name).string());
            if (file != by_location_.end())
                notified_.insert(file->second);
        }
    }
#else
    (void)timeout_ms;
#endif
}

std::vector<std::string> FileWatcher::changes(int timeout_ms) {
    auto differing = [&] {
        std::set<std::string> changed = notified_;
        for (const auto& [path, identity] : snapshots_)
            if (snapshot(path) != identity)
                changed.insert(path);
        return changed;
    };
    read_events(0);
    std::set<std::string> changed = differing();
    if (changed.empty() && timeout_ms > 0 && mode_ == Mode::Notify) {
        read_events(timeout_ms);
        changed = differing();
    }
    return {changed.begin(), changed.end()};
}

} // namespace lanterne
