// train_rggcnn2 SIGKILLed at random moments, and at the moment a checkpoint is being written:
// whatever checkpoint the run folder holds afterwards loads, and --resume ends with exactly the
// weights of the uninterrupted run (one thread, so bit for bit).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "training_tool.hpp"
#include "vqgrasp/models/checkpoint.hpp"

namespace vqgrasp::testing {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Starts `command` through the shell (exec'd, so the pid is the tool's own).
pid_t start(const std::string& command) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + command + " >/dev/null 2>&1").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

bool has_temporary_file(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

// Kills the run after `delay`, or (when `at_write` is k > 0) as soon as the k-th temporary file
// of a checkpoint write is seen. Returns whether the run was still going when killed.
bool run_and_kill(const std::string& command, const fs::path& dir, Clock::duration delay,
                  int at_write) {
  const pid_t pid = start(command);
  const Clock::time_point deadline = Clock::now() + delay;
  int writes_seen = 0;
  bool in_write = false;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (at_write > 0) {
      const bool now_in_write = has_temporary_file(dir);
      if (now_in_write && !in_write && ++writes_seen == at_write) break;
      in_write = now_in_write;
    } else if (Clock::now() >= deadline) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  const bool killed = kill(pid, SIGKILL) == 0;
  waitpid(pid, &status, 0);
  return killed && WIFSIGNALED(status);
}

TEST(KillAndResume, EveryKilledRunResumesToTheUninterruptedWeights) {
  const std::string tool = std::string(VQG_BINARY_DIR) + "/bin/train_rggcnn2";
  const fs::path reference = fresh_folder("reference");
  const Clock::time_point begin = Clock::now();
  const ToolRun full = run_tool("train_rggcnn2", tiny_run_arguments(reference));
  const Clock::duration length = Clock::now() - begin;
  ASSERT_EQ(full.status, 0) << full.err;
  const std::vector<float> expected = tensor_values(reference / "last.safetensors");

  std::mt19937 random(13);
  int killed = 0, without_checkpoint = 0, resumed = 0;
  constexpr int kTrials = 20;
  for (int trial = 0; trial < kTrials; ++trial) {
    const fs::path dir = fresh_folder("trial" + std::to_string(trial));
    // Every fourth trial is killed while its (trial / 4 + 1)-th checkpoint file is being written.
    const int at_write = trial % 4 == 3 ? trial / 4 + 1 : 0;
    const auto delay = std::chrono::duration_cast<Clock::duration>(
        length * std::uniform_real_distribution<double>(0.05, 0.5)(random));
    const bool was_running =
        run_and_kill(tool + " " + tiny_run_arguments(dir), dir, delay, at_write);
    killed += was_running;
    const fs::path last = dir / "last.safetensors";
    if (!fs::exists(last)) {
      ++without_checkpoint;
      const ToolRun refused = run_tool("train_rggcnn2", "--resume " + quoted(dir));
      EXPECT_EQ(refused.status, 1) << "trial " << trial << ": " << refused.err;
      EXPECT_NE(refused.err.find("no run to resume"), std::string::npos) << refused.err;
      continue;
    }
    EXPECT_NO_THROW(models::read_checkpoint_info(last)) << "trial " << trial;
    EXPECT_NO_THROW(tensor_values(last)) << "trial " << trial;
    const ToolRun again = run_tool("train_rggcnn2", "--resume " + quoted(dir) + " --threads 1");
    ASSERT_EQ(again.status, 0) << "trial " << trial << ": " << again.err;
    EXPECT_EQ(tensor_values(last), expected) << "trial " << trial;
    ++resumed;
  }
  // Some moments must really interrupt runs after a checkpoint (how many depends on the load:
  // the reference run's length is only a guide to a trial's).
  EXPECT_GE(killed, 1);
  EXPECT_GE(resumed, 1);
  std::cout << "[ faults ] " << kTrials << " trials: " << killed << " killed while running, "
            << resumed << " resumed, " << without_checkpoint << " killed before a checkpoint\n";
}

}  // namespace
}  // namespace vqgrasp::testing
