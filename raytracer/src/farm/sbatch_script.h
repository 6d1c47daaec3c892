// A Slurm job array that renders a frame list in chunks (docs/farm.md).
//
// A contiguous frame range A-B(xS) inside Slurm's array index range becomes
// `--array=A-B:K` with K = chunk * S: the task id is the first frame of its
// chunk and the task computes its last frame from SLURM_ARRAY_TASK_STEP.
// Any other list (several ranges, frames past the index limit, negative
// frames) becomes `--array=0-(n-1)` with the chunks' frame specs written
// into the script, indexed by SLURM_ARRAY_TASK_ID. Either way every task runs
//   snowfx render SCENE --frames CHUNK --skip-existing --resume --checkpoint N ...
// so a resubmitted job renders only the frames that are missing, and a
// killed or requeued task continues its interrupted frame from the
// checkpoint NAME.partial.exr it wrote at most N seconds before.
#pragma once

#include <string>
#include <vector>

namespace snowfx::farm {

struct ArrayPlan {
    std::string array;                    // the --array value
    bool contiguous = false;              // task id = first frame of its chunk
    int first = 0, last = 0, frame_step = 1, chunk = 1;
    std::vector<int> task_ids;
    std::vector<std::string> chunk_specs; // frame spec per task, in task order
};

// `frames` as given (after clamping to the scene); chunk >= 1. Slurm's
// default MaxArraySize is 1001, so task ids must stay <= 1000.
ArrayPlan plan_array(const std::vector<int>& frames, int chunk, int max_array_index = 1000);

struct JobOptions {
    std::string job_name = "snowfx";
    std::string snowfx;                   // absolute path of the snowfx executable
    std::string scene;
    std::vector<std::string> render_args; // extra: -o PATTERN, --spp N, -D k=v ...
    std::string workdir;                  // --chdir (relative paths resolve as at submit)
    std::string log_dir;                  // task logs: LOG_DIR/NAME-%A_%a.log
    std::string partition;                // "" = the cluster default
    int cpus_per_task = 0;                // 0 = not requested
    std::string time_limit;               // "" = none, else Slurm syntax "01:00:00"
    std::string frames_description;       // for the comment at the top
    int checkpoint_seconds = 60;          // --checkpoint for every render; 0: only SIGTERM flushes
};

// The complete sbatch script. Every value is checked before it is written
// (check_job_options): a newline in a #SBATCH value would start a new line
// of the script (a command, or directives that override ours) and a quote
// would end the value early. Throws std::invalid_argument naming the option.
std::string sbatch_script(const ArrayPlan& plan, const JobOptions& options);

// job_name: letters, digits, '.', '_', '-' (at most 200); partition: the
// same and ','; time_limit: Slurm's digits, ':' and '-' (or "infinite");
// workdir, log_dir: no control character, '"', '\\' or '%' (Slurm's
// filename patterns). Throws std::invalid_argument "--job-name: ...".
void check_job_options(const JobOptions& options);

// `s` made a valid job name (other characters become '_'), e.g. from a file name.
std::string job_name_from(const std::string& s);

// `s` quoted for bash: single quotes, or $'...' with \xHH escapes when it
// holds a control character (so a newline in a path stays on its line).
std::string shell_quote(const std::string& s);

}  // namespace snowfx::farm
