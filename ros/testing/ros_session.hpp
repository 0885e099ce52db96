// What the node's tests and benchmark share: child processes (a roscore, the node) in their own
// process groups with their output in a log; a roscore of this process's own on a free port,
// with this process as a ROS node of it; and an inbox collecting one topic's messages.
#pragma once

#include <netinet/in.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace vqgrasp::rosnode::testing {

/// Polls `done` every 10 ms; false when `seconds` pass first.
inline bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// A child process in its own process group, stdout and stderr in `log`; interrupted (then
/// killed) when it goes out of scope.
class Process {
 public:
  Process(const std::vector<std::string>& argv, const std::filesystem::path& log) : log_(log) {
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      if (!freopen(log.c_str(), "w", stdout) || dup2(fileno(stdout), 2) < 0) _exit(126);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execvp(args[0], args.data());
      _exit(127);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (exited_) return;
    kill(-pid_, SIGINT);
    if (wait_for_exit(10.0) == kStillRunning) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  static constexpr int kStillRunning = -2;
  /// The exit status; -1 when it did not exit normally, kStillRunning after `seconds`.
  int wait_for_exit(double seconds) {
    int status = 0;
    if (!wait_until([&] { return waitpid(pid_, &status, WNOHANG) == pid_; }, seconds))
      return kStillRunning;
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  bool running() {
    if (exited_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return true;
    exited_ = true;
    return false;
  }
  std::string log() const {
    std::ifstream in(log_);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  std::filesystem::path log_;
};

/// A TCP port no one listens on now.
inline int free_port() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t size = sizeof a;
  const bool bound = bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                     getsockname(s, reinterpret_cast<sockaddr*>(&a), &size) == 0;
  close(s);
  if (!bound) throw std::runtime_error("no free TCP port on 127.0.0.1");
  return ntohs(a.sin_port);
}

/// A roscore on a free port (ROS_HOME in `home`), this process initialised as node `name` of it
/// with two spinner threads. std::runtime_error with roscore's log when it does not come up.
class RosSession {
 public:
  RosSession(const std::filesystem::path& home, const std::string& name) {
    std::filesystem::create_directories(home);
    const std::string port = std::to_string(free_port());
    setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + port).c_str(), 1);
    setenv("ROS_HOME", home.c_str(), 1);
    setenv("ROS_IP", "127.0.0.1", 1);
    roscore_ = std::make_unique<Process>(std::vector<std::string>{"roscore", "-p", port},
                                         home / "roscore.log");
    ros::init(ros::M_string{}, name,
              ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
    if (!wait_until([] { return ros::master::check(); }, 60.0))
      throw std::runtime_error("roscore did not start:\n" + roscore_->log());
    ros::start();
    spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    spinner_->start();
  }
  RosSession(const RosSession&) = delete;
  RosSession& operator=(const RosSession&) = delete;
  ~RosSession() {
    spinner_.reset();
    ros::shutdown();
    roscore_.reset();
  }

 private:
  std::unique_ptr<Process> roscore_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

/// The messages of one topic, as they arrive, each with the steady-clock time it came.
template <class M>
class Inbox {
 public:
  using Clock = std::chrono::steady_clock;
  Inbox(ros::NodeHandle& node, const std::string& topic)
      : sub_(node.subscribe(topic, 100, &Inbox::add, this)) {}
  void add(const boost::shared_ptr<const M>& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.push_back(m);
    arrived_.push_back(Clock::now());
  }
  std::vector<boost::shared_ptr<const M>> messages() {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  std::vector<Clock::time_point> arrivals() {
    std::lock_guard<std::mutex> lock(mutex_);
    return arrived_;
  }
  std::size_t size() { return messages().size(); }
  bool wait_for(std::size_t n, double seconds = 60.0) {
    return wait_until([&] { return size() >= n; }, seconds);
  }
  bool connected() { return sub_.getNumPublishers() > 0; }

 private:
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::vector<boost::shared_ptr<const M>> messages_;
  std::vector<Clock::time_point> arrived_;
};

}  // namespace vqgrasp::rosnode::testing
