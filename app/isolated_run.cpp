#include "app/isolated_run.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>

#include <fmt/format.h>

namespace omnitraj::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  int index = -1;
  pid_t pid = -1;
  int fd = -1;  // read end of the result pipe; -1 once it reached end of file
  Clock::time_point start;
  std::string output;
  bool killed = false;
};

// In the child: run the job, write its result, leave without running the parent's atexit
// handlers or destructors (they belong to the parent's copy of the state).
[[noreturn]] void child_main(const std::function<std::string()>& job, int fd) {
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, STDOUT_FILENO);
  int code = 0;
  std::string text;
  try {
    text = job();
  } catch (const std::exception& e) {
    text.clear();
    const std::string msg = std::string("uncaught exception: ") + e.what() + "\n";
    (void)!::write(STDERR_FILENO, msg.data(), msg.size());
    code = 3;
  }
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    p += n, left -= static_cast<std::size_t>(n);
  }
  ::close(fd);
  ::_exit(code);
}

}  // namespace

std::string IsolatedOutcome::describe() const {
  switch (kind) {
    case Kind::finished: return "finished";
    case Kind::hung: return fmt::format("hung (killed after {:.1f} s)", wall_s);
    case Kind::cancelled: return "cancelled";
    case Kind::crashed:
      if (signal) return fmt::format("crashed (signal {}: {})", signal, ::strsignal(signal));
      return fmt::format("crashed (exit status {}, {} bytes of result)", exit_code, output.size());
  }
  return "?";
}

std::vector<IsolatedOutcome> run_isolated(
    const std::vector<std::function<std::string()>>& jobs, int parallel, double timeout_s,
    const std::function<void(int, const IsolatedOutcome&)>& on_done,
    const std::function<bool()>& stop) {
  std::vector<IsolatedOutcome> out(jobs.size());
  for (IsolatedOutcome& o : out) o.kind = IsolatedOutcome::Kind::cancelled;
  std::vector<Child> running;
  std::size_t next = 0;
  parallel = std::max(1, parallel);
  std::fflush(nullptr);  // nothing buffered may be written twice by the children
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
      Child c;
      c.index = static_cast<int>(next);
      c.start = Clock::now();
      c.pid = ::fork();
      if (c.pid < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
      if (c.pid == 0) {
        ::close(fds[0]);
        child_main(jobs[next], fds[1]);
      }
      ::close(fds[1]);
      c.fd = fds[0];
      running.push_back(std::move(c));
      ++next;
    }
    // Read what is there (a child blocks when its pipe is full), at most 20 ms of waiting.
    std::vector<pollfd> polls;
    for (const Child& c : running)
      if (c.fd >= 0) polls.push_back({c.fd, POLLIN, 0});
    if (!polls.empty()) ::poll(polls.data(), polls.size(), 20);
    else ::usleep(20000);
    // Checked before any child is reaped: a child that died of the same Ctrl-C is cancelled,
    // not crashed.
    if (stop && stop()) {
      for (Child& c : running) {
        ::kill(c.pid, SIGKILL);
        int status = 0;
        while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
        }
        if (c.fd >= 0) ::close(c.fd);
      }
      return out;
    }
    for (std::size_t i = 0; i < running.size();) {
      Child& c = running[i];
      if (c.fd >= 0) {
        char buffer[4096];
        for (;;) {
          pollfd one{c.fd, POLLIN, 0};
          if (::poll(&one, 1, 0) <= 0) break;
          const ssize_t n = ::read(c.fd, buffer, sizeof buffer);
          if (n > 0) {
            c.output.append(buffer, static_cast<std::size_t>(n));
            continue;
          }
          if (n < 0 && errno == EINTR) continue;
          ::close(c.fd);  // end of file (or an error): the child is done writing
          c.fd = -1;
          break;
        }
      }
      const double wall = std::chrono::duration<double>(Clock::now() - c.start).count();
      if (!c.killed && wall > timeout_s) {
        ::kill(c.pid, SIGKILL);
        c.killed = true;
      }
      if (c.fd >= 0 && !c.killed) {
        ++i;  // still writing (or working): its result is complete at end of file only
        continue;
      }
      int status = 0;
      const pid_t done = ::waitpid(c.pid, &status, c.killed ? 0 : WNOHANG);
      if (done == 0) {
        ++i;  // closed the pipe, not yet exited
        continue;
      }
      if (c.fd >= 0) ::close(c.fd);
      IsolatedOutcome& o = out[c.index];
      o.wall_s = wall;
      o.output = std::move(c.output);
      if (c.killed) {
        o.kind = IsolatedOutcome::Kind::hung;
      } else if (done < 0) {
        o.kind = IsolatedOutcome::Kind::crashed;  // lost the child (cannot happen in practice)
      } else if (WIFSIGNALED(status)) {
        o.kind = IsolatedOutcome::Kind::crashed;
        o.signal = WTERMSIG(status);
      } else {
        o.exit_code = WEXITSTATUS(status);
        o.kind = o.exit_code == 0 && !o.output.empty() ? IsolatedOutcome::Kind::finished
                                                        : IsolatedOutcome::Kind::crashed;
      }
      if (on_done) on_done(c.index, o);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  return out;
}

}  // namespace omnitraj::cli
