// What `scontrol show job JOBID` says about a job array (accounting is often
// off, so not sacct): one record per started task (JobState, ExitCode
// "status:signal", RunTime, NodeList) and one record for the tasks still
// pending (ArrayTaskId "1,4,7" or "4-10:3"). Tasks cancelled before they
// started leave no record; the job's comment "snowfx-array=SPEC" (written by
// farm submit) tells which tasks to expect, so they show as MISSING.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace snowfx::farm {

using Record = std::map<std::string, std::string>;

// Records of scontrol's text output (separated by blank lines).
std::vector<Record> parse_scontrol(const std::string& text);

// Slurm's array index syntax: "1,4,7", "4-10:3", "0-99%4" (throttle ignored).
std::vector<int> parse_array_indices(const std::string& spec);

struct TaskStatus {
    int task = 0;
    std::string state;        // PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, TIMEOUT, ..., MISSING
    int exit_status = 0, signal = 0;
    std::string run_time, node, reason;
};

struct JobStatus {
    std::string job_id, name;
    std::vector<TaskStatus> tasks;   // by task id
    std::map<std::string, int> counts;
    bool finished() const;           // no task pending or running
    bool any_failed() const;         // a task that ended other than COMPLETED
};

JobStatus summarise(const std::string& job_id, const std::vector<Record>& records);

// Human summary: one line of counts, then one line per task.
std::string status_text(const JobStatus& status);

}  // namespace snowfx::farm
