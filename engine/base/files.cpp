#include "base/files.h"

#include "base/diagnostics.h"

#include <dirent.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/syscall.h>
#ifdef __linux__
#include <linux/openat2.h>
#endif
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <vector>

namespace lanterne {

namespace {

// Read once at load time, before any thread exists: umask() can only be read
// by setting it, which would race with a thread creating a file.
const mode_t process_umask = [] {
    mode_t mask = ::umask(0);
    ::umask(mask);
    return mask;
}();

// mkstemp: a random name created with O_EXCL, so a file or symlink planted at
// any name (frame.png.tmp) is never opened, let alone followed. It creates the
// file 0600; the mode is widened to what a plain write under the umask gives.
int open_temporary(const std::string& path, std::string* temporary) {
    std::vector<char> name(path.begin(), path.end());
    // Ends in .tmp, so that a stray one is recognised as a temporary.
    const char suffix[] = ".XXXXXX.tmp";
    name.insert(name.end(), suffix, suffix + sizeof suffix); // with the terminating NUL
    int fd = ::mkostemps(name.data(), 4, O_CLOEXEC);
    if (fd < 0)
        return -1;
    *temporary = name.data();
    if (::fchmod(fd, 0666 & ~process_umask) != 0) {
        int code = errno;
        ::close(fd);
        ::unlink(temporary->c_str());
        errno = code;
        return -1;
    }
    return fd;
}

std::atomic<int> output_stall_ms{kMaxOutputStallMs};

// What write_file_atomic does with a target of this mode (an lstat's for a Made name,
// which is always replaced; a stat's for a Named one).
enum class Target { Replace, InPlace, Refuse };

// The mode target_kind gives a named path that is a descriptor's link to a regular
// file: /dev/stdout (-> /proc/self/fd/1) with stdout redirected to a file, or
// /dev/fd/1. Replacing it would replace the link itself (in /dev, as root).
constexpr mode_t kDescriptorLink = 0;

bool is_descriptor_link(const std::string& path) {
    struct stat st;
    if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode))
        return false;
    char text[PATH_MAX];
    const ssize_t length = ::readlink(path.c_str(), text, sizeof text - 1);
    if (length > 0 && std::string(text, std::size_t(length)).rfind("/proc/", 0) == 0)
        return true;
    char folder[PATH_MAX];
    const std::string parent = std::filesystem::path(path).parent_path().string();
    return ::realpath(parent.empty() ? "." : parent.c_str(), folder) &&
           std::string(folder).rfind("/proc/", 0) == 0;
}

Target target_kind(const std::string& path, OutputName name, mode_t* mode) {
    struct stat st;
    if (name == OutputName::Made || ::stat(path.c_str(), &st) != 0)
        return Target::Replace;
    *mode = st.st_mode;
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))
        return Target::InPlace;
    if (S_ISBLK(st.st_mode) || S_ISSOCK(st.st_mode))
        return Target::Refuse;
    if (S_ISREG(st.st_mode) && is_descriptor_link(path)) {
        *mode = kDescriptorLink;
        return Target::Refuse;
    }
    return Target::Replace;
}

std::string refusal(mode_t mode) {
    if (mode == kDescriptorLink)
        return "is a descriptor's link to a regular file (stdout redirected to a file?): "
               "refused, since replacing it would replace the link; name the file itself";
    return S_ISBLK(mode) ? "is a block device: refused, writing would overwrite what it holds"
                         : "is a socket: refused, only files, character devices and FIFOs "
                           "are written";
}

// False, with `error` (when not null) "cannot write PATH: why": every write failure's
// message.
bool cannot_write(const std::string& path, const std::string& why, std::string* error) {
    if (error)
        *error = "cannot write " + path + ": " + why;
    return false;
}

bool cannot_write(const std::string& path, int code, std::string* error) {
    return cannot_write(path, std::strerror(code ? code : EIO), error);
}

// Writes `size` bytes to a new temporary beside `path` (mkstemp: never a planted file),
// fsyncs it and renames it over `path`: the target holds its old content or all of
// the new. With `kept_fd` the descriptor stays open for more writes; without, it is
// closed before the rename, so that a deferred error of the close (NFS, a full disk)
// leaves the target untouched. On failure `*code` is the errno and the temporary is
// removed.
bool replace_file(const std::string& path, const void* data, std::size_t size, int* kept_fd,
                  int* code) {
    std::string temporary;
    const int fd = open_temporary(path, &temporary);
    if (fd < 0) {
        *code = errno;
        return false;
    }
    bool written = write_all(fd, data, size, code);
    // Without fsync a crash after the rename can leave an empty file under the
    // target's name.
    if (written && ::fsync(fd) != 0)
        written = false, *code = errno;
    if (!kept_fd && ::close(fd) != 0 && written)
        written = false, *code = errno;
    if (written && std::rename(temporary.c_str(), path.c_str()) != 0)
        written = false, *code = errno;
    if (!written) {
        if (kept_fd)
            ::close(fd);
        ::unlink(temporary.c_str());
        return false;
    }
    if (kept_fd)
        *kept_fd = fd;
    return true;
}

// SIGPIPE held off while a FIFO is written: a reader that goes away makes the write
// fail with EPIPE instead of killing the process. A SIGPIPE this thread raised is
// taken back before the mask is restored.
class SigpipeHeld {
  public:
    SigpipeHeld() {
        sigemptyset(&pipe_);
        sigaddset(&pipe_, SIGPIPE);
        sigset_t pending;
        sigpending(&pending);
        was_pending_ = sigismember(&pending, SIGPIPE) == 1;
        pthread_sigmask(SIG_BLOCK, &pipe_, &saved_);
    }
    ~SigpipeHeld() {
        const timespec none{0, 0};
        if (!was_pending_)
            while (sigtimedwait(&pipe_, nullptr, &none) == SIGPIPE) {
            }
        pthread_sigmask(SIG_SETMASK, &saved_, nullptr);
    }

  private:
    sigset_t pipe_, saved_;
    bool was_pending_ = false;
};

// Opens a named device or FIFO for writing without blocking, once it is known to be
// one: O_PATH opens nothing (no device's open runs, no FIFO waits), its fstat says what
// the file is now, and only a character device or FIFO is reopened for writing,
// through /proc as the same file (whatever was swapped in at the name since).
int open_in_place(const std::string& path, std::string* why) {
    const int flags = O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC;
    const int handle = ::open(path.c_str(), O_PATH | O_CLOEXEC);
    struct stat st;
    if (handle < 0 || ::fstat(handle, &st) != 0) {
        *why = std::strerror(errno);
        if (handle >= 0)
            ::close(handle);
        return -1;
    }
    int fd = -1;
    if (!S_ISCHR(st.st_mode) && !S_ISFIFO(st.st_mode))
        *why = S_ISBLK(st.st_mode) || S_ISSOCK(st.st_mode) ? refusal(st.st_mode)
                                                           : "was replaced while it was opened";
    else {
        fd = ::open(("/proc/self/fd/" + std::to_string(handle)).c_str(), flags);
        if (fd < 0 && errno == ENOENT) // no /proc: the name, and then the same file checked
            fd = ::open(path.c_str(), flags);
        struct stat now;
        if (fd >= 0 &&
            (::fstat(fd, &now) != 0 || now.st_dev != st.st_dev || now.st_ino != st.st_ino)) {
            ::close(fd);
            fd = -1;
            *why = "was replaced while it was opened";
        } else if (fd < 0)
            *why = errno == ENXIO && S_ISFIFO(st.st_mode)
                       ? "is a FIFO with no reader: start what reads it first"
                       : std::strerror(errno);
    }
    ::close(handle);
    return fd;
}

// Writes all of `data` to the non-blocking `fd`, waiting at most the stall limit for
// each byte of progress.
bool write_waiting(int fd, const char* bytes, std::size_t size, std::string* why) {
    SigpipeHeld held;
    while (size > 0) {
        const ssize_t n = ::write(fd, bytes, size);
        if (n > 0) {
            bytes += n;
            size -= static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            pollfd p{fd, POLLOUT, 0};
            const int ready = ::poll(&p, 1, output_stall_ms.load());
            if (ready < 0 && errno == EINTR)
                continue;
            if (ready == 0) {
                const int ms = output_stall_ms.load();
                *why = "its reader took nothing for " +
                       (ms % 1000 ? std::to_string(ms) + " ms" : std::to_string(ms / 1000) + " s") +
                       ": given up rather than wait forever";
                return false;
            }
            if (ready > 0)
                continue; // writable, or an error the next write reports
        }
        *why = std::strerror(n < 0 ? errno : EIO);
        return false;
    }
    return true;
}

bool write_in_place(const std::string& path, const void* data, std::size_t size, std::string* why) {
    const int fd = open_in_place(path, why);
    if (fd < 0)
        return false;
    bool written = write_waiting(fd, static_cast<const char*>(data), size, why);
    if (::close(fd) != 0 && written) {
        *why = std::strerror(errno);
        written = false;
    }
    return written;
}

} // namespace

bool write_all(int fd, const void* data, std::size_t size, int* error_code) {
    const char* bytes = static_cast<const char*>(data);
    while (size > 0) {
        ssize_t n = ::write(fd, bytes, size);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            // write() returning 0 for a non-empty buffer: no progress is possible.
            if (error_code)
                *error_code = n < 0 ? errno : EIO;
            return false;
        }
        bytes += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

bool write_file_atomic(const std::string& path, const void* data, std::size_t size,
                       std::string* error, OutputName name) {
    if (path.empty())
        return cannot_write(path, ENOENT, error);
    mode_t mode = 0;
    switch (target_kind(path, name, &mode)) {
    case Target::Refuse:
        return cannot_write(path, refusal(mode), error);
    case Target::InPlace: {
        std::string why;
        if (!write_in_place(path, data, size, &why))
            return cannot_write(path, why, error);
        break;
    }
    case Target::Replace:
        if (int code = 0; !replace_file(path, data, size, nullptr, &code))
            return cannot_write(path, code, error);
        break;
    }
    if (error)
        error->clear();
    return true;
}

bool write_file_atomic(const std::string& path, const std::string& text, std::string* error,
                       OutputName name) {
    return write_file_atomic(path, text.data(), text.size(), error, name);
}

int set_output_stall_ms(int milliseconds) {
    return output_stall_ms.exchange(milliseconds);
}

bool check_writable(const std::string& path, std::string* error, OutputName name) {
    auto fail_why = [&](const std::string& why) { return cannot_write(path, why, error); };
    auto fail = [&](int code) { return cannot_write(path, code, error); };
    if (path.empty())
        return fail(ENOENT);
    // A Made name is replaced whatever it is, a symlink to a folder too; a folder
    // itself cannot be.
    struct stat st;
    const bool exists =
        (name == OutputName::Made ? ::lstat(path.c_str(), &st) : ::stat(path.c_str(), &st)) == 0;
    if (exists && S_ISDIR(st.st_mode))
        return fail(EISDIR);
    mode_t mode = 0;
    const Target target = target_kind(path, name, &mode);
    if (target == Target::Refuse)
        return fail_why(refusal(mode));
    if (target == Target::InPlace) {
        std::string why;
        const int fd = open_in_place(path, &why);
        if (fd < 0)
            return fail_why(why);
        ::close(fd);
    } else {
        // What write_file_atomic needs: a new file in the target's folder.
        std::string temporary;
        int fd = open_temporary(path, &temporary);
        if (fd < 0)
            return fail(errno);
        ::close(fd);
        ::unlink(temporary.c_str());
    }
    if (error)
        error->clear();
    return true;
}

std::string first_unused_name(const std::string& stem, const std::string& extension) {
    std::string name = stem + extension;
    std::error_code ec; // a folder that cannot be listed: the name is tried as is
    for (int n = 2; std::filesystem::exists(name, ec); ++n)
        name = stem + "-" + std::to_string(n) + extension;
    return name;
}

namespace {

std::string open_failure(int code) {
    if (code == ENOENT || code == ENOTDIR)
        return "no such file";
    if (code == EACCES)
        return "permission denied";
    return std::strerror(code);
}

const char* special_kind(mode_t mode) {
    if (S_ISDIR(mode))
        return "it is a directory";
    if (S_ISFIFO(mode))
        return "is a FIFO (named pipe), not a regular file";
    if (S_ISCHR(mode) || S_ISBLK(mode))
        return "is a device, not a regular file";
    if (S_ISSOCK(mode))
        return "is a socket, not a regular file";
    return "is not a regular file";
}

std::string mebibytes(std::size_t size) {
    if (size < kMiB)
        return std::to_string(size) + " bytes";
    return std::to_string((size + kMiB - 1) / kMiB) + " MiB";
}

struct FdCloser {
    int fd;
    ~FdCloser() {
        if (fd >= 0)
            ::close(fd);
    }
};

std::string missing_file_hint(const std::string& path, const Confinement& confinement);

// The descriptor of `path` opened for reading when it is a regular file, else -1
// with `why` set. O_NONBLOCK: opening a FIFO otherwise waits for a writer forever.
int open_regular(const std::string& path, struct stat* st, std::string* why) {
    int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        const int code = errno;
        *why = open_failure(code) + (code == ENOENT ? missing_file_hint(path, {}) : "");
        return -1;
    }
    if (::fstat(fd, st) != 0) {
        *why = std::strerror(errno);
        ::close(fd);
        return -1;
    }
    if (!S_ISREG(st->st_mode)) {
        *why = special_kind(st->st_mode);
        ::close(fd);
        return -1;
    }
    return fd;
}

// Whether the absolute, canonical `path` is `root` or lies below it. A string prefix
// is not enough: /srv/scenes-old is not inside /srv/scenes.
bool within(const std::string& path, const std::string& root) {
    if (path.compare(0, root.size(), root) != 0)
        return false;
    return path.size() == root.size() || root.back() == '/' || path[root.size()] == '/';
}

// The walk of resolve_every_link: `out` the resolved prefix (holding no symlink),
// `pending` the components still to walk.
class LinkWalk {
  public:
    explicit LinkWalk(const std::string& root) : root_(root) {}

    enum class Step { Next, Outside, Failed };

    bool start(const std::string& path) {
        if (path.empty() || path[0] != '/') {
            std::vector<char> cwd(PATH_MAX + 1);
            if (!::getcwd(cwd.data(), cwd.size())) {
                out_ = "";
                return false;
            }
            out_ = cwd.data(); // getcwd's answer holds no symlink
        }
        push_front_components(path);
        return true;
    }

    bool done() const { return pending_.empty(); }
    const std::string& out() const { return out_; }
    void mark_folder() {
        if (out_ != "/")
            out_ += '/';
    }

    // Walks the next component.
    Step next() {
        const std::string name = pending_.front();
        pending_.pop_front();
        if (literal_) {
            append(name);
            return Step::Next;
        }
        if (name == ".")
            return Step::Next;
        if (name == "..") {
            pop(); // `out` holds no symlink, so its parent is lexical
            return Step::Next;
        }
        const std::string candidate = (out_ == "/" ? "/" : out_ + "/") + name;
        struct stat st;
        if (::lstat(candidate.c_str(), &st) != 0) {
            if (errno != ENOENT && errno != ENOTDIR)
                return Step::Failed;
            literal_ = true;
            append(name);
            return Step::Next;
        }
        if (!S_ISLNK(st.st_mode)) {
            append(name);
            if (!toward_root())
                return Step::Outside; // the verdict, whatever follows
            literal_ = !S_ISDIR(st.st_mode);
            return Step::Next;
        }
        return follow(candidate) ? Step::Next : Step::Failed;
    }

  private:
    void push_front_components(const std::string& text) {
        std::vector<std::string> parts;
        std::size_t start = 0;
        while (start <= text.size()) {
            const std::size_t slash = std::min(text.find('/', start), text.size());
            if (slash > start)
                parts.push_back(text.substr(start, slash - start));
            start = slash + 1;
        }
        pending_.insert(pending_.begin(), parts.begin(), parts.end());
    }
    void append(const std::string& name) {
        if (out_.back() != '/')
            out_ += '/';
        out_ += name;
    }
    void pop() {
        const std::size_t slash = out_.find_last_of('/');
        out_.resize(slash == 0 ? 1 : slash);
    }
    bool toward_root() const {
        return within(out_, root_) || out_ == "/" ||
               (root_.compare(0, out_.size(), out_) == 0 && root_[out_.size()] == '/');
    }
    bool follow(const std::string& link_path) {
        // Linux's own limit on the links of one path.
        std::vector<char> target(PATH_MAX + 1);
        const ssize_t n = ::readlink(link_path.c_str(), target.data(), target.size());
        if (++links_ > 40 || n < 0 || std::size_t(n) >= target.size())
            return false;
        const std::string link(target.data(), std::size_t(n));
        if (!link.empty() && link[0] == '/')
            out_ = "/";
        push_front_components(link);
        return true;
    }

    const std::string& root_;
    std::deque<std::string> pending_;
    std::string out_ = "/";
    int links_ = 0;
    bool literal_ = false; // past a missing component or a file
};

// `path` made absolute with every symlink followed, as the kernel would follow them,
// including a dangling one (std::filesystem::weakly_canonical stops at a missing
// target and judges the rest by its spelling, so a link to a missing file outside
// would pass as inside and then fail as "no such file": an oracle for what exists
// outside). After a missing component or a file, the rest is kept as written, ".."
// included, so that the open fails as the kernel fails it. The walk stops as soon as
// it descends anywhere that is neither inside `root` nor on the way to it: what lies
// outside is never examined, so its shape cannot change the verdict. False, with
// `resolved` holding the prefix resolved so far, when a component cannot be examined
// (a folder that cannot be searched, more than 40 links).
bool resolve_every_link(const std::string& path, const std::string& root, std::string* resolved) {
    LinkWalk walk(root);
    if (!walk.start(path)) {
        *resolved = "";
        return false;
    }
    while (!walk.done()) {
        const LinkWalk::Step step = walk.next();
        if (step == LinkWalk::Step::Failed) {
            *resolved = walk.out();
            return false;
        }
        if (step == LinkWalk::Step::Outside)
            break;
    }
    // "file.obj/" names a folder: kept, so that the open refuses a file.
    if (!path.empty() && path.back() == '/')
        walk.mark_folder();
    *resolved = walk.out();
    return true;
}

// The magic link of descriptor `fd`: read, it says where the file is; opened, it is
// the same file again.
std::string proc_fd_link(int fd) {
    return "/proc/self/fd/" + std::to_string(fd);
}

// Where the descriptor `fd` is, by /proc: "" when /proc cannot say.
std::string opened_path(int fd) {
    std::vector<char> target(PATH_MAX + 1);
    const ssize_t n = ::readlink(proc_fd_link(fd).c_str(), target.data(), target.size());
    if (n < 0 || std::size_t(n) >= target.size())
        return "";
    return std::string(target.data(), std::size_t(n));
}

// The names of the folder of the missing file `path`, at most kMaxListedNames of them,
// sorted (so that a tie is broken the same way on every file system). Confined, the
// folder is opened without following a last symlink and listed only when the opened
// folder lies inside: no name outside is ever read.
std::vector<std::string> folder_names(const std::string& path, const Confinement& confinement) {
    std::string folder = std::filesystem::path(path).parent_path().string();
    folder = folder.empty() ? "." : folder;
    const int nofollow = confinement.active() ? O_NOFOLLOW : 0;
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | nofollow);
    if (fd < 0)
        return {};
    if (confinement.active()) {
        const std::string where = opened_path(fd);
        if (where.empty() || !confinement.admits_resolved(where)) {
            ::close(fd);
            return {};
        }
    }
    DIR* dir = ::fdopendir(fd);
    if (!dir) {
        ::close(fd);
        return {};
    }
    std::vector<std::string> names;
    while (names.size() < kMaxListedNames) {
        const dirent* entry = ::readdir(dir);
        if (!entry)
            break;
        const std::string name = entry->d_name;
        if (name != "." && name != "..")
            names.push_back(name);
    }
    ::closedir(dir);
    std::sort(names.begin(), names.end());
    return names;
}

// "; did you mean "stone_normal.png"?" when the folder of the missing `path` holds a
// name close to its own (closest_match, as keys and values get), else "".
std::string missing_file_hint(const std::string& path, const Confinement& confinement) {
    const std::string name = std::filesystem::path(path).filename().string();
    if (name.empty() || name.size() > kMaxSuggestedBytes)
        return "";
    const std::string best = closest_match(name, folder_names(path, confinement));
    return best.empty() || best == name ? "" : "; did you mean " + quoted(best) + "?";
}

std::function<void()> confined_open_hook;
std::atomic<bool> use_openat2{true};

// `resolved` (absolute, inside the folder, no symlink at the time it was resolved)
// opened with O_PATH, its last component not followed. Where the kernel has openat2,
// beneath the folder (RESOLVE_BENEATH): a folder swapped for a symlink that leads out
// fails with EXDEV (`escaped`) before anything outside is looked up. Elsewhere, a plain
// open, whose failure the caller checks again.
int open_beneath(const Confinement& confinement, const std::string& resolved, bool* escaped) {
    const int flags = O_PATH | O_NOFOLLOW | O_CLOEXEC;
#ifdef SYS_openat2
    const std::string& root = confinement.root();
    if (use_openat2.load() && within(resolved, root)) {
        const int folder = ::open(root.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
        if (folder < 0)
            return -1;
        std::size_t skip = root.size();
        while (skip < resolved.size() && resolved[skip] == '/')
            ++skip;
        const std::string relative = skip < resolved.size() ? resolved.substr(skip) : ".";
        open_how how{};
        how.flags = flags;
        how.resolve = RESOLVE_BENEATH | RESOLVE_NO_MAGICLINKS;
        const int fd = int(::syscall(SYS_openat2, folder, relative.c_str(), &how, sizeof how));
        const int code = errno;
        ::close(folder);
        if (fd >= 0 || code != ENOSYS) {
            *escaped = fd < 0 && code == EXDEV;
            errno = code;
            return fd;
        }
    }
#else
    (void)confinement;
#endif
    return ::open(resolved.c_str(), flags);
}

// The confined open. The path is resolved and checked, then opened with O_PATH (which
// opens nothing: no device's open runs, no FIFO waits), then that descriptor is checked
// to be inside and a regular file, and only then reopened for reading through /proc
// (the same file, whatever was swapped since). A file outside is never opened.
int open_confined(const std::string& path, const Confinement& confinement, struct stat* st,
                  std::string* why) {
    if (!confinement.active())
        return open_regular(path, st, why);
    std::string resolved;
    if (!confinement.admits(path, why, &resolved))
        return -1;
    if (confined_open_hook)
        confined_open_hook();
    bool escaped = false;
    FdCloser handle{open_beneath(confinement, resolved, &escaped)};
    if (handle.fd < 0) {
        const int code = errno;
        // A folder swapped for a symlink outside since the resolution: the open failed
        // out there, and "no such file" would tell what exists there. Checked again
        // against the folder (openat2 never left it, and says so itself).
        *why = escaped || !confinement.admits(path, nullptr)
                   ? confinement.outside()
                   : open_failure(code) +
                         (code == ENOENT ? missing_file_hint(resolved, confinement) : "");
        return -1;
    }
    const std::string where = opened_path(handle.fd);
    if (::fstat(handle.fd, st) != 0) {
        *why = std::strerror(errno);
        return -1;
    }
    // A symlink here was planted after the resolution: it is not followed.
    if (S_ISLNK(st->st_mode) || (!where.empty() && !confinement.admits_resolved(where))) {
        *why = confinement.outside();
        return -1;
    }
    if (!S_ISREG(st->st_mode)) {
        *why = special_kind(st->st_mode);
        return -1;
    }
    // Without /proc the handle cannot be reopened as itself, and opening the path
    // again could open whatever was swapped in since: a confined load refuses.
    if (where.empty()) {
        *why = "cannot be checked: /proc/self/fd, which --confine needs, is not available";
        return -1;
    }
    const int fd =
        ::open(proc_fd_link(handle.fd).c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        *why = open_failure(errno);
    return fd;
}

} // namespace

void set_confined_open_hook(std::function<void()> hook) {
    confined_open_hook = std::move(hook);
}

bool set_confined_openat2(bool use) {
    return use_openat2.exchange(use);
}

bool Confinement::create(const std::string& folder, Confinement* out, std::string* error) {
    std::error_code ec;
    const std::filesystem::path root = std::filesystem::canonical(folder, ec);
    if (ec) {
        if (error)
            *error = ec.value() == ENOENT || ec.value() == ENOTDIR ? "no such folder"
                                                                   : std::strerror(ec.value());
        return false;
    }
    if (!std::filesystem::is_directory(root, ec)) {
        if (error)
            *error = "not a folder";
        return false;
    }
    out->folder_ = folder;
    out->root_ = root.string();
    return true;
}

std::string Confinement::outside() const {
    return "is outside the folder \"" + folder_ + "\" that loading is confined to";
}

bool Confinement::admits(const std::string& path, std::string* why,
                         std::string* resolved_path) const {
    if (!active()) {
        if (resolved_path)
            *resolved_path = path;
        return true;
    }
    std::string resolved;
    if (path.size() > PATH_MAX) {
        if (why)
            *why = "its name is longer than the system allows";
        return false;
    }
    const bool complete = resolve_every_link(path, root_, &resolved);
    if (complete && within(resolved, root_)) {
        if (resolved_path)
            *resolved_path = resolved;
        return true;
    }
    if (why) {
        // A component that cannot be examined inside the folder is the folder's own
        // matter; outside it, any reason would tell what exists there.
        if (!complete && within(resolved, root_))
            *why = "cannot be resolved inside the folder \"" + folder_ +
                   "\" that loading is confined to (a folder that cannot be searched, or a "
                   "loop of symlinks)";
        else
            *why = outside();
    }
    return false;
}

bool Confinement::admits_resolved(const std::string& absolute) const {
    return !active() || within(absolute, root_);
}

bool readable_regular_file(const std::string& path, std::string* error,
                           const Confinement& confinement) {
    struct stat st;
    std::string why;
    FdCloser closer{open_confined(path, confinement, &st, &why)};
    if (error)
        *error = why;
    return closer.fd >= 0;
}

bool read_regular_file(const std::string& path, std::size_t max_bytes, std::string* bytes,
                       std::string* error, const Confinement& confinement) {
    auto fail = [&](const std::string& why) {
        if (error)
            *error = why;
        return false;
    };
    struct stat st;
    std::string why;
    FdCloser closer{open_confined(path, confinement, &st, &why)};
    const int fd = closer.fd;
    if (fd < 0)
        return fail(why);
    const auto size = static_cast<unsigned long long>(st.st_size);
    if (size > max_bytes)
        return fail("is " + mebibytes(static_cast<std::size_t>(size)) + ", more than the " +
                    mebibytes(max_bytes) + " limit");

    std::string content(static_cast<std::size_t>(size), '\0');
    std::size_t filled = 0;
    // Read to end of file rather than to st_size: a file growing while read must
    // still stop at the limit, and one shrinking must not leave zeros.
    for (;;) {
        if (filled == content.size()) {
            if (content.size() > max_bytes)
                return fail("grew past the " + mebibytes(max_bytes) + " limit while read");
            content.resize(std::min(max_bytes + 1, content.size() + 64 * 1024));
        }
        ssize_t n = ::read(fd, &content[filled], content.size() - filled);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            return fail(std::string("read error: ") + std::strerror(errno));
        if (n == 0)
            break;
        filled += static_cast<std::size_t>(n);
    }
    content.resize(filled);
    if (bytes)
        *bytes = std::move(content);
    if (error)
        error->clear();
    return true;
}

namespace {

bool pwrite_all(int fd, const std::string& bytes, std::uint64_t offset, int* code) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        ssize_t n = ::pwrite(fd, bytes.data() + done, bytes.size() - done,
                             static_cast<off_t>(offset + done));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            *code = n < 0 ? errno : EIO;
            return false;
        }
        done += static_cast<std::size_t>(n);
    }
    return true;
}

double steady_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

} // namespace

GrowingFile::~GrowingFile() {
    close(nullptr);
}

bool GrowingFile::fail(int code, std::string* error) {
    return cannot_write(path_, code, error);
}

bool GrowingFile::open(const std::string& path, const std::string& head, const std::string& tail,
                       std::string* error) {
    close(nullptr);
    path_ = path;
    tail_ = tail;
    written_ = 0;
    int code = 0;
    if (path.empty())
        return fail(ENOENT, error);
    // What write_file_atomic does with a path the user named: a character device or
    // FIFO is streamed in place without waiting for a reader, a block device or socket
    // refused, anything else replaced by a rename (at a symlink's target).
    mode_t mode = 0;
    const Target target = target_kind(path, OutputName::Named, &mode);
    if (target == Target::Refuse)
        return cannot_write(path, refusal(mode), error);
    if (target == Target::InPlace) {
        std::string why;
        if ((fd_ = open_in_place(path, &why)) < 0 ||
            !write_waiting(fd_, head.data(), head.size(), &why)) {
            if (fd_ >= 0)
                ::close(fd_);
            fd_ = -1;
            return cannot_write(path, why, error);
        }
        stream_ = true;
        written_ = head.size();
        return true;
    }
    const std::string text = head + tail;
    int fd = -1;
    if (!replace_file(path, text.data(), text.size(), &fd, &code))
        return fail(code, error);
    fd_ = fd;
    stream_ = false;
    tail_offset_ = head.size();
    written_ = text.size();
    last_sync_ = steady_seconds();
    return true;
}

bool GrowingFile::append(const std::string& entry, std::string* error) {
    if (fd_ < 0)
        return fail(EBADF, error);
    int code = 0;
    if (stream_) {
        written_ += entry.size();
        std::string why;
        return write_waiting(fd_, entry.data(), entry.size(), &why) ||
               cannot_write(path_, why, error);
    }
    // One write of the entry and the tail over the old tail: a process killed before
    // it leaves the file as it was, after it the file with the entry.
    const std::string bytes = entry + tail_;
    written_ += bytes.size();
    if (!pwrite_all(fd_, bytes, tail_offset_, &code))
        return fail(code, error);
    tail_offset_ += entry.size();
    const double now = steady_seconds();
    if (now - last_sync_ >= sync_seconds) {
        last_sync_ = now;
        if (::fdatasync(fd_) != 0)
            return fail(errno, error);
    }
    return true;
}

bool GrowingFile::close(std::string* error) {
    if (fd_ < 0)
        return true;
    if (stream_) {
        written_ += tail_.size();
        std::string why;
        const bool ok = write_waiting(fd_, tail_.data(), tail_.size(), &why);
        ::close(fd_);
        fd_ = -1;
        return ok || cannot_write(path_, why, error);
    }
    bool ok = ::fdatasync(fd_) == 0;
    int code = ok ? 0 : errno;
    if (::close(fd_) != 0 && ok)
        ok = false, code = errno;
    fd_ = -1;
    return ok || fail(code, error);
}

} // namespace lanterne
