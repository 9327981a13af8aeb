#include "app/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace omnitraj::cli {
namespace {

// Lock-free so that the handler may touch it (async-signal-safe).
std::atomic<int> signals_seen{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int signal) {
  if (signals_seen.fetch_add(1) >= 1) {
    // The second one: back to the default action, delivered again now.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

}  // namespace

void install_interrupt_handler() {
  signals_seen.store(0);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() { return signals_seen.load() > 0; }

std::function<bool(const IterationInfo&)> stop_on_interrupt(
    std::function<bool(const IterationInfo&)> inner) {
  return [inner = std::move(inner)](const IterationInfo& info) {
    const bool keep_going = inner ? inner(info) : true;
    return keep_going && !interrupted();
  };
}

}  // namespace omnitraj::cli
