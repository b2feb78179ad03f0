// Capture scripts: which frames to render, at what size, from which camera.
//   {"size": [640, 480], "frames": [{"time": 0, "name": "start", "camera": {...}}]}
// Same error style as scenes: every error, with the file and JSON pointer.
#include "io/io.h"
#include "io/json_reader.h"
#include "io/key_table.h"
#include "scene/scene.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace lanterne {

using json_reader::Check;
using json_reader::child;
using json_reader::Json;
using json_reader::quote;
using json_reader::Reader;

namespace {

bool safe_name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
}

bool safe_name(const std::string& name) {
    if (name.empty() || name.size() > 200 || name.find_first_not_of('.') == std::string::npos)
        return false;
    for (char c : name)
        if (!safe_name_char(c))
            return false;
    return true;
}

void size(Reader& r, const Json& value, const std::string& pointer, CaptureScript& script) {
    const key_table::Range& range = *key_table::capture_table()["size"].range;
    const std::string largest = format_number(range.hi);
    const std::string requirement =
        "must be an array of 2 positive integers [width, height], each at most " + largest;
    if (!Reader::is_number_array(value, 2)) {
        r.wrong(pointer, requirement, value);
        return;
    }
    int dims[2] = {script.width, script.height};
    bool ok = true;
    for (std::size_t i = 0; i < 2; ++i) {
        double v = value[i].get<double>();
        if (!(v >= range.lo && v <= range.hi && v == std::floor(v))) {
            r.wrong(child(pointer, i), "must be a positive integer at most " + largest, value[i]);
            ok = false;
        } else {
            dims[i] = static_cast<int>(v);
        }
    }
    if (ok) {
        script.width = dims[0];
        script.height = dims[1];
    }
}

void camera(Reader& r, const Json& value, const std::string& pointer, Camera& camera) {
    if (key_table::object(r, value, pointer, key_table::frame_camera_table()))
        json_reader::camera_view(r, value, pointer, camera);
}

} // namespace

CaptureScript parse_capture_script(const std::string& path, const Camera& scene_camera,
                                   Diagnostics& diag, const LoadOptions& options) {
    CaptureScript script;
    try {
        Json document;
        if (!json_reader::read_json_file(path, "capture script", document, diag,
                                         options.confinement))
            return script;
        Reader r(path, diag);
        if (!document.is_object()) {
            r.error("", "the capture script must be a JSON object, got " +
                            json_reader::describe(document));
            return script;
        }
        key_table::object(r, document, "", key_table::capture_table());
        if (const Json* v = Reader::find(document, "$schema")) {
            std::string ignored;
            r.string(*v, "/$schema", ignored, "must be the path or URL of a JSON Schema");
        }
        if (const Json* v = Reader::find(document, "size"))
            size(r, *v, "/size", script);
        const Json* frames = r.required(document, "", "frames");
        if (!frames)
            return script;
        if (!frames->is_array() || frames->empty()) {
            r.wrong("/frames", "must be a non-empty array of frames", *frames);
            return script;
        }
        if (frames->size() > kMaxCaptureFrames) {
            r.error("/frames", std::to_string(frames->size()) + " frames, more than the limit of " +
                                   std::to_string(kMaxCaptureFrames));
            return script;
        }
        std::map<std::string, std::string> names; // name -> pointer of its first use
        for (std::size_t i = 0; i < frames->size(); ++i) {
            const Json& f = (*frames)[i];
            std::string pointer = child("/frames", i);
            CaptureFrame frame;
            char default_name[32];
            std::snprintf(default_name, sizeof default_name, "frame_%04zu", i);
            frame.name = default_name;
            std::string name_pointer = pointer;
            if (key_table::object(r, f, pointer, key_table::frame_table())) {
                key_table::read(r, f, pointer, key_table::frame_table(), "time", frame.time);
                if (const Json* v = Reader::find(f, "name")) {
                    name_pointer = child(pointer, "name");
                    if (v->is_string() && safe_name(v->get<std::string>()))
                        frame.name = v->get<std::string>();
                    else
                        r.wrong(name_pointer,
                                "must be a file name of letters, digits, '-', '_' and '.'", *v);
                }
                if (const Json* v = Reader::find(f, "camera")) {
                    frame.has_camera = true;
                    frame.camera = scene_camera;
                    frame.camera.motion = Motion{};
                    camera(r, *v, child(pointer, "camera"), frame.camera);
                }
            }
            auto [it, inserted] = names.emplace(frame.name, name_pointer);
            if (!inserted)
                r.error(name_pointer, "duplicate frame name " + quote(frame.name) + " (also at " +
                                          it->second + ")");
            script.frames.push_back(std::move(frame));
        }
    } catch (const std::exception& ex) { // never expected; never let one escape
        diag.error(path, "",
                   std::string("internal error while reading the capture script: ") + ex.what());
    }
    return script;
}

} // namespace lanterne
