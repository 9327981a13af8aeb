// Runs jobs in forked child processes, a few at a time, so that a crash or a hang of one job
// is observed (and counted) instead of taking the caller down: each job's text result comes
// back through a pipe; a child that outlives its deadline is killed (SIGKILL).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace omnitraj::cli {

struct IsolatedOutcome {
  enum class Kind { finished, crashed, hung, cancelled };
  Kind kind = Kind::crashed;
  std::string output;  // what the job returned (finished only)
  int exit_code = -1;  // of the child when it exited
  int signal = 0;      // that ended it, when one did
  double wall_s = 0.0;
  std::string describe() const;  // "finished", "crashed (signal 11: Segmentation fault)", ...
};

// Runs every job, at most `parallel` at once, each in its own child; returns the outcomes in
// the jobs' order whatever the scheduling. A job that takes longer than `timeout_s` (wall
// time) is killed and reported as hung; one that dies by a signal, exits non-zero or returns
// nothing is reported as crashed. The child's standard output goes to /dev/null.
// `on_done(index, outcome)` is called as each job ends, in the parent. Once `stop()` returns
// true (checked every 20 ms), no job is started, the running ones are killed, and every job
// without an outcome is reported as cancelled (on_done is not called for those).
std::vector<IsolatedOutcome> run_isolated(
    const std::vector<std::function<std::string()>>& jobs, int parallel, double timeout_s,
    const std::function<void(int, const IsolatedOutcome&)>& on_done = {},
    const std::function<bool()>& stop = {});

}  // namespace omnitraj::cli
