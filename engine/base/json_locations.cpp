#include "base/json_locations.h"

#include "base/diagnostics.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string_view>

namespace lanterne {

std::string json_pointer_token(const std::string& key) {
    const std::string cut = key.size() > kMaxEchoBytes ? excerpt(key) : key;
    std::string out;
    out.reserve(cut.size());
    for (char c : cut) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

std::uint64_t JsonLocations::member_hash(std::uint32_t object, const std::string& token) {
    const std::uint64_t h = std::hash<std::string_view>{}(token);
    return h ^ (static_cast<std::uint64_t>(object) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2));
}

namespace {

// Whether `t` is a number as JSON writes it: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
bool json_number(std::string_view t) {
    std::size_t i = 0;
    const auto digits = [&] {
        const std::size_t start = i;
        while (i < t.size() && t[i] >= '0' && t[i] <= '9')
            ++i;
        return i > start;
    };
    if (i < t.size() && t[i] == '-')
        ++i;
    if (i < t.size() && t[i] == '0')
        ++i;
    else if (!digits())
        return false;
    if (i < t.size() && t[i] == '.' && (++i, !digits()))
        return false;
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        if (i < t.size() && (t[i] == '+' || t[i] == '-'))
            ++i;
        if (!digits())
            return false;
    }
    return i == t.size();
}

bool number_char(char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

} // namespace

// The scan: a stack of the open arrays and objects, the key each object is reading,
// and the line and column of the byte at `i_`.
class JsonLocations::Scanner {
  public:
    Scanner(std::string& text, JsonLocations& out) : text_(text), out_(out) {}

    void run() {
        while (i_ < text_.size()) {
            const char c = text_[i_];
            if (c == '/' && i_ + 1 < text_.size() && (text_[i_ + 1] == '/' || text_[i_ + 1] == '*'))
                comment();
            else if (c == '{' || c == '[')
                open(c == '{' ? Object : Array);
            else if (c == '}' || c == ']')
                close();
            else if (c == ',')
                comma();
            else if (c == '"')
                string();
            else if (c == '-' || (c >= '0' && c <= '9'))
                number();
            else if (c >= 'a' && c <= 'z')
                literal();
            else
                advance(1); // white space, ':', or a byte the parse will refuse
        }
    }

  private:
    struct Frame {
        std::uint32_t node = 0;
        Kind kind = Scalar;
        bool expect_key = false; // objects: the next string is a key
        bool have_key = false;   // objects: a key was read, its value not yet begun
        std::string key;         // objects: the pointer token of the member being read
        TextPlace key_place;
        std::vector<std::uint32_t> children = {}; // arrays
    };

    void advance(std::size_t n) {
        out_.work_ += n;
        for (const std::size_t end = std::min(text_.size(), i_ + n); i_ < end; ++i_) {
            const unsigned char c = static_cast<unsigned char>(text_[i_]);
            if (c == '\n') {
                ++place_.line;
                place_.column = 1;
            } else if ((c & 0xC0) != 0x80) { // a character's first byte
                ++place_.column;
            }
        }
    }

    void comment() {
        std::size_t end = text_[i_ + 1] == '/' ? text_.find('\n', i_) : text_.find("*/", i_ + 2);
        end = end == std::string::npos ? text_.size() : end + (text_[i_ + 1] == '*' ? 2 : 0);
        advance(end - i_);
    }

    // A value starts at i_: a node, entered in its parent.
    std::uint32_t begin_value(Kind kind) {
        ++out_.work_;
        const auto index = static_cast<std::uint32_t>(out_.nodes_.size());
        Node node;
        node.value = place_;
        node.kind = kind;
        if (!stack_.empty()) {
            Frame& parent = stack_.back();
            if (parent.kind == Array) {
                parent.children.push_back(index);
            } else if (parent.have_key) {
                node.key = parent.key_place;
                parent.have_key = false;
                out_.members_[member_hash(parent.node, parent.key)] = index;
            }
        }
        out_.nodes_.push_back(node);
        return index;
    }

    void open(Kind kind) {
        Frame frame;
        frame.node = begin_value(kind);
        frame.kind = kind;
        frame.expect_key = kind == Object;
        stack_.push_back(std::move(frame));
        advance(1);
    }

    void close() {
        advance(1);
        if (stack_.empty())
            return;
        Frame& frame = stack_.back();
        if (frame.kind == Array) {
            Node& node = out_.nodes_[frame.node];
            node.first = static_cast<std::uint32_t>(out_.children_.size());
            node.count = static_cast<std::uint32_t>(frame.children.size());
            out_.children_.insert(out_.children_.end(), frame.children.begin(),
                                  frame.children.end());
        }
        stack_.pop_back();
    }

    void comma() {
        if (!stack_.empty() && stack_.back().kind == Object)
            stack_.back().expect_key = true;
        advance(1);
    }

    void string() {
        std::size_t end = i_ + 1;
        bool escaped = false;
        for (; end < text_.size() && text_[end] != '"'; ++end)
            if (text_[end] == '\\') {
                escaped = true;
                ++end;
            }
        end = std::min(end + 1, text_.size());
        if (!stack_.empty() && stack_.back().kind == Object && stack_.back().expect_key) {
            Frame& frame = stack_.back();
            frame.expect_key = false;
            frame.have_key = true;
            frame.key_place = place_;
            frame.key = json_pointer_token(decode(i_, end, escaped));
        } else {
            begin_value(Scalar);
        }
        advance(end - i_);
    }

    // The key of the string text_[begin, end), quotes included, as the parser reads it.
    std::string decode(std::size_t begin, std::size_t end, bool escaped) const {
        if (end - begin < 2)
            return {};
        if (escaped) {
            try {
                return nlohmann::json::parse(std::string_view(text_).substr(begin, end - begin))
                    .get<std::string>();
            } catch (const std::exception&) { // the parse that follows reports it
            }
        }
        return text_.substr(begin + 1, end - begin - 2);
    }

    void number() {
        std::size_t end = i_;
        while (end < text_.size() && number_char(text_[end]))
            ++end;
        const std::uint32_t node = begin_value(Scalar);
        const std::string token = text_.substr(i_, end - i_);
        if (json_number(token) && std::isinf(std::strtod(token.c_str(), nullptr)))
            out_of_range(node, token);
        advance(end - i_);
    }

    // Writes the stand-in over the number (the shortest number out of range, "2e308",
    // is as long as "1e308"; a negative one has a sign more) and records where it was.
    void out_of_range(std::uint32_t node, const std::string& token) {
        const std::string stand_in = token[0] == '-' ? "-1e308" : "1e308";
        text_.replace(i_, token.size(),
                      stand_in + std::string(token.size() - stand_in.size(), ' '));
        out_.nodes_[node].stand_in = true;
        if (out_.out_of_range_.size() >= kMaxErrorsPerFile) {
            ++out_.more_out_of_range_;
            return;
        }
        std::string pointer;
        for (const Frame& frame : stack_)
            pointer += "/" + (frame.kind == Object ? frame.key
                                                   : std::to_string(frame.children.size() - 1));
        out_.out_of_range_.push_back({pointer, place_, excerpt(token)});
    }

    void literal() {
        std::size_t end = i_;
        while (end < text_.size() && text_[end] >= 'a' && text_[end] <= 'z')
            ++end;
        begin_value(Scalar);
        advance(end - i_);
    }

    std::string& text_;
    JsonLocations& out_;
    std::vector<Frame> stack_;
    std::size_t i_ = 0;
    TextPlace place_{1, 1};
};

JsonLocations JsonLocations::scan(std::string& text) {
    JsonLocations out;
    Scanner(text, out).run();
    return out;
}

long JsonLocations::node_at(const std::string& pointer, bool* exact) const {
    *exact = false;
    if (nodes_.empty() || (!pointer.empty() && pointer[0] != '/'))
        return -1;
    std::uint32_t node = 0;
    for (std::size_t at = 0; at < pointer.size();) {
        std::size_t end = pointer.find('/', at + 1);
        end = end == std::string::npos ? pointer.size() : end;
        // Tokens stay escaped (~0, ~1): members are entered by their escaped token.
        const std::string token = pointer.substr(at + 1, end - at - 1);
        work_ += 1 + token.size();
        at = end;
        const Node& n = nodes_[node];
        if (n.kind == Array) {
            if (token.empty() || token.size() > 9 ||
                token.find_first_not_of("0123456789") != std::string::npos)
                return node;
            const unsigned long index = std::stoul(token);
            if (index >= n.count)
                return node;
            node = children_[n.first + index];
        } else if (n.kind == Object) {
            auto found = members_.find(member_hash(node, token));
            if (found == members_.end())
                return node;
            node = found->second;
        } else {
            return node;
        }
    }
    *exact = true;
    return node;
}

bool JsonLocations::find(const std::string& pointer, bool key, TextPlace& place) const {
    bool exact = false;
    const long node = node_at(pointer, &exact);
    // A value the file does not give (a default, a missing key) is placed at the
    // deepest value above it that it does give, the object it would be in; not at the
    // whole document, which would place every such message at 1:1.
    if (node < 0 || (node == 0 && !exact))
        return false;
    key = key && exact;
    const Node& n = nodes_[static_cast<std::size_t>(node)];
    place = key && n.key.line > 0 ? n.key : n.value;
    return true;
}

bool JsonLocations::stand_in(const std::string& pointer) const {
    bool exact = false;
    const long node = node_at(pointer, &exact);
    return exact && nodes_[static_cast<std::size_t>(node)].stand_in;
}

} // namespace lanterne
