#include "core/files.h"

#include <fcntl.h>
#include <unistd.h>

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

} // namespace lanterne
