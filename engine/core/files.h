// Writing output files so that a reader never sees half of one: every file the
// engine and the programs write (images, float maps, reports, charts) goes
// through here.
#pragma once

#include <cstddef>
#include <string>

namespace lanterne {

// Writes `size` bytes to a new temporary file in `path`'s folder (mkstemp: a
// random name, never a planted file or symlink), fsyncs it, then renames it
// over `path`: the target holds either its old content or all of the new.
// On any failure the temporary is removed, `path` is untouched and `error` (when
// not null) says "cannot write PATH: why" with the OS's reason; on success
// `error` is cleared. A target that exists and is a device or a FIFO
// (--report /dev/null) is written in place, and stays what it is.
bool write_file_atomic(const std::string& path, const void* data, std::size_t size,
                       std::string* error);
bool write_file_atomic(const std::string& path, const std::string& text, std::string* error);

// Whether write_file_atomic(path) can succeed as far as can be told without
// writing it: a folder is refused, and a temporary is created and removed in
// the target's folder. For the outputs written at the end of a long run.
bool check_writable(const std::string& path, std::string* error);

// Writes all `size` bytes to `fd`, again after a partial write or EINTR. On
// failure `error_code` (when not null) holds the errno (ENOSPC on a full disk).
bool write_all(int fd, const void* data, std::size_t size, int* error_code);

// `stem` + `extension` when no file has that name, else the first free of
// `stem`-2, -3, ... (screenshots taken within one clock tick keep each their own).
std::string first_unused_name(const std::string& stem, const std::string& extension);

// Reading input files with bounded work. A scene names its files; a FIFO there would
// block the open forever, /dev/zero would fill memory, and a 2 GiB file would be
// read whole before anything rejected it. So: opened without blocking, regular files
// only, size checked against the limit before a byte is read.
constexpr std::size_t kMiB = std::size_t(1) << 20;
constexpr std::size_t kMaxJsonBytes = 64 * kMiB;    // scenes, capture scripts
constexpr std::size_t kMaxProgramBytes = 64 * kMiB; // custom ARB programs
constexpr std::size_t kMaxMeshBytes = 256 * kMiB;   // OBJ and MTL
constexpr std::size_t kMaxImageBytes = 256 * kMiB;  // encoded texture files

// Reads all of `path` into `bytes` when it is a regular file of at most `max_bytes`.
// Otherwise returns false and `error` says why, for "cannot read PATH: why"
// ("no such file", "is a FIFO, not a regular file", "is 300 MiB, more than the
// 256 MiB limit", ...); never blocks on a FIFO or device.
bool read_regular_file(const std::string& path, std::size_t max_bytes, std::string* bytes,
                       std::string* error);
// Whether `path` opens (without blocking) as a regular file; `error` as above.
bool readable_regular_file(const std::string& path, std::string* error);

} // namespace lanterne
