// Frame-spec grammar (OpenCue / Nuke style):
//   spec  := item (',' item)*
//   item  := frame | frame '-' frame | frame '-' frame 'x' step
//   frame := ['-'] digits          step := digits (> 0)
// A range whose end is below its start counts down ("10-1" = 10,9,...,1),
// as in OpenCue. Whitespace around items is ignored.
#include "frames/frames.h"

#include <cctype>
#include <climits>
#include <unordered_set>

namespace snowfx {
namespace {

// Past this many frames a spec is almost certainly a typo ("1-1000000000").
constexpr long long kMaxFrames = 10'000'000;

[[noreturn]] void fail(const std::string& spec, const std::string& why) {
    throw FrameSpecError("frame spec \"" + spec + "\": " + why);
}

// Reads an optionally negative integer at s[pos]; advances pos.
bool read_int(const std::string& s, size_t& pos, long long& value, bool allow_sign) {
    size_t p = pos;
    bool negative = false;
    if (allow_sign && p < s.size() && s[p] == '-') { negative = true; ++p; }
    size_t digits_start = p;
    long long v = 0;
    while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) {
        v = v * 10 + (s[p] - '0');
        if (v > INT_MAX) return false;
        ++p;
    }
    if (p == digits_start) return false;
    value = negative ? -v : v;
    pos = p;
    return true;
}

std::string trim(const std::string& s) {
    size_t a = s.find_first_not_of(" \t");
    if (a == std::string::npos) return "";
    size_t b = s.find_last_not_of(" \t");
    return s.substr(a, b - a + 1);
}

}  // namespace

std::vector<int> parse_frame_spec(const std::string& spec) {
    if (spec.find(':') != std::string::npos)
        fail(spec, "':' is ambiguous (OpenCue reads \"1-10:2\" as an interleave, AWS Deadline Cloud as a "
                   "step); write a step as \"1-10x2\" or list the frames with commas");
    if (trim(spec).empty()) fail(spec, "empty; expected e.g. \"1-120\", \"1-10x2\" or \"1,5,9\"");

    std::vector<int> frames;
    std::unordered_set<int> seen;
    auto add = [&](long long f) {
        if (seen.insert(static_cast<int>(f)).second) frames.push_back(static_cast<int>(f));
    };

    size_t start = 0;
    while (start <= spec.size()) {
        size_t comma = spec.find(',', start);
        if (comma == std::string::npos) comma = spec.size();
        const std::string item = trim(spec.substr(start, comma - start));
        start = comma + 1;
        if (item.empty()) fail(spec, "empty item between commas");

        size_t pos = 0;
        long long a = 0;
        if (!read_int(item, pos, a, true)) fail(spec, "\"" + item + "\" is not a frame number or range");
        if (pos == item.size()) {
            add(a);
            continue;
        }
        if (item[pos] != '-') fail(spec, "unexpected '" + std::string(1, item[pos]) + "' in \"" + item + "\"");
        ++pos;
        long long b = 0;
        if (!read_int(item, pos, b, true)) fail(spec, "\"" + item + "\": expected a range end after '-'");
        long long step = 1;
        if (pos < item.size()) {
            if (item[pos] != 'x') fail(spec, "unexpected '" + std::string(1, item[pos]) + "' in \"" + item + "\"");
            ++pos;
            if (!read_int(item, pos, step, false) || pos != item.size())
                fail(spec, "\"" + item + "\": expected a positive step after 'x'");
            if (step <= 0) fail(spec, "\"" + item + "\": the step must be positive");
        }
        const long long count = (a <= b ? b - a : a - b) / step + 1;
        if (static_cast<long long>(frames.size()) + count > kMaxFrames)
            fail(spec, "more than " + std::to_string(kMaxFrames) + " frames");
        if (a <= b)
            for (long long f = a; f <= b; f += step) add(f);
        else
            for (long long f = a; f >= b; f -= step) add(f);
        if (comma == spec.size()) break;
    }
    return frames;
}

std::vector<int> clamp_frames(const std::vector<int>& frames, int first, int last) {
    std::vector<int> kept;
    for (int f : frames)
        if (f >= first && f <= last) kept.push_back(f);
    return kept;
}

std::string expand_output_pattern(const std::string& pattern, int frame, bool multi_frame) {
    size_t run_end = pattern.rfind('#');
    if (run_end == std::string::npos) {
        if (!multi_frame) return pattern;
        // Insert before the extension of the file name (not of a folder).
        size_t slash = pattern.find_last_of('/');
        size_t dot = pattern.rfind('.');
        if (dot == std::string::npos || (slash != std::string::npos && dot < slash) ||
            dot == (slash == std::string::npos ? 0 : slash + 1))
            dot = pattern.size();
        return expand_output_pattern(pattern.substr(0, dot) + "_####" + pattern.substr(dot), frame, true);
    }
    size_t run_start = run_end;
    while (run_start > 0 && pattern[run_start - 1] == '#') --run_start;
    const size_t width = run_end - run_start + 1;

    std::string digits = std::to_string(frame < 0 ? -static_cast<long long>(frame) : frame);
    if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
    if (frame < 0) digits.insert(0, 1, '-');
    return pattern.substr(0, run_start) + digits + pattern.substr(run_end + 1);
}

}  // namespace snowfx

namespace snowfx {

std::string format_frame_spec(const std::vector<int>& frames) {
    std::string out;
    size_t i = 0;
    while (i < frames.size()) {
        // The longest run from i with a constant positive step (at least 3
        // frames, else two singles read better: "1,5" not "1-5x4").
        size_t j = i + 1;
        const long long step = j < frames.size() ? (long long)frames[j] - frames[i] : 0;
        if (step > 0)
            while (j + 1 < frames.size() && (long long)frames[j + 1] - frames[j] == step) ++j;
        if (!out.empty()) out += ',';
        if (step > 0 && (j - i >= 2 || step == 1) && j < frames.size()) {
            out += std::to_string(frames[i]) + "-" + std::to_string(frames[j]);
            if (step > 1) out += "x" + std::to_string(step);
            i = j + 1;
        } else {
            out += std::to_string(frames[i]);
            i = i + 1;
        }
    }
    return out;
}

}  // namespace snowfx
