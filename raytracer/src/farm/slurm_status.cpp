#include "farm/slurm_status.h"

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>

namespace snowfx::farm {

std::vector<Record> parse_scontrol(const std::string& text) {
    std::vector<Record> out;
    Record cur;
    std::istringstream in(text);
    std::string line;
    auto flush = [&] {
        if (!cur.empty()) out.push_back(std::move(cur));
        cur.clear();
    };
    while (std::getline(in, line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) {
            flush();
            continue;
        }
        std::istringstream words(line);
        std::string w;
        while (words >> w) {
            const size_t eq = w.find('=');
            if (eq == std::string::npos || eq == 0) continue;  // a value with blanks: ignore the tail
            // A new JobId= starts a record even without a blank line.
            if (w.compare(0, eq, "JobId") == 0 && cur.count("JobId")) flush();
            cur[w.substr(0, eq)] = w.substr(eq + 1);
        }
    }
    flush();
    return out;
}

std::vector<int> parse_array_indices(const std::string& spec_in) {
    std::string spec = spec_in.substr(0, spec_in.find('%'));
    std::vector<int> out;
    std::istringstream in(spec);
    std::string item;
    while (std::getline(in, item, ',')) {
        if (item.empty()) continue;
        int a = 0, b = 0, step = 1;
        char dash = 0, colon = 0;
        std::istringstream one(item);
        if (!(one >> a)) throw std::invalid_argument("bad array index list \"" + spec_in + "\"");
        b = a;
        if (one >> dash) {
            if (dash != '-' || !(one >> b)) throw std::invalid_argument("bad array index list \"" + spec_in + "\"");
            if (one >> colon) {
                if (colon != ':' || !(one >> step) || step < 1)
                    throw std::invalid_argument("bad array index list \"" + spec_in + "\"");
            }
        }
        for (int i = a; i <= b; i += step) out.push_back(i);
    }
    return out;
}

namespace {

bool active(const std::string& s) {
    return s == "PENDING" || s == "RUNNING" || s == "CONFIGURING" || s == "COMPLETING" || s == "REQUEUED" ||
           s == "SUSPENDED" || s == "RESIZING" || s == "SIGNALING" || s == "STAGE_OUT";
}

std::string get(const Record& r, const std::string& k) {
    auto it = r.find(k);
    return it == r.end() ? std::string() : it->second;
}

}  // namespace

bool JobStatus::finished() const {
    for (const auto& t : tasks)
        if (active(t.state)) return false;
    return true;
}

bool JobStatus::any_failed() const {
    for (const auto& t : tasks)
        if (!active(t.state) && t.state != "COMPLETED") return true;
    return false;
}

JobStatus summarise(const std::string& job_id, const std::vector<Record>& records) {
    JobStatus js;
    js.job_id = job_id;
    std::map<int, TaskStatus> by_id;
    std::set<int> expected;
    for (const Record& r : records) {
        if (js.name.empty()) js.name = get(r, "JobName");
        const std::string comment = get(r, "Comment");
        if (comment.rfind("snowfx-array=", 0) == 0)
            for (int i : parse_array_indices(comment.substr(13))) expected.insert(i);
        const std::string ids = get(r, "ArrayTaskId");
        std::vector<int> tasks = ids.empty() ? std::vector<int>{0} : parse_array_indices(ids);
        for (int id : tasks) {
            TaskStatus t;
            t.task = id;
            t.state = get(r, "JobState");
            const std::string ec = get(r, "ExitCode");
            const size_t colon = ec.find(':');
            if (!ec.empty()) {
                t.exit_status = std::atoi(ec.substr(0, colon).c_str());
                if (colon != std::string::npos) t.signal = std::atoi(ec.substr(colon + 1).c_str());
            }
            t.run_time = get(r, "RunTime");
            t.node = get(r, "NodeList");
            t.reason = get(r, "Reason");
            by_id[id] = t;
        }
    }
    for (int id : expected)
        if (!by_id.count(id)) {
            TaskStatus t;
            t.task = id;
            t.state = "MISSING";
            t.reason = "no record: cancelled before it started, or purged by slurmctld";
            by_id[id] = t;
        }
    for (auto& [id, t] : by_id) {
        js.counts[t.state]++;
        js.tasks.push_back(t);
    }
    return js;
}

std::string status_text(const JobStatus& js) {
    std::string s = "job " + js.job_id + (js.name.empty() ? "" : " (" + js.name + ")") + ": " +
                    std::to_string(js.tasks.size()) + " task(s):";
    bool first = true;
    for (const auto& [state, n] : js.counts) {
        s += (first ? " " : ", ") + std::to_string(n) + " " + state;
        first = false;
    }
    s += js.any_failed() ? "  <- FAILED" : js.finished() ? "  (done)" : "  (in progress)";
    s += "\n";
    for (const auto& t : js.tasks) {
        char line[256];
        std::string code = t.signal ? "signal " + std::to_string(t.signal) : "exit " + std::to_string(t.exit_status);
        std::snprintf(line, sizeof line, "  task %-6d %-11s %-10s %-10s %s%s\n", t.task, t.state.c_str(), code.c_str(),
                      t.run_time.c_str(), t.node.c_str(),
                      (t.state != "COMPLETED" && t.state != "RUNNING" && !t.reason.empty() && t.reason != "None")
                          ? ("  (" + t.reason + ")").c_str()
                          : "");
        s += line;
    }
    return s;
}

}  // namespace snowfx::farm
