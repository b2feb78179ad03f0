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

// Limits on what the files may ask for (README "Limits"), each refused at load with
// the file and JSON path that asked.
//
// Triangles: each costs up to 3 vertices of 48 bytes and 12 bytes of indices in the
// Mesh, as much again in the GPU's buffers, and more in the loader's temporaries.
// 2^24 per mesh (about 2.5 GiB at worst) is more than a 256 MiB OBJ of ordinary
// faces holds, so only a polygon fan ("f 1 2 3 4 ... ") reaches it; its 3 * 2^24
// indices stay far below the 2^31 - 1 of a GLsizei draw count and of the 32-bit
// index buffers. 2^25 per scene (about 5 GiB at worst, in memory and again on the
// GPU) is where a load would otherwise end in an allocation failure, not a message.
constexpr std::size_t kMaxMeshTriangles = std::size_t(1) << 24;
constexpr std::size_t kMaxSceneTriangles = std::size_t(1) << 25;
// Lights: kMaxLightPower (engine/scene) is chosen so that a float sum of a million
// light passes stays finite; more lights would void that argument.
constexpr std::size_t kMaxLights = 1000000;
// Objects: each is at least one draw a frame, and its struct a few hundred bytes; a
// million already takes minutes a frame under llvmpipe.
constexpr std::size_t kMaxObjects = 1000000;
// Decoded image pixels, checked from the header before any pixel is allocated:
// 8192x8192 RGBA is 256 MiB, the most one texture costs by default (LoadOptions
// raises it, `--max-image-pixels`).
constexpr long long kMaxImageSide = 8192;
constexpr long long kMaxImagePixels = kMaxImageSide * kMaxImageSide;
// Frames of a capture (script and --time together): default names frame_0000 to
// frame_9999 sort in order, and the report, rewritten after each frame, grows with
// the square of the count.
constexpr std::size_t kMaxCaptureFrames = 10000;
// Nesting of a JSON file's arrays and objects: a scene nests 6 deep; each level costs
// the parser memory and lengthens every JSON pointer below it.
constexpr std::size_t kMaxJsonDepth = 256;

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

  private:
    std::string folder_, root_; // root_: canonical, absolute
};

// Reads all of `path` into `bytes` when it is a regular file of at most `max_bytes`
// (inside `confinement`'s folder when it has one: checked before the file is opened).
// Otherwise returns false and `error` says why, for "cannot read PATH: why"
// ("no such file", "is a FIFO, not a regular file", "is 300 MiB, more than the
// 256 MiB limit", "is outside ...", ...); never blocks on a FIFO or device.
bool read_regular_file(const std::string& path, std::size_t max_bytes, std::string* bytes,
                       std::string* error, const Confinement& confinement = {});
// Whether `path` opens (without blocking) as a regular file; `error` as above.
bool readable_regular_file(const std::string& path, std::string* error,
                           const Confinement& confinement = {});

} // namespace lanterne
