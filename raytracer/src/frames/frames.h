// Frame lists and output file patterns: the command-line contract render
// farms drive (OpenCue/Nuke frame specs; Blender-style '#' padding).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx {

struct FrameSpecError : std::invalid_argument { using std::invalid_argument::invalid_argument; };

// "N", "A-B", "A-BxS", and comma lists of those; negative frames allowed
// ("-5--1"). Returns frames in the order given, duplicates removed.
// ':' is rejected with an explanation (interleave in OpenCue, step in
// Deadline Cloud: ambiguous). Throws FrameSpecError.
std::vector<int> parse_frame_spec(const std::string& spec);

// Keeps the frames inside [first, last] (farms may pass chunks past the end).
std::vector<int> clamp_frames(const std::vector<int>& frames, int first, int last);

// Replaces the last run of '#' with the zero-padded frame (width = run
// length; "####" -> 0012); without '#', inserts "_####" before the extension
// when `multi_frame` is true. Negative frames keep their sign.
std::string expand_output_pattern(const std::string& pattern, int frame, bool multi_frame);

}  // namespace snowfx

namespace snowfx {

// The shortest spec of `frames` in the grammar above: runs with a constant
// step become "A-B" or "A-BxS", the rest single frames ("1-10x3,20-22,40").
// parse_frame_spec(format_frame_spec(f)) == f for any list without duplicates.
std::string format_frame_spec(const std::vector<int>& frames);

}  // namespace snowfx
