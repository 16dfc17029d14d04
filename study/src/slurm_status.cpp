// The scheduler's view of a study's cases for `delam study status`: which array task last ran
// each case (STUDY_DIR/slurm/jobs.tsv, written by submit.sh) and what Slurm says of it.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "delam/common/process.hpp"
#include "delam/study/slurm.hpp"

namespace delam::study {
namespace fs = std::filesystem;

namespace {

bool all_digits(const std::string& s) {
  return !s.empty() && s.size() < 19 && s.find_first_not_of("0123456789") == std::string::npos;
}

/// Case index -> the array job that last included it. Lines "JOB<TAB>I,J,K-L"; anything else
/// (a hand-edited or truncated line) is skipped: this is a display, never acted on.
std::map<std::size_t, std::string> last_submission(const fs::path& jobs_tsv, std::size_t cases) {
  std::map<std::size_t, std::string> job_of;
  std::ifstream in(jobs_tsv);
  std::string line;
  for (int lines = 0; lines < 100000 && std::getline(in, line); ++lines) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    const std::string job = line.substr(0, tab);
    if (!all_digits(job)) continue;
    std::stringstream list(line.substr(tab + 1));
    std::string item;
    while (std::getline(list, item, ',')) {
      const auto dash = item.find('-');
      const std::string a = item.substr(0, dash);
      const std::string b = dash == std::string::npos ? a : item.substr(dash + 1);
      if (!all_digits(a) || !all_digits(b)) continue;
      for (std::size_t i = std::stoull(a); i <= std::stoull(b) && i < cases; ++i) job_of[i] = job;
    }
  }
  return job_of;
}

/// "JOB_INDEX" -> squeue's state (PENDING, RUNNING, TIMEOUT, CANCELLED, COMPLETED, FAILED...),
/// for the jobs Slurm still knows (finished ones for MinJobAge). Empty without squeue.
std::map<std::string, std::string> squeue_states(const std::vector<std::string>& jobs) {
  std::map<std::string, std::string> state;
  if (jobs.empty() || !find_executable("squeue")) return state;
  std::string list;
  for (const std::string& j : jobs) list += (list.empty() ? "" : ",") + j;
  try {
    // -r: one line per array task, also for pending ones; -t all: finished jobs too.
    run_process({"squeue", "-h", "-r", "-t", "all", "-j", list, "-o", "%i|%T"}, {},
                [&](std::string_view line) {
                  const auto bar = line.find('|');
                  if (bar != std::string_view::npos)
                    state[std::string(line.substr(0, bar))] = std::string(line.substr(bar + 1));
                });
  } catch (const std::exception&) {
  }
  return state;
}

/// What slurmstepd wrote into a task's output when it ended the task: TIMEOUT ("CANCELLED AT
/// ... DUE TO TIME LIMIT"), CANCELLED, or "" (the output ends otherwise or does not exist).
std::string ended_by_slurm(const fs::path& out) {
  std::ifstream in(out);
  std::string line, state;
  for (int lines = 0; lines < 1000000 && std::getline(in, line); ++lines)
    if (line.find("*** JOB ") != std::string::npos && line.find(" CANCELLED AT ") != line.npos)
      state = line.find("DUE TO TIME LIMIT") != line.npos ? "TIMEOUT" : "CANCELLED";
  return state;
}

}  // namespace

std::vector<std::string> scheduler_states(const fs::path& study_dir, std::size_t cases) {
  std::vector<std::string> out(cases);
  const auto job_of = last_submission(study_dir / "slurm" / "jobs.tsv", cases);
  if (job_of.empty()) return out;
  std::vector<std::string> jobs;
  for (const auto& [i, job] : job_of)
    if (std::find(jobs.begin(), jobs.end(), job) == jobs.end()) jobs.push_back(job);
  const auto queue = squeue_states(jobs);
  for (const auto& [i, job] : job_of) {
    const std::string task = fmt::format("{}_{}", job, i);
    std::string state;
    if (auto it = queue.find(task); it != queue.end()) state = it->second;
    // Without slurmdbd, sacct knows nothing and squeue forgets a job MinJobAge after it ended:
    // then the task's own output file says whether Slurm ended it.
    if (state.empty() || state == "COMPLETING")
      if (std::string s = ended_by_slurm(study_dir / "slurm" / fmt::format("case-{}.out", task));
          !s.empty())
        state = s;
    out[i] = fmt::format("{} (job {})", state.empty() ? "ENDED" : state, task);
  }
  return out;
}

}  // namespace delam::study
