// gnep-lcmd: the LCM planning daemon. See `gnep-lcmd --help` and docs/lcm.md.
#include "config.hpp"
#include "daemon.hpp"

#include <sys/mman.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Touches this much of the calling thread's stack so that no later call faults a page in [bytes].
constexpr std::size_t kStackPrefault = 512 * 1024;
__attribute__((noinline)) unsigned prefault_stack() {
  volatile unsigned char pages[kStackPrefault];
  unsigned sum = 0;
  for (std::size_t i = 0; i < kStackPrefault; i += 4096) pages[i] = static_cast<unsigned char>(i);
  for (std::size_t i = 0; i < kStackPrefault; i += 4096) sum += pages[i];
  return sum;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace gnep::lcmd;
  DaemonConfig config;
  std::string message;
  const int rc = parse_daemon_config(argc, argv, config, message);
  if (rc != 0) {
    std::fputs(message.c_str(), rc == 1 ? stdout : stderr);
    if (rc == 1) std::fputc('\n', stdout);
    return rc == 1 ? 0 : rc;
  }
  if (!finalize_daemon_config(config, message)) {
    std::fprintf(stderr, "gnep-lcmd: %s\n", message.c_str());
    return 2;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  if (config.lock_memory) {
    // Every page mapped now and later stays resident (the planner thread's stack is populated
    // when it is created); the LCM thread (this one) touches its stack ahead of use.
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      std::fprintf(stderr, "gnep-lcmd: --lock-memory: mlockall failed: %s\n", std::strerror(errno));
      return 1;
    }
    (void)prefault_stack();
  }
  std::string error;
  std::unique_ptr<Daemon> daemon = Daemon::create(config, &error);
  if (!daemon) {
    std::fprintf(stderr, "gnep-lcmd: %s\n", error.c_str());
    return 1;
  }
  std::fprintf(stderr, "gnep-lcmd: listening on %s (solver %s, %d conflicting routes, deadline %.0f ms)\n",
               config.object_list_channel.c_str(), daemon->planner().solver_name(),
               daemon->planner().num_routes(), config.deadline_ms);
  daemon->run(g_stop);
  std::fprintf(stderr, "gnep-lcmd: stopped: %s\n", daemon->summary().c_str());
  return 0;
}
