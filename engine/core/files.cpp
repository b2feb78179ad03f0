#include "core/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace lanterne {

namespace {

// Unique per process and call, so that parallel writers of one target (tests
// run in parallel, threads) never share a temporary. Created with O_EXCL and
// mode 0666, so the umask applies as it would to the target written directly.
int open_temporary(const std::string& path, std::string* temporary) {
    static std::atomic<unsigned> counter{0};
    for (int attempt = 0; attempt < 100; ++attempt) {
        *temporary = path + "." + std::to_string(::getpid()) + "-" +
                     std::to_string(counter.fetch_add(1)) + ".tmp";
        int fd = ::open(temporary->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0 || errno != EEXIST)
            return fd;
    }
    errno = EEXIST;
    return -1;
}

bool write_all(int fd, const char* bytes, std::size_t size) {
    while (size > 0) {
        ssize_t n = ::write(fd, bytes, size);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return false;
        bytes += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

} // namespace

bool write_file_atomic(const std::string& path, const void* data, std::size_t size,
                       std::string* error) {
    auto fail = [&](int code) {
        if (error)
            *error = "cannot write " + path + ": " + (code ? std::strerror(code) : "write failed");
        return false;
    };
    if (path.empty())
        return fail(ENOENT);
    std::string temporary;
    int fd = open_temporary(path, &temporary);
    if (fd < 0)
        return fail(errno);
    bool written = write_all(fd, static_cast<const char*>(data), size);
    int code = written ? 0 : (errno ? errno : EIO);
    // close() reports a deferred write error (NFS, a full disk) that write() did not.
    if (::close(fd) != 0 && written) {
        written = false;
        code = errno;
    }
    if (written && std::rename(temporary.c_str(), path.c_str()) != 0) {
        written = false;
        code = errno;
    }
    if (!written) {
        ::unlink(temporary.c_str());
        return fail(code);
    }
    if (error)
        error->clear();
    return true;
}

bool write_file_atomic(const std::string& path, const std::string& text, std::string* error) {
    return write_file_atomic(path, text.data(), text.size(), error);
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

// The descriptor of `path` opened for reading when it is a regular file, else -1
// with `why` set. O_NONBLOCK: opening a FIFO otherwise waits for a writer forever.
int open_regular(const std::string& path, struct stat* st, std::string* why) {
    int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        *why = open_failure(errno);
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

} // namespace

bool readable_regular_file(const std::string& path, std::string* error) {
    struct stat st;
    std::string why;
    FdCloser closer{open_regular(path, &st, &why)};
    if (error)
        *error = why;
    return closer.fd >= 0;
}

bool read_regular_file(const std::string& path, std::size_t max_bytes, std::string* bytes,
                       std::string* error) {
    auto fail = [&](const std::string& why) {
        if (error)
            *error = why;
        return false;
    };
    struct stat st;
    std::string why;
    FdCloser closer{open_regular(path, &st, &why)};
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

} // namespace lanterne
