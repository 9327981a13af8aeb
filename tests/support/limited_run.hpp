// Running the real `omnitraj` program under resource limits and measuring what one run cost:
// wall time and peak memory (ru_maxrss from wait4), so a test can hold a command to a budget.
// The program is started by fork/exec, without a shell, with optional limits on its address
// space (a run that would need more fails instead of swapping the machine) and on the size of
// the files it writes (a stand-in for a full disk: writes past it fail with EFBIG).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj::testing {

struct RunLimits {
  std::size_t address_space_bytes = 0;  // RLIMIT_AS; 0 = unlimited
  std::size_t file_size_bytes = 0;      // RLIMIT_FSIZE (SIGXFSZ ignored); 0 = unlimited
  double timeout_s = 60.0;              // killed (SIGKILL) after this long
};

struct LimitedRun {
  int exit_code = -1;     // -1 when it did not exit normally
  int signal = 0;         // the signal that ended it, if any
  bool timed_out = false;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // user + system: what the run cost whatever else the machine runs
  double peak_rss_mb = 0.0;
  std::string out, err;
};

// Runs omnitraj with `args`; stdout and stderr go to files in `dir`.
inline LimitedRun run_limited(const TempDir& dir, const std::vector<std::string>& args,
                              const RunLimits& limits = {}) {
  const std::string binary = omnitraj_binary();
  const std::string out = dir.file("limited-stdout.txt"), err = dir.file("limited-stderr.txt");
  // Everything the child needs is prepared before fork: it only calls async-signal-safe code.
  std::vector<std::string> storage{binary};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
    if (limits.address_space_bytes > 0) {
      const rlimit r{limits.address_space_bytes, limits.address_space_bytes};
      if (::setrlimit(RLIMIT_AS, &r) != 0) ::_exit(126);
    }
    if (limits.file_size_bytes > 0) {
      ::signal(SIGXFSZ, SIG_IGN);  // kept across exec: a write past the limit fails (EFBIG)
      const rlimit r{limits.file_size_bytes, limits.file_size_bytes};
      if (::setrlimit(RLIMIT_FSIZE, &r) != 0) ::_exit(126);
    }
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }

  LimitedRun run;
  int status = 0;
  rusage usage{};
  while (true) {
    const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (done < 0) throw std::runtime_error("wait4 failed");
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > limits.timeout_s && !run.timed_out) {
      run.timed_out = true;
      ::kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  run.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) run.signal = WTERMSIG(status);
  run.out = slurp(out);
  run.err = slurp(err);
  return run;
}

}  // namespace omnitraj::testing
