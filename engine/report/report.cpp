#include "report/report.h"

#include "base/files.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace lanterne::report {

using nlohmann::json;

double median(std::vector<double> v) {
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double quantile(std::vector<double> v, double q) {
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const double at = std::clamp(q, 0.0, 1.0) * double(v.size() - 1);
    const std::size_t below = std::size_t(at);
    const std::size_t above = std::min(below + 1, v.size() - 1);
    return v[below] + (at - double(below)) * (v[above] - v[below]);
}

std::string shaded_per_useful(const FrameStats& w) {
    char text[32];
    if (w.fragments_useful == 0)
        std::snprintf(text, sizeof text, "%s", w.fragments_shaded ? "inf" : "-");
    else
        std::snprintf(text, sizeof text, "%.2f",
                      double(w.fragments_shaded) / double(w.fragments_useful));
    return text;
}

json work_json(const FrameStats& work) {
    return {{"passes", work.passes},
            {"draws", work.draws},
            {"triangles", work.triangles},
            {"fragments_shaded", work.fragments_shaded},
            {"fragments_useful", work.fragments_useful},
            {"shadow_triangles", work.shadow_triangles},
            {"stencil_fragments", work.stencil_fragments},
            {"shadow_folds", work.shadow_folds},
            {"shadow_overflows", work.shadow_overflows}};
}

json light_json(const LightStats& light) {
    json overflows = json::array();
    for (const ShadowOverflow& o : light.shadow_overflows)
        overflows.push_back({{"object", o.name}, {"depth", o.depth}});
    return {{"name", light.name},
            {"skipped", light.skipped != nullptr},
            {"skip_reason", light.skipped ? light.skipped : ""},
            {"draws", light.draws},
            {"triangles", light.triangles},
            {"fragments_shaded", light.fragments_shaded},
            {"fragments_useful", light.fragments_useful},
            {"scissor", {light.scissor[0], light.scissor[1], light.scissor[2], light.scissor[3]}},
            {"light_volume", light.light_volume},
            {"shadow_volumes", light.shadow_volumes},
            {"depth_fail_volumes", light.depth_fail_volumes},
            {"shadow_triangles", light.shadow_triangles},
            {"stencil_fragments", light.stencil_fragments},
            {"shadow_folds", light.shadow_folds},
            {"shadow_overflows", overflows}};
}

json programs_json(const std::vector<ProgramReport>& programs) {
    json out = json::array();
    for (const ProgramReport& p : programs)
        out.push_back({{"name", p.name},
                       {"features", p.features},
                       {"target", p.target},
                       {"native_instructions", p.native_instructions}});
    return out;
}

std::string black_mismatch_rule() {
    char rule[160];
    std::snprintf(rule, sizeof rule,
                  "compared pixels black (every channel below 0.5/255) in one image and lit (a "
                  "channel above %.0f/255) in the other",
                  kBlackMismatchLit * 255.0);
    return rule;
}

json error_json(const ErrorReport& e) {
    auto figure = [&](double v) { return e.valid() ? json(v) : json(nullptr); };
    return {{"valid", e.valid()},
            {"invalid_reason", e.valid() ? json(nullptr) : json(e.invalid_reason)},
            {"rmse", figure(e.rmse)},
            {"psnr", figure(e.psnr)},
            {"max_abs", figure(e.max_abs)},
            {"p99", figure(e.p99)},
            {"compared_pixels", e.compared_pixels},
            {"excluded_pixels", e.excluded_pixels},
            {"shadow_boundary_pixels", e.shadow_boundary_pixels},
            {"excluded_reason",
             "silhouette edges, where rasterization and ray casting may legitimately "
             "see different surfaces (from the reference's object ids and depths), and "
             "shadow boundaries, where a shadow ray passes within 1.5 pixels of a caster's "
             "silhouette edge as the light sees it (shadow_boundary_pixels of the "
             "excluded_pixels)"},
            {"black_mismatch_pixels", e.black_mismatch_pixels},
            {"black_mismatch_rule", black_mismatch_rule()},
            // The output values as displayed: encoded when the scene's output is sRGB.
            {"space", e.space == ColorEncoding::Srgb ? "srgb output" : "linear output"}};
}

ErrorReport pool_errors(const std::vector<ErrorReport>& errors, const std::vector<double>& times) {
    ErrorReport p;
    double squares = 0.0;
    bool identical = true;
    for (std::size_t k = 0; k < errors.size(); ++k) {
        const ErrorReport& e = errors[k];
        if (!e.valid() && p.valid()) {
            char at[48];
            std::snprintf(at, sizeof at, "at t=%.3f: ", k < times.size() ? times[k] : 0.0);
            p.invalid_reason = at + e.invalid_reason;
        }
        squares += e.rmse * e.rmse;
        identical = identical && e.psnr == 100.0;
        p.max_abs = std::max(p.max_abs, e.max_abs);
        p.p99 = std::max(p.p99, e.p99);
        p.compared_pixels += e.compared_pixels;
        p.excluded_pixels += e.excluded_pixels;
        p.shadow_boundary_pixels += e.shadow_boundary_pixels;
        p.black_mismatch_pixels += e.black_mismatch_pixels;
        p.nan_count += e.nan_count;
        p.inf_count += e.inf_count;
        p.reference_nan_count += e.reference_nan_count;
        p.reference_inf_count += e.reference_inf_count;
    }
    if (!p.valid()) {
        p.rmse = p.psnr = p.max_abs = p.p99 = std::numeric_limits<double>::quiet_NaN();
        return p;
    }
    p.rmse = errors.empty() ? 0.0 : std::sqrt(squares / double(errors.size()));
    // The single-frame PSNR's rule (compare_with_reference): 100 dB for
    // identical images alone, so a pooled score never claims more than its frames.
    p.psnr = psnr_of(p.rmse, identical);
    return p;
}

FrameComparison compare_frame(const std::vector<std::uint8_t>& pixels,
                              const std::vector<float>& unclamped,
                              const ReferenceImage& reference) {
    FrameComparison out;
    out.error = compare_with_reference(pixels, unclamped, reference);
    std::vector<float> frame(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i)
        frame[i] = i < unclamped.size() && !std::isfinite(unclamped[i]) ? unclamped[i]
                                                                        : pixels[i] / 255.0f;
    out.heat_map = error_heat_map(frame, reference);
    return out;
}

json lights_summary_json(const std::vector<LightStats>& lights, std::size_t first) {
    std::uint64_t triangles = 0, shaded = 0, useful = 0, shadow_triangles = 0, stencil = 0;
    long long skipped = 0, draws = 0, volumes = 0, shadow_volumes = 0, depth_fail = 0, folds = 0,
              overflows = 0;
    json reasons = json::object();
    for (std::size_t k = first; k < lights.size(); ++k) {
        const LightStats& l = lights[k];
        if (l.skipped) {
            ++skipped;
            json& n = reasons[l.skipped];
            n = n.is_null() ? 1 : n.get<long long>() + 1;
        }
        draws += l.draws;
        triangles += l.triangles;
        shaded += l.fragments_shaded;
        useful += l.fragments_useful;
        volumes += l.light_volume;
        shadow_volumes += l.shadow_volumes;
        depth_fail += l.depth_fail_volumes;
        shadow_triangles += l.shadow_triangles;
        stencil += l.stencil_fragments;
        folds += l.shadow_folds;
        overflows += static_cast<long long>(l.shadow_overflows.size());
    }
    return {{"count", lights.size() > first ? lights.size() - first : 0},
            {"skipped", skipped},
            {"skip_reasons", reasons},
            {"draws", draws},
            {"triangles", triangles},
            {"fragments_shaded", shaded},
            {"fragments_useful", useful},
            {"light_volumes", volumes},
            {"shadow_volumes", shadow_volumes},
            {"depth_fail_volumes", depth_fail},
            {"shadow_triangles", shadow_triangles},
            {"stencil_fragments", stencil},
            {"shadow_folds", folds},
            {"shadow_overflows", overflows}};
}

json captured_frame_json(const CapturedFrame& frame, std::size_t listed_lights) {
    const std::vector<LightStats>& all = frame.work.lights;
    const std::size_t listed = std::min(listed_lights, all.size());
    json lights = json::array();
    for (std::size_t k = 0; k < listed; ++k)
        lights.push_back(light_json(all[k]));
    json entry = {{"file", frame.file},
                  {"name", frame.name},
                  {"time", frame.time},
                  {"gpu_ms", frame.gpu_ms},
                  {"cpu_ms", frame.cpu_ms},
                  {"passes", frame.timed.passes},
                  {"draws", frame.timed.draws},
                  {"triangles", frame.timed.triangles},
                  {"fragments_shaded", frame.work.fragments_shaded},
                  {"fragments_useful", frame.work.fragments_useful},
                  {"shadow_overflows", frame.work.shadow_overflows},
                  {"lights", lights}};
    if (listed < all.size())
        entry["lights_not_listed"] = lights_summary_json(all, listed);
    return entry;
}

void add_comparison(json& entry, const ErrorReport& e, double reference_seconds,
                    const std::string& heat_map_file) {
    entry["error"] = error_json(e);
    entry["nan_count"] = e.nan_count;
    entry["inf_count"] = e.inf_count;
    entry["reference_nan_count"] = e.reference_nan_count;
    entry["reference_inf_count"] = e.reference_inf_count;
    entry["reference_seconds"] = reference_seconds;
    entry["heat_map"] = heat_map_file;
}

std::string BenchRow::label() const {
    if (!mode.empty())
        return mode + ", mipmaps " + mipmaps;
    const std::string aa = antialias > 1 ? " aa" + std::to_string(antialias) : "";
    return (attenuation_size ? tier + " " + std::to_string(attenuation_size) : tier) + aa;
}

bool BenchRow::measured() const {
    return !errors.empty() && pooled().valid();
}

json bench_row_json(const BenchRow& row) {
    ErrorReport e = row.pooled();
    // No error figure without frames compared (--error-frames 0), nor for an
    // invalid comparison: null, not a number that reads as a score.
    const bool measured = row.measured();
    auto figure = [&](double v) { return measured ? json(v) : json(nullptr); };
    json out = work_json(row.work);
    out.update(
        {{"label", row.label()},
         {"tier", row.tier},
         {"attenuation_size", row.attenuation_size ? json(row.attenuation_size) : json(nullptr)},
         {"antialias", row.antialias},
         {"gpu_ms", median(row.gpu_ms)},
         {"wall_ms", median(row.wall_ms)},
         {"valid", row.errors.empty() ? json(nullptr) : json(e.valid())},
         {"invalid_reason", e.valid() ? json(nullptr) : json(e.invalid_reason)},
         {"rmse", figure(e.rmse)},
         {"psnr", figure(e.psnr)},
         {"max_abs", figure(e.max_abs)},
         {"p99", figure(e.p99)},
         {"excluded_pixels", e.excluded_pixels},
         {"shadow_boundary_pixels", e.shadow_boundary_pixels},
         {"black_mismatch_pixels",
          row.errors.empty() ? json(nullptr) : json(e.black_mismatch_pixels)}});
    if (!row.mode.empty())
        out.update({{"mode", row.mode}, {"mipmaps", row.mipmaps}});
    return out;
}

std::string xml_escape(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        default:
            // XML 1.0 allows no control characters but tab, newline and return.
            if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
                out += ' ';
            else
                out += c;
        }
    }
    return out;
}

namespace {

// `b` dominates `a`: no slower, no farther from the reference, and one of them strictly.
bool dominates(double time_b, double psnr_b, double time_a, double psnr_a) {
    return time_b <= time_a && psnr_b >= psnr_a && (time_b < time_a || psnr_b > psnr_a);
}

} // namespace

std::vector<ParetoMark> pareto_marks(const std::vector<const BenchRow*>& rows) {
    const std::size_t n = rows.size();
    std::vector<ParetoMark> marks(n);
    std::vector<double> time(n), psnr(n);
    for (std::size_t i = 0; i < n; ++i) {
        marks[i].compared = rows[i]->measured();
        time[i] = median(rows[i]->wall_ms);
        psnr[i] = marks[i].compared ? rows[i]->pooled().psnr : 0.0;
    }
    for (std::size_t i = 0; i < n; ++i) {
        ParetoMark& m = marks[i];
        for (std::size_t j = 0; j < n && m.compared; ++j) {
            if (j == i || !marks[j].compared || !dominates(time[j], psnr[j], time[i], psnr[i]))
                continue;
            // The fastest dominator, then the closest to the reference, then the first.
            if (!m.dominated || time[j] < time[m.by] ||
                (time[j] == time[m.by] && psnr[j] > psnr[m.by]))
                m.by = j;
            m.dominated = true;
        }
        if (!m.dominated)
            continue;
        m.time_ratio = time[i] > 0.0 ? time[m.by] / time[i] : 1.0;
        m.psnr_gain = psnr[m.by] - psnr[i];
        m.within_noise = time[m.by] >= quantile(rows[i]->wall_ms, 0.25) &&
                         time[m.by] <= quantile(rows[i]->wall_ms, 0.75);
    }
    return marks;
}

std::vector<ParetoMark> pareto_marks(const std::vector<BenchRow>& rows) {
    std::vector<const BenchRow*> pointers;
    for (const BenchRow& r : rows)
        pointers.push_back(&r);
    return pareto_marks(pointers);
}

std::string pareto_text(const ParetoMark& mark, const std::vector<const BenchRow*>& rows) {
    if (!mark.compared)
        return "-";
    if (!mark.dominated)
        return "front";
    char figures[96];
    std::snprintf(figures, sizeof figures, " (%.2fx the time%s, %+.2f dB)", mark.time_ratio,
                  mark.within_noise ? ", within noise" : "", mark.psnr_gain);
    return "dominated by " + rows[mark.by]->label() + figures;
}

json pareto_json(const ParetoMark& mark, const std::vector<const BenchRow*>& rows) {
    if (!mark.compared)
        return {{"pareto", nullptr}, {"dominated_by", nullptr}};
    if (!mark.dominated)
        return {{"pareto", "front"}, {"dominated_by", nullptr}};
    return {{"pareto", "dominated"},
            {"dominated_by", rows[mark.by]->label()},
            {"dominated_by_time_ratio", mark.time_ratio},
            {"dominated_by_psnr_gain_db", mark.psnr_gain},
            {"within_noise", mark.within_noise}};
}

bool is_software_renderer(const std::string& renderer) {
    std::string lower;
    for (char c : renderer)
        lower += char(std::tolower(static_cast<unsigned char>(c)));
    for (const char* name :
         {"llvmpipe", "softpipe", "swrast", "swiftshader", "software rasterizer"})
        if (lower.find(name) != std::string::npos)
            return true;
    return false;
}

namespace {

bool boxes_meet(const ChartLabel& a, const ChartLabel& b) {
    return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height &&
           b.y < a.y + a.height;
}

// The first placed box that `box` meets, or null.
const ChartLabel* first_met(const ChartLabel& box, const std::vector<ChartLabel>& labels,
                            const std::vector<bool>& placed) {
    for (std::size_t j = 0; j < labels.size(); ++j)
        if (placed[j] && boxes_meet(box, labels[j]))
            return &labels[j];
    return nullptr;
}

} // namespace

std::vector<ChartLabel> layout_chart_labels(const std::vector<std::pair<double, double>>& points,
                                            const std::vector<std::string>& texts, double top,
                                            double bottom) {
    std::vector<ChartLabel> labels(points.size());
    std::vector<std::size_t> order(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        ChartLabel& l = labels[i];
        l.point_x = points[i].first;
        l.point_y = points[i].second;
        l.width = kChartLabelCharWidth * double(i < texts.size() ? texts[i].size() : 0) + 4.0;
        l.height = kChartLabelHeight;
        l.x = l.point_x + 8.0;
        l.y = l.point_y - l.height / 2;
        order[i] = i;
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return labels[a].point_y < labels[b].point_y;
    });
    std::vector<bool> placed(points.size(), false);
    for (std::size_t i : order) {
        ChartLabel& l = labels[i];
        l.y = std::max(l.y, top);
        // Each step moves past one placed box, which it then no longer meets: at most
        // one step per box (the bound keeps a wrong step from looping).
        const ChartLabel* met = first_met(l, labels, placed);
        for (std::size_t step = 0; met && step < labels.size(); ++step) {
            l.y = met->y + met->height + 1.0;
            met = first_met(l, labels, placed);
        }
        if (l.y + l.height > bottom) {
            l.y = bottom - l.height;
            met = first_met(l, labels, placed);
            for (std::size_t step = 0; met && step < labels.size(); ++step) {
                l.y = met->y - l.height - 1.0;
                met = first_met(l, labels, placed);
            }
        }
        placed[i] = true;
    }
    return labels;
}

namespace {

// The rows' points, filled on the front and hollow (their labels grey) off it. Settings
// of similar cost and error sit close: labels are laid out not to overlap, a label
// moved off its point joined to it by a leader line.
void draw_points(std::ostringstream& s, const std::vector<std::pair<double, double>>& points,
                 const std::vector<std::string>& texts, const std::vector<ParetoMark>& marks,
                 double top, double bottom) {
    const std::vector<ChartLabel> labels = layout_chart_labels(points, texts, top, bottom);
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const ChartLabel& l = labels[i];
        const bool front = marks[i].front();
        s << "<circle class=\"" << (front ? "front" : "dominated") << "\" cx=\"" << l.point_x
          << "\" cy=\"" << l.point_y << "\" r=\"5\" "
          << (front ? "fill=\"#d33\"" : "fill=\"white\" stroke=\"#777\" stroke-width=\"1.5\"")
          << "/>\n";
        if (std::abs(l.y + l.height / 2 - l.point_y) > l.height / 2)
            s << "<line class=\"leader\" x1=\"" << l.point_x + 5 << "\" y1=\"" << l.point_y
              << "\" x2=\"" << l.x << "\" y2=\"" << l.y + l.height / 2 << "\" stroke=\"#999\"/>\n";
        s << "<text class=\"label\" x=\"" << l.x + 2 << "\" y=\"" << l.y + l.height - 3.5 << "\""
          << (front ? "" : " fill=\"#999\"") << ">" << xml_escape(texts[i]) << "</text>\n";
    }
}

// The front as a step line in order of time: from each front point across to the next
// one's time, then down to its error, so that every point above and right of the line
// is dominated.
void draw_front(std::ostringstream& s, const std::vector<std::pair<double, double>>& points,
                const std::vector<ParetoMark>& marks) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (marks[i].front())
            order.push_back(i);
    // x grows with time (front points of one time are of one error too).
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return points[a].first != points[b].first ? points[a].first < points[b].first
                                                  : points[a].second < points[b].second;
    });
    s << "<polyline class=\"front\" fill=\"none\" stroke=\"#d33\" stroke-width=\"2\" "
         "points=\"";
    for (std::size_t k = 0; k < order.size(); ++k) {
        const auto& p = points[order[k]];
        if (k > 0)
            s << p.first << "," << points[order[k - 1]].second << " ";
        s << p.first << "," << p.second << " ";
    }
    s << "\"/>\n";
}

} // namespace

std::string bench_chart_svg(const std::vector<const BenchRow*>& rows, const std::string& title) {
    if (rows.empty())
        return {};
    std::vector<double> time, error;
    for (const BenchRow* r : rows) {
        time.push_back(median(r->wall_ms));
        error.push_back(r->pooled().rmse);
    }
    const double W = 720, H = 460, left = 80, right = 30, top = 50, bottom = 60;
    // Time spans the rows' range (differences are what matter), error starts at 0.
    double t_lo = *std::min_element(time.begin(), time.end());
    double t_hi = *std::max_element(time.begin(), time.end());
    double pad = std::max((t_hi - t_lo) * 0.15, t_hi * 0.02 + 1e-3);
    t_lo = std::max(0.0, t_lo - pad);
    t_hi += pad;
    double e_max = *std::max_element(error.begin(), error.end()) * 1.15;
    if (e_max <= 0)
        e_max = 1;
    auto x = [&](double t) { return left + (t - t_lo) / (t_hi - t_lo) * (W - left - right); };
    auto y = [&](double e) { return H - bottom - e / e_max * (H - top - bottom); };
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">"
      << xml_escape(title) << "</text>\n";
    // Axes and ticks.
    s << "<line x1=\"" << left << "\" y1=\"" << H - bottom << "\" x2=\"" << W - right << "\" y2=\""
      << H - bottom << "\" stroke=\"black\"/>\n"
      << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\""
      << H - bottom << "\" stroke=\"black\"/>\n";
    for (int i = 0; i <= 5; ++i) {
        double t = t_lo + (t_hi - t_lo) * i / 5, e = e_max * i / 5;
        char label[32];
        std::snprintf(label, sizeof label, "%.2f", t);
        s << "<text x=\"" << x(t) << "\" y=\"" << H - bottom + 18 << "\" text-anchor=\"middle\">"
          << label << "</text>\n";
        std::snprintf(label, sizeof label, "%.4f", e);
        s << "<text x=\"" << left - 6 << "\" y=\"" << y(e) + 4 << "\" text-anchor=\"end\">" << label
          << "</text>\n"
          << "<line x1=\"" << left << "\" y1=\"" << y(e) << "\" x2=\"" << W - right << "\" y2=\""
          << y(e) << "\" stroke=\"#eee\"/>\n";
    }
    s << "<text x=\"" << (left + W - right) / 2 << "\" y=\"" << H - 16
      << "\" text-anchor=\"middle\">wall ms per frame (median)</text>\n"
      << "<text x=\"18\" y=\"" << (top + H - bottom) / 2
      << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " << (top + H - bottom) / 2
      << ")\">RMSE against the reference</text>\n";
    std::vector<std::pair<double, double>> points;
    std::vector<std::string> texts;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        points.emplace_back(x(time[i]), y(error[i]));
        texts.push_back(rows[i]->label());
    }
    const std::vector<ParetoMark> marks = pareto_marks(rows);
    draw_front(s, points, marks);
    draw_points(s, points, texts, marks, top, H - bottom);
    s << "<text class=\"legend\" x=\"" << W - right << "\" y=\"" << top - 8
      << "\" text-anchor=\"end\" font-size=\"11\">filled: Pareto front (no row both faster "
         "and closer to the reference); hollow: dominated</text>\n"
      << "</svg>\n";
    return s.str();
}

std::string CaptureReport::head_text(const json& header) {
    json keys = header;
    keys.erase("frames");
    if (keys.empty())
        return "{\n  \"frames\": [";
    // As write_json writes it, less the closing brace: "frames" comes last.
    std::string head = keys.dump(2, ' ', false, json::error_handler_t::replace);
    head.resize(head.size() - 2); // "\n}"
    return head + ",\n  \"frames\": [";
}

std::string CaptureReport::entry_text(const json& entry, std::size_t frames_before) {
    // Indented as write_json indents an array's element two levels in, so that the
    // file reads as the report always did (a JSON string holds no raw newline).
    const std::string text = entry.dump(2, ' ', false, json::error_handler_t::replace);
    std::string out = frames_before ? ",\n    " : "\n    ";
    out.reserve(out.size() + text.size() + text.size() / 8);
    for (char c : text)
        out += c == '\n' ? std::string("\n    ") : std::string(1, c);
    return out;
}

const std::string& CaptureReport::tail_text() {
    static const std::string tail = "\n  ]\n}\n";
    return tail;
}

bool CaptureReport::open(const std::string& path, const json& header, std::string* error) {
    frames_ = 0;
    return file_.open(path, head_text(header), tail_text(), error);
}

bool CaptureReport::add_frame(const json& entry, std::string* error) {
    if (!file_.append(entry_text(entry, frames_), error))
        return false;
    ++frames_;
    return true;
}

bool write_json(const std::string& path, const json& j, std::string* error, OutputName name) {
    // A file name that is not UTF-8 (Linux allows any bytes) would make dump()
    // throw after every frame is rendered: such bytes are written as U+FFFD.
    return write_file_atomic(path, j.dump(2, ' ', false, json::error_handler_t::replace) + "\n",
                             error, name);
}

} // namespace lanterne::report
