// Writing output files so that a reader never sees half of one: every file the
// engine and the programs write (images, float maps, reports, charts) goes
// through here.
#pragma once

#include "base/limits.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace lanterne {

// Who chose an output's name, which decides what happens to whatever is already there.
enum class OutputName {
    // A name the engine makes in an output folder (frame_0000.png, NAME_error.png,
    // screenshots): whatever has that name, a file, a symlink, a FIFO or a device
    // someone planted in a shared folder, is replaced by the rename. It is never
    // opened, so never written through and never waited on.
    Made,
    // A path the user named (--report, --out FILE, --json): a character device or a
    // FIFO there (--report /dev/stdout, /dev/null) is written in place, without
    // blocking: a FIFO with no reader is an error that says so, and a reader that
    // takes nothing for kMaxOutputStallMs fails the write. A block device or a socket
    // is refused before anything is opened for writing. Anything else is replaced by
    // the rename, a symlink too (never written through), as for Made.
    Named,
};

// Writes `size` bytes to a new temporary file in `path`'s folder (mkstemp: a
// random name, never a planted file or symlink), fsyncs it, then renames it
// over `path`: the target holds either its old content or all of the new.
// On any failure the temporary is removed, `path` is untouched and `error` (when
// not null) says "cannot write PATH: why" with the OS's reason; on success
// `error` is cleared. Devices and FIFOs: see OutputName.
bool write_file_atomic(const std::string& path, const void* data, std::size_t size,
                       std::string* error, OutputName name = OutputName::Made);
bool write_file_atomic(const std::string& path, const std::string& text, std::string* error,
                       OutputName name = OutputName::Made);

// Whether write_file_atomic(path, name) can succeed as far as can be told without
// writing it: a folder is refused, and a temporary is created and removed in
// the target's folder; a named device or FIFO is opened without blocking (a FIFO with
// no reader, a block device, a socket are refused). For the outputs written at the
// end of a long run.
bool check_writable(const std::string& path, std::string* error,
                    OutputName name = OutputName::Made);

// For tests: how long an in-place write may wait for its reader to take anything
// (kMaxOutputStallMs unless set); returns the previous value.
int set_output_stall_ms(int milliseconds);

// Writes all `size` bytes to `fd`, again after a partial write or EINTR. On
// failure `error_code` (when not null) holds the errno (ENOSPC on a full disk).
bool write_all(int fd, const void* data, std::size_t size, int* error_code);

// `stem` + `extension` when no file has that name, else the first free of
// `stem`-2, -3, ... (screenshots taken within one clock tick keep each their own).
std::string first_unused_name(const std::string& stem, const std::string& extension);

// The one folder a load may read from, for scenes written by someone else (a render
// service, a shared folder): every input file must resolve, after symlinks, inside
// it. A default-constructed one confines nothing: the scene's author is trusted.
class Confinement {
  public:
    Confinement() = default;
    // `folder` (any path to it, a symlink too) must be an existing directory; false,
    // with `error` saying why, otherwise.
    static bool create(const std::string& folder, Confinement* out, std::string* error);
    bool active() const { return !root_.empty(); }
    const std::string& folder() const { return folder_; } // as given
    // Whether `path` resolves inside the folder (any path, when inactive), every
    // symlink followed, dangling ones too. When not, `why` completes "cannot read
    // PATH: why" and is the same whether or not the file outside exists and wherever
    // a symlink leads: neither is the scene's business. `resolved` (optional) gets the
    // absolute path with its links followed. Opens nothing.
    bool admits(const std::string& path, std::string* why, std::string* resolved = nullptr) const;
    // Whether an absolute path with no symlinks in it is inside the folder.
    bool admits_resolved(const std::string& absolute) const;
    // "is outside the folder "DIR" that loading is confined to"
    std::string outside() const;
    const std::string& root() const { return root_; } // canonical, absolute

  private:
    std::string folder_, root_; // root_: canonical, absolute
};

// How many names of a folder are read to suggest one for a missing file ("no such
// file; did you mean "stone_normal.png"?"): past it the rest of the folder is not
// listed, so a folder of a million files costs no more than this.
inline constexpr std::size_t kMaxListedNames = 10000;

// Reads all of `path` into `bytes` when it is a regular file of at most `max_bytes`
// (inside `confinement`'s folder when it has one: checked before the file is opened).
// Otherwise returns false and `error` says why, for "cannot read PATH: why"
// ("no such file", with the closest name of its folder where one is close:
// "no such file; did you mean "stone.png"?", "is a FIFO, not a regular file", "is 300 MiB, more
// than the 256 MiB limit", "is outside ...", ...); never blocks on a FIFO or device.
bool read_regular_file(const std::string& path, std::size_t max_bytes, std::string* bytes,
                       std::string* error, const Confinement& confinement = {});
// Whether `path` opens (without blocking) as a regular file; `error` as above.
bool readable_regular_file(const std::string& path, std::string* error,
                           const Confinement& confinement = {});

// A file that grows by entries written before a fixed closing text, so that it is a
// whole document after every entry (the capture report: a JSON object whose last key
// is an array of frames). A regular file is created through a temporary renamed over
// the target, as write_file_atomic does, and its descriptor kept; each entry is then
// one write of the entry and the closing text at the closing text's place, so the cost
// of an entry is its own size, never the file's. A character device or a FIFO named as
// the target (--report /dev/stdout) is written in place as a stream, opened without
// blocking (a FIFO with no reader is an error, not a wait), and gets the closing text
// when the file is closed (or destroyed). A block device is refused. A process killed
// between entries leaves a whole document; one killed inside the write of an entry
// longer than a page (microseconds an entry) can leave it cut, since the kernel
// stops a write for a fatal signal between pages.
class GrowingFile {
  public:
    GrowingFile() = default;
    GrowingFile(const GrowingFile&) = delete;
    GrowingFile& operator=(const GrowingFile&) = delete;
    ~GrowingFile();
    // Creates `path` holding `head` + `tail`; "cannot write PATH: why" otherwise.
    bool open(const std::string& path, const std::string& head, const std::string& tail,
              std::string* error);
    // `entry` before the tail. A regular file is flushed to the disk (fdatasync) at
    // most every `sync_seconds`, and on close: a killed process loses nothing written,
    // a power loss at most that much.
    bool append(const std::string& entry, std::string* error);
    bool close(std::string* error);
    bool is_open() const { return fd_ >= 0; }
    bool is_stream() const { return stream_; }
    // Bytes handed to write() since open, the head and tails included: what the
    // scaling tests count.
    std::uint64_t bytes_written() const { return written_; }
    double sync_seconds = 1.0;

  private:
    bool fail(int code, std::string* error);
    int fd_ = -1;
    bool stream_ = false;
    std::string path_, tail_;
    std::uint64_t tail_offset_ = 0, written_ = 0;
    double last_sync_ = 0.0;
};
// For tests: `hook` runs in every confined open between the check of the path and its
// open, where a rename race would swap a folder for a symlink (none: nullptr). And
// whether the open resolves beneath the folder with openat2 where the kernel has it
// (else, and where it does not, a failed open is checked again against the folder);
// returns the previous setting.
void set_confined_open_hook(std::function<void()> hook);
bool set_confined_openat2(bool use);

} // namespace lanterne
