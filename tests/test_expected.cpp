// Expected<T>: reaching the value of an error aborts with the error's message (every build type).
#include <gnep/common.hpp>

#include <catch2/catch.hpp>

#include <csignal>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

using namespace gnep;

namespace {

// Runs f in a child process; returns its stderr, and whether it died of SIGABRT.
template <class F>
std::string run_child(F f, bool* aborted) {
  int fds[2];
  REQUIRE(pipe(fds) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    f();
    _exit(0);  // reached only if f returned
  }
  close(fds[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  *aborted = WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT;
  return out;
}

Expected<int> failing() { return make_error(Errc::kOutOfRange, "agents[1].initial.v: must be >= 0"); }

}  // namespace

TEST_CASE("accessing a failed Expected aborts with its message", "[common][expected]") {
  for (int how = 0; how < 4; ++how) {
    bool aborted = false;
    const std::string err = run_child(
        [how] {
          Expected<int> e = failing();
          volatile int sink = 0;
          if (how == 0) sink = e.value();
          if (how == 1) sink = *e;
          if (how == 2) sink = static_cast<const Expected<int>&>(e).value();
          if (how == 3) sink = std::move(e).value();
          (void)sink;
        },
        &aborted);
    CAPTURE(how, err);
    CHECK(aborted);
    CHECK(err.find("agents[1].initial.v: must be >= 0") != std::string::npos);
  }
  // And a value is reached as usual.
  Expected<int> ok = 42;
  REQUIRE(ok.ok());
  CHECK(*ok == 42);
  CHECK(ok.value() == 42);
}
