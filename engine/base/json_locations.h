// Where each value of a JSON text starts, so that an error found after parsing, which
// knows only the value's JSON pointer ("/lights/0/radius"), can still name the line
// and column an editor jumps to. Built by one linear scan of the text beside the
// parse; Diagnostics looks a pointer up when an error or warning is reported
// (Diagnostics::locate), so no call site passes a position.
//
// The same scan finds numbers no double can hold (1e400, -1e400, an integer of 400
// digits): they are written over, in place and at the same length, with a stand-in
// (1e308 or -1e308) so that the parse goes on and every other error of the file is
// reported too; each is reported once, at its place, and errors a later check
// reports at that same pointer are about the stand-in, not the file, and are dropped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace lanterne {

// One reference token of a JSON pointer naming object member `key` (RFC 6901, "~" ->
// "~0", "/" -> "~1"). A key longer than kMaxEchoBytes is cut (see excerpt): pointers
// only ever name a value in a message, and a 5 MB key must not make every message
// under it 5 MB. Every pointer a message holds is built with it.
std::string json_pointer_token(const std::string& key);

// A line and column of a text file: 1-based lines ("\n" ends a line), 1-based columns
// counted in characters (UTF-8 code points) as editors count them, a tab one column.
struct TextPlace {
    int line = 0;
    int column = 0;
};

class JsonLocations {
  public:
    // A number of the text no double holds, replaced by its stand-in.
    struct OutOfRange {
        std::string pointer; // of the value
        TextPlace place;     // of its first character
        std::string token;   // as written (cut at kMaxEchoBytes)
    };

    // Scans `text` (comments allowed, as the parser allows them), recording where each
    // value starts and, for object members, where its key starts. Numbers out of range
    // are replaced in `text` by their stand-ins. Linear in the text. On text that is
    // not JSON the table is meaningless, but the scan still ends and never reads out of
    // bounds: the parse that follows reports the syntax error.
    static JsonLocations scan(std::string& text);

    // Where the value at `pointer` starts (or, with `key`, the key naming it, where it
    // is an object member). A repeated key names its last occurrence, whose value the
    // document keeps. A pointer the text does not hold (a key not given) is placed at
    // the deepest value on its way other than the whole document; false when there is
    // none.
    bool find(const std::string& pointer, bool key, TextPlace& place) const;
    // Whether the value at `pointer` is the stand-in of a number out of range.
    bool stand_in(const std::string& pointer) const;

    // The first kMaxErrorsPerFile numbers out of range, in the file's order, and the
    // count of the others.
    const std::vector<OutOfRange>& out_of_range() const { return out_of_range_; }
    std::size_t more_out_of_range() const { return more_out_of_range_; }

    // Steps of work done by scan and find (bytes, values, probes): what the scaling
    // test counts, since timings are not tests.
    std::size_t work() const { return work_; }
    std::size_t values() const { return nodes_.size(); }

  private:
    enum Kind : std::uint8_t { Scalar, Array, Object };
    struct Node {
        TextPlace value;
        TextPlace key;           // line 0 unless an object member
        std::uint32_t first = 0; // arrays: first of `count` entries in children_
        std::uint32_t count = 0;
        Kind kind = Scalar;
        bool stand_in = false;
    };
    class Scanner;
    static std::uint64_t member_hash(std::uint32_t object, const std::string& token);
    // The node at `pointer` (`exact`), else the deepest node on its way; -1 when the
    // table is empty or `pointer` is not a pointer.
    long node_at(const std::string& pointer, bool* exact) const;

    std::vector<Node> nodes_; // in the order values start
    std::vector<std::uint32_t> children_;
    // (object node, key token) -> member node.
    std::unordered_map<std::uint64_t, std::uint32_t> members_;
    std::vector<OutOfRange> out_of_range_;
    std::size_t more_out_of_range_ = 0;
    mutable std::size_t work_ = 0;
};

} // namespace lanterne
