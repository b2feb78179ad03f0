#include "report/report.h"

#include "base/files.h"
#include "base/json_nesting.h"
#include "base/limits.h"

#include <vector>

namespace lanterne::report {

using nlohmann::json;

const std::vector<std::string>& timing_keys() {
    static const std::vector<std::string> keys{"gpu_ms", "cpu_ms", "reference_seconds"};
    return keys;
}

namespace {

// The most missing frames merge-reports lists one by one (as ranges).
constexpr std::size_t kMaxListedGap = 1000000;

std::string clipped(const json& value) {
    std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
    return text.size() > 80 ? text.substr(0, 77) + "..." : text;
}

bool whole_number(const json& value, std::size_t* out) {
    if (!value.is_number_unsigned())
        return false;
    *out = value.get<std::size_t>();
    return true;
}

// Every header key of `report` agrees with the first report's.
bool same_header(const std::string& first_name, const json& first, const std::string& name,
                 const json& report, std::string* error) {
    for (const auto& [key, value] : first.items()) {
        if (key == "frames")
            continue;
        if (!report.contains(key)) {
            *error = name + ": /" + key + ": missing, and " + first_name + " has it";
            return false;
        }
        if (report[key] != value) {
            *error = name + ": /" + key + ": " + clipped(report[key]) + " differs from " +
                     first_name + "'s " + clipped(value) +
                     ": the parts of one capture must run the same scene, settings and "
                     "renderer";
            return false;
        }
    }
    for (const auto& [key, value] : report.items())
        if (!first.contains(key)) {
            *error = name + ": /" + key + ": not in " + first_name;
            return false;
        }
    return true;
}

std::string index_ranges(const std::vector<std::size_t>& indices) {
    std::string text;
    for (std::size_t i = 0; i < indices.size();) {
        std::size_t j = i;
        while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1)
            ++j;
        if (!text.empty())
            text += ", ";
        text += std::to_string(indices[i]);
        if (j > i)
            text += "-" + std::to_string(indices[j]);
        i = j + 1;
    }
    return text;
}

// 1-based line and column of the 1-based byte `at` of `text`.
std::string line_column(const std::string& text, std::size_t at) {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < at && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return std::to_string(line) + ":" + std::to_string(column);
}

} // namespace

bool read_report(const std::string& path, json* report, std::string* error) {
    std::string text, why;
    if (!read_regular_file(path, kMaxJsonBytes, &text, &why)) {
        *error = path + ": cannot read: " + why;
        return false;
    }
    if (const std::size_t deep = json_too_deep_at(text)) {
        *error = path + ":" + line_column(text, deep) + ": invalid JSON: nested deeper than " +
                 std::to_string(kMaxJsonDepth) + " arrays and objects";
        return false;
    }
    *report = json::parse(text, nullptr, false);
    if (report->is_discarded()) {
        *error = path + ": not valid JSON";
        return false;
    }
    return true;
}

bool merge_capture_reports(const std::vector<std::string>& names, const std::vector<json>& reports,
                           bool without_timing, json* merged, std::string* error) {
    if (reports.empty()) {
        *error = "no report to merge";
        return false;
    }
    for (std::size_t r = 0; r < reports.size(); ++r)
        if (!reports[r].is_object() || !reports[r].contains("frames") ||
            !reports[r]["frames"].is_array()) {
            *error = names[r] + ": not a capture report (no \"frames\" list)";
            return false;
        }
    std::size_t total = 0;
    if (!whole_number(reports[0].value("frames_total", json()), &total)) {
        *error = names[0] + ": /frames_total: missing; the report was written before captures "
                            "recorded their frame count: capture it again";
        return false;
    }
    // Every index below frames_total needs an entry. The gaps are listed from a slot
    // per frame; a count far beyond the entries given (a damaged or hand-made report)
    // is refused before allocating what it claims.
    std::size_t entries = 0;
    for (const json& report : reports)
        entries += report["frames"].size();
    if (total > entries && total - entries > kMaxListedGap) {
        *error = names[0] + ": /frames_total: " + std::to_string(total) +
                 " frames, but the reports hold " + std::to_string(entries) +
                 " entries: some frames are missing";
        return false;
    }
    std::vector<const json*> slots(total, nullptr);
    std::vector<std::size_t> source(total, 0);
    for (std::size_t r = 0; r < reports.size(); ++r) {
        if (r > 0 && !same_header(names[0], reports[0], names[r], reports[r], error))
            return false;
        const json& frames = reports[r]["frames"];
        for (std::size_t k = 0; k < frames.size(); ++k) {
            std::size_t index = 0;
            const std::string where = names[r] + ": /frames/" + std::to_string(k) + "/index";
            if (!frames[k].is_object() || !whole_number(frames[k].value("index", json()), &index)) {
                *error = where + ": missing or not a whole number";
                return false;
            }
            if (index >= total) {
                *error = where + ": " + std::to_string(index) + " is past the last frame (" +
                         std::to_string(total - 1) + ")";
                return false;
            }
            if (slots[index]) {
                *error = where + ": frame " + std::to_string(index) + " is in " +
                         names[source[index]] + " too: the parts overlap";
                return false;
            }
            slots[index] = &frames[k];
            source[index] = r;
        }
    }
    std::vector<std::size_t> missing;
    for (std::size_t i = 0; i < total; ++i)
        if (!slots[i])
            missing.push_back(i);
    if (!missing.empty()) {
        *error = "frame" + std::string(missing.size() == 1 ? " " : "s ") + index_ranges(missing) +
                 " of " + std::to_string(total) +
                 " in no report: a part is missing or was interrupted";
        return false;
    }
    *merged = reports[0];
    json& frames = (*merged)["frames"] = json::array();
    for (const json* frame : slots) {
        json entry = *frame;
        if (without_timing)
            for (const std::string& key : timing_keys())
                entry.erase(key);
        frames.push_back(std::move(entry));
    }
    return true;
}

} // namespace lanterne::report
