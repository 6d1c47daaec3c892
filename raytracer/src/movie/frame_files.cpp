// Which frames of a '#' pattern exist on disk.
#include "frames/frames.h"
#include "movie/movie.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace snowfx::movie {

std::vector<int> find_frames(const std::string& pattern) {
    namespace fs = std::filesystem;
    const size_t run_end = pattern.rfind('#');
    const size_t slash = pattern.find_last_of('/');
    if (run_end == std::string::npos || (slash != std::string::npos && run_end < slash))
        throw MovieError(MovieError::Input, pattern + ": expected a '#' run for the frame number in the file name");
    size_t run_start = run_end;
    while (run_start > 0 && pattern[run_start - 1] == '#') --run_start;
    const size_t width = run_end - run_start + 1;
    const std::string dir = slash == std::string::npos ? "." : pattern.substr(0, slash + 1);
    const size_t name_start = slash == std::string::npos ? 0 : slash + 1;
    const std::string prefix = pattern.substr(name_start, run_start - name_start);
    const std::string suffix = pattern.substr(run_end + 1);
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw MovieError(MovieError::Input, pattern + ": folder " + dir + " does not exist");
    std::vector<int> frames;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.size() < prefix.size() + width + suffix.size()) continue;
        if (name.compare(0, prefix.size(), prefix) != 0) continue;
        if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
        const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
        const bool negative = !digits.empty() && digits[0] == '-';
        const std::string d = negative ? digits.substr(1) : digits;
        if (d.size() < width || d.size() > 9 || !std::all_of(d.begin(), d.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
            continue;
        const int frame = negative ? -std::stoi(d) : std::stoi(d);
        // Only the spelling the renderer writes (no extra leading zeros).
        if (expand_output_pattern(prefix + std::string(width, '#') + suffix, frame, true) != name) continue;
        frames.push_back(frame);
    }
    if (ec) throw MovieError(MovieError::Input, pattern + ": cannot list " + dir + ": " + ec.message());
    std::sort(frames.begin(), frames.end());
    return frames;
}

std::vector<int> missing_frames(const std::string& pattern, const std::vector<int>& wanted) {
    std::vector<int> missing;
    std::error_code ec;
    for (int f : wanted)
        if (!std::filesystem::is_regular_file(expand_output_pattern(pattern, f, true), ec)) missing.push_back(f);
    return missing;
}

}  // namespace snowfx::movie
