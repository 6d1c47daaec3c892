#include "farm/sbatch_script.h"

#include "frames/frames.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace snowfx::farm {

ArrayPlan plan_array(const std::vector<int>& frames, int chunk, int max_array_index) {
    if (frames.empty()) throw std::invalid_argument("no frames to render");
    if (chunk < 1) throw std::invalid_argument("chunk must be at least 1");
    ArrayPlan p;
    p.chunk = chunk;
    p.first = frames.front();
    p.last = frames.back();
    // Contiguous: ascending with one constant step.
    bool constant = true;
    const int step = frames.size() > 1 ? frames[1] - frames[0] : 1;
    for (size_t i = 1; i < frames.size() && constant; ++i) constant = frames[i] - frames[i - 1] == step;
    p.contiguous = constant && step >= 1 && p.first >= 0 && p.last <= max_array_index;
    if (p.contiguous) {
        p.frame_step = step;
        const long long k = (long long)chunk * step;
        p.array = std::to_string(p.first) + "-" + std::to_string(p.last) + (k > 1 ? ":" + std::to_string(k) : "");
        for (long long id = p.first; id <= p.last; id += k) {
            const long long end = std::min<long long>(id + (long long)(chunk - 1) * step, p.last);
            p.task_ids.push_back(int(id));
            std::string spec = std::to_string(id);
            if (end > id) spec += "-" + std::to_string(end) + (step > 1 ? "x" + std::to_string(step) : "");
            p.chunk_specs.push_back(spec);
        }
        return p;
    }
    for (size_t i = 0; i < frames.size(); i += chunk) {
        std::vector<int> part(frames.begin() + i, frames.begin() + std::min(frames.size(), i + chunk));
        p.task_ids.push_back(int(p.task_ids.size()));
        p.chunk_specs.push_back(format_frame_spec(part));
    }
    if (p.task_ids.size() - 1 > size_t(max_array_index))
        throw std::invalid_argument(std::to_string(p.task_ids.size()) + " chunks exceed Slurm's array size limit (" +
                                    std::to_string(max_array_index + 1) + "): use a larger --chunk");
    p.array = p.task_ids.size() == 1 ? "0" : "0-" + std::to_string(p.task_ids.size() - 1);
    return p;
}

std::string shell_quote(const std::string& s) {
    bool control = false;
    for (char c : s) control = control || static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    if (control) {  // $'...': every byte on this line of the script (a newline would start a new one)
        std::string q = "$'";
        for (char c : s) {
            const unsigned char u = static_cast<unsigned char>(c);
            if (c == '\\' || c == '\'') q += std::string("\\") + c;
            else if (u < 0x20 || u == 0x7f) {
                char b[8];
                std::snprintf(b, sizeof b, "\\x%02x", unsigned(u));
                q += b;
            } else q += c;
        }
        return q + "'";
    }
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

namespace {

bool only(const std::string& s, const char* extra) {
    for (char c : s)
        if (!std::isalnum(static_cast<unsigned char>(c)) && !std::strchr(extra, c)) return false;
    return true;
}

bool has_control_or_quote(const std::string& s) {
    for (char c : s)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f || c == '"' || c == '\\') return true;
    return false;
}

// #SBATCH values: quoted only when needed (sbatch splits on blanks). The
// check is repeated here so no caller can write a second line by mistake.
std::string directive(const std::string& option, const std::string& value) {
    if (has_control_or_quote(value))
        throw std::invalid_argument("#SBATCH --" + option + ": the value has a control character, '\"' or '\\'");
    const bool plain = value.find_first_of(" \t'") == std::string::npos;
    return "#SBATCH --" + option + "=" + (plain ? value : "\"" + value + "\"") + "\n";
}

std::string printable(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", unsigned(static_cast<unsigned char>(c)));
            out += b;
        } else {
            out += c;
        }
    }
    return out;
}

}  // namespace

void check_job_options(const JobOptions& o) {
    auto bad = [](const std::string& option, const std::string& value, const std::string& expected) {
        throw std::invalid_argument(option + ": expected " + expected + ", got \"" + printable(value) + "\"");
    };
    if (o.job_name.empty() || o.job_name.size() > 200 || !only(o.job_name, "._-"))
        bad("--job-name", o.job_name, "letters, digits, '.', '_' or '-' (at most 200)");
    if (!o.partition.empty() && !only(o.partition, "._-,"))
        bad("--partition", o.partition, "a partition name (letters, digits, '.', '_', '-'; ',' between several)");
    if (!o.time_limit.empty() && o.time_limit != "infinite" && o.time_limit != "UNLIMITED" &&
        !only(o.time_limit, ":-"))
        bad("--time", o.time_limit, "a Slurm time limit such as 90, 01:30:00 or 1-12:00:00");
    for (const auto& [option, value] : {std::pair<const char*, const std::string&>{"--log-dir", o.log_dir},
                                        {"the working folder", o.workdir}})
        if (has_control_or_quote(value) || value.find('%') != std::string::npos)
            bad(option, value, "a folder without control characters, '\"', '\\' or '%'");
}

std::string job_name_from(const std::string& s) {
    std::string out;
    for (char c : s.substr(0, 200)) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
    return out.empty() ? "snowfx" : out;
}

std::string sbatch_script(const ArrayPlan& p, const JobOptions& o) {
    check_job_options(o);
    std::string s = "#!/bin/bash\n";
    s += directive("job-name", o.job_name);
    s += directive("array", p.array);
    s += directive("comment", "snowfx-array=" + p.array);
    if (!o.workdir.empty()) s += directive("chdir", o.workdir);
    if (!o.log_dir.empty()) s += directive("output", o.log_dir + "/" + o.job_name + "-%A_%a.log");
    if (!o.partition.empty()) s += directive("partition", o.partition);
    if (o.cpus_per_task > 0) s += directive("cpus-per-task", std::to_string(o.cpus_per_task));
    if (!o.time_limit.empty()) s += directive("time", o.time_limit);
    s += "#\n# Written by `snowfx farm submit` (see docs/farm.md).\n";
    s += "# Frames " + o.frames_description + " in chunks of " + std::to_string(p.chunk) + ": " +
         std::to_string(p.task_ids.size()) + " array task(s). Each renders its chunk with --skip-existing,\n"
         "# so resubmitting this script renders only the frames still missing; --resume continues a frame\n"
         "# a killed or requeued task left in NAME.partial.exr (its checkpoint).\n";
    s += "set -u\n";
    if (p.contiguous) {
        s += "# The task id is the first frame of the chunk; Slurm's step is chunk x frame step.\n";
        s += "first=$SLURM_ARRAY_TASK_ID\n";
        s += "step=${SLURM_ARRAY_TASK_STEP:-" + std::to_string(p.chunk * p.frame_step) + "}\n";
        s += "last=$(( first + step - " + std::to_string(p.frame_step) + " ))\n";
        s += "(( last > " + std::to_string(p.last) + " )) && last=" + std::to_string(p.last) + "\n";
        s += "frames=\"${first}-${last}" + (p.frame_step > 1 ? "x" + std::to_string(p.frame_step) : std::string()) +
             "\"\n";
    } else {
        s += "chunks=(";
        for (const auto& c : p.chunk_specs) s += " " + shell_quote(c);
        s += " )\n";
        s += "frames=\"${chunks[$SLURM_ARRAY_TASK_ID]}\"\n";
    }
    s += "echo \"snowfx farm: task $SLURM_ARRAY_TASK_ID of job ${SLURM_ARRAY_JOB_ID:-?} renders frames $frames on "
         "$(hostname)\" >&2\n";
    // exec: scancel's SIGTERM reaches snowfx itself, which flushes the partial
    // frame and exits 143; the task's exit code is snowfx's.
    s += "exec " + shell_quote(o.snowfx) + " render " + shell_quote(o.scene) +
         " --frames \"$frames\" --skip-existing --resume --progress line";
    if (o.checkpoint_seconds > 0) s += " --checkpoint " + std::to_string(o.checkpoint_seconds);
    for (const auto& a : o.render_args) s += " " + shell_quote(a);
    s += "\n";
    return s;
}

}  // namespace snowfx::farm
