// SIGINT / SIGTERM during a run: the app stops at its next step, writes run.json with "complete": false
// and the signal as its error, and exits 130 / 143. The signal is sent once the app has installed its
// handlers (read from /proc/PID/status), so the outcome does not depend on the machine's speed: the run is
// far longer than the time between the handler's installation and the first step.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "amr_test_util.hpp"

namespace fs = std::filesystem;

namespace {

/// True once process `pid` catches `sig` (bit sig-1 of SigCgt in /proc/PID/status).
bool catches(pid_t pid, int sig) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1ULL;
  return false;
}

int interruptRun(int sig, const fs::path& out) {
  const std::string src = AMR_SOURCE_DIR, bin = std::string(AMR_BIN_DIR) + "/amr-localize";
  const std::vector<std::string> args = {bin, "--rawlog", src + "/datasets/office_laser.rawlog", "--map",
                                         src + "/maps/office.yaml", "--gt", src + "/datasets/office_laser.gt.tum", "--beams", "0",
                                         "--iterations", "10",
                                         "-o", out.string()};
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  while (!catches(pid, sig)) {
    if (waitpid(pid, &status, WNOHANG) == pid) return -2;  // ended before it could be interrupted
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  kill(pid, sig);
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(Interrupt, SigintAndSigtermStopTheRunWithAnIncompleteRunLog) {
  const auto d = amr::test::tempDir("interrupt");
  for (const auto& [sig, code, name] : {std::tuple{SIGINT, 130, "SIGINT"}, std::tuple{SIGTERM, 143, "SIGTERM"}}) {
    const fs::path out = d / name;
    EXPECT_EQ(interruptRun(sig, out), code) << name;
    const auto j = nlohmann::json::parse(amr::test::slurp(out / "run.json"));
    EXPECT_FALSE(j.at("complete").get<bool>());
    EXPECT_EQ(j.at("exit_status").get<int>(), code);
    EXPECT_EQ(j.at("error").get<std::string>(), std::string("interrupted by ") + name);
    EXPECT_FALSE(fs::exists(out / "trajectory.tum")) << "no partial trajectory passed off as a result";
  }
  fs::remove_all(d);
}
