#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <sarpd/common/child_process_call.hpp>
#include <sarpd/common/error.hpp>

namespace sarpd {
namespace {

// The first byte the child writes to the pipe: what the work did. A message follows kThrewByte.
constexpr char kReturnedByte = 'R';
constexpr char kThrewByte = 'T';

void writeAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone or the pipe broke: nothing left to tell
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// The child: default fatal-signal handling (so that it dies of the signal, rather than running
// a sanitizer's or libFuzzer's report of the caller), silent stderr, the work, one report.
[[noreturn]] void runChild(const std::function<void()>& work, int report_fd) {
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS}) {
    struct sigaction action {};
    action.sa_handler = SIG_DFL;
    sigemptyset(&action.sa_mask);
    ::sigaction(sig, &action, nullptr);
  }
  if (const int null_fd = ::open("/dev/null", O_WRONLY); null_fd >= 0) {
    ::dup2(null_fd, STDERR_FILENO);
    ::close(null_fd);
  }
  std::string report(1, kReturnedByte);
  try {
    work();
  } catch (const std::exception& e) {
    report = std::string(1, kThrewByte) + e.what();
  } catch (...) {
    report = std::string(1, kThrewByte) + "an exception that is not a std::exception";
  }
  writeAll(report_fd, report.data(), report.size());
  ::_exit(0);  // no atexit handlers, no flushing of the caller's copied stdio buffers
}

std::string describeEnd(int wait_status) {
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    const char* abbrev = ::sigabbrev_np(sig);
    return abbrev != nullptr ? fmt::format("killed by signal {} (SIG{})", sig, abbrev)
                             : fmt::format("killed by signal {}", sig);
  }
  if (WIFEXITED(wait_status))
    return fmt::format("exited with status {} before it reported", WEXITSTATUS(wait_status));
  return "ended in an unknown way";
}

int waitForChild(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// Reads what the child reports until it closes the pipe or the deadline passes. False: timed out.
bool readReport(int fd, std::chrono::steady_clock::time_point deadline, std::string& report) {
  std::array<char, 4096> buffer{};
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd poll_fd{fd, POLLIN, 0};
    const int ready = ::poll(&poll_fd, 1, static_cast<int>(left.count()) + 1);
    if (ready < 0 && errno == EINTR) continue;  // libFuzzer's timer, a profiler: wait on
    if (ready == 0) continue;                   // the loop's top checks the deadline
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;  // end of file: the child has exited (or is exiting)
    report.append(buffer.data(), static_cast<std::size_t>(n));
  }
}

}  // namespace

ChildCallResult callInChildProcess(const std::function<void()>& work, double time_limit_s) {
  if (!(time_limit_s > 0.0))
    throw Error(fmt::format("callInChildProcess: time_limit_s must be > 0, got {}", time_limit_s));
  std::array<int, 2> fds{};
  if (::pipe2(fds.data(), O_CLOEXEC) != 0)
    throw Error(fmt::format("cannot create a pipe for a child process: {}", std::strerror(errno)));
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(time_limit_s));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int fork_errno = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(fmt::format("cannot start a child process: {}", std::strerror(fork_errno)));
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(work, fds[1]);
  }
  ::close(fds[1]);
  std::string report;
  const bool finished = readReport(fds[0], deadline, report);
  ::close(fds[0]);
  if (!finished) {
    ::kill(pid, SIGKILL);
    (void)waitForChild(pid);
    return {ChildCallStatus::kTimedOut, fmt::format("ran past {:g} s", time_limit_s)};
  }
  const int wait_status = waitForChild(pid);
  const bool clean_exit = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
  if (clean_exit && report == std::string(1, kReturnedByte))
    return {ChildCallStatus::kReturned, ""};
  if (clean_exit && !report.empty() && report.front() == kThrewByte)
    return {ChildCallStatus::kThrew, report.substr(1)};
  return {ChildCallStatus::kCrashed, describeEnd(wait_status)};
}

}  // namespace sarpd
