// The helper process that reads files with OpenCV before this process does (opencv_probe.hpp).
// Requests are a path's length (4 bytes) and bytes on a Unix socket; the reply is one byte once
// the read is over. A helper that dies closes the socket, so the reply is then end-of-file.
#include "opencv_probe.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <ctime>
#include <mutex>
#include <opencv2/core.hpp>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics::detail {
namespace {
// A few-kilobyte file takes OpenCV well under a millisecond of processor time (a few under
// ASan); one it spins on is given up at kProcessorLimit, checked every kPollMilliseconds.
constexpr double kProcessorLimit = 0.25;
constexpr int kPollMilliseconds = 20;
constexpr auto kWallLimit = std::chrono::seconds(10);

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::read(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// The helper's life: read each requested file, reply, and leave at end-of-file. It never returns
// (and never runs this process's exit handlers).
[[noreturn]] void serve(int socket) {
  // Nothing of this process's but the socket: no terminal, and no file or pipe end held open.
  const int null = ::open("/dev/null", O_RDWR);
  for (int standard : {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO}) ::dup2(null, standard);
  ::close_range(3, static_cast<unsigned>(socket) - 1, 0);
  ::close_range(static_cast<unsigned>(socket) + 1, ~0U, 0);
  for (int signal : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(signal, SIG_DFL);
  std::uint32_t length = 0;
  while (read_all(socket, reinterpret_cast<char*>(&length), sizeof length)) {
    std::string path(length, '\0');
    if (!read_all(socket, path.data(), length)) break;
    try {
      cv::FileStorage fs(path, cv::FileStorage::READ);
    } catch (...) {  // an exception is reported by the caller's own read
    }
    const char done = 1;
    if (!write_all(socket, &done, 1)) break;
  }
  ::_exit(0);
}

class Helper {
 public:
  void probe(const std::string& path) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (owner_ != ::getpid()) forget();  // a forked copy: the helper is the parent's
    // A helper that died since the last request (or was reaped by someone else) is replaced.
    if (!running() || !send(path)) {
      stop();
      if (!start() || !send(path)) return stop();
    }
    switch (wait_for_reply()) {
      case Reply::kDone:
        return;
      case Reply::kDied:
        stop();
        throw FileError(path, "OpenCV's reader aborts on it (malformed YAML?)");
      case Reply::kLate:
        stop();
        throw FileError(path, "OpenCV's reader does not finish reading it (malformed YAML?)");
    }
  }
  ~Helper() { forget(); }  // the helper reads end-of-file and leaves

 private:
  enum class Reply { kDone, kDied, kLate };

  bool running() const { return pid_ > 0; }

  bool start() {
    int ends[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) != 0) return false;
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(ends[0]);
      serve(ends[1]);
    }
    ::close(ends[1]);
    if (pid < 0) {
      ::close(ends[0]);
      return false;
    }
    pid_ = pid;
    socket_ = ends[0];
    owner_ = ::getpid();
    return true;
  }

  bool send(const std::string& path) const {
    const auto length = static_cast<std::uint32_t>(path.size());
    return write_all(socket_, reinterpret_cast<const char*>(&length), sizeof length) &&
           write_all(socket_, path.data(), path.size());
  }

  // A read that spins is told from a slow one by the helper's processor time, which a loaded
  // machine does not inflate; the wall-clock limit only catches a helper that blocks.
  Reply wait_for_reply() const {
    clockid_t helper_clock;
    const bool timed = ::clock_getcpuclockid(pid_, &helper_clock) == 0;
    const double start = timed ? seconds_of(helper_clock) : 0;
    const auto deadline = std::chrono::steady_clock::now() + kWallLimit;
    for (;;) {
      pollfd reply{socket_, POLLIN, 0};
      const int ready = ::poll(&reply, 1, kPollMilliseconds);
      if (ready < 0 && errno != EINTR) return Reply::kLate;
      if (ready > 0) {
        char done = 0;
        return read_all(socket_, &done, 1) ? Reply::kDone : Reply::kDied;
      }
      if (std::chrono::steady_clock::now() > deadline) return Reply::kLate;
      if (timed && seconds_of(helper_clock) - start > kProcessorLimit) return Reply::kLate;
    }
  }

  static double seconds_of(clockid_t clock) {
    timespec t{};
    ::clock_gettime(clock, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }

  // Kills and reaps the helper, and closes this end.
  void stop() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    forget();
  }

  // Closes this end without waiting: the helper, if alive, reads end-of-file and exits.
  void forget() {
    if (socket_ >= 0) ::close(socket_);
    socket_ = -1;
    pid_ = -1;
  }

  std::mutex mutex_;
  pid_t pid_ = -1;
  pid_t owner_ = -1;
  int socket_ = -1;
};
}  // namespace

void probe_with_opencv(const std::string& path) {
  static Helper helper;
  helper.probe(path);
}

}  // namespace vqgrasp::kinematics::detail
