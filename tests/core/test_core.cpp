#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <functional>
#include <fstream>
#include <nlohmann/json.hpp>

#include "amr_test_util.hpp"
#include "amr/core/allocation_limit.hpp"
#include "amr/core/app.hpp"
#include "amr/core/atomic_file.hpp"
#include "amr/core/csv.hpp"
#include "amr/core/error.hpp"
#include "amr/core/interrupt.hpp"
#include "amr/core/pose2.hpp"
#include "amr/core/progress.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/sha256.hpp"
#include "amr/core/tum.hpp"

namespace fs = std::filesystem;
using namespace amr;

namespace {
using amr::test::slurp;
fs::path tempDir(const std::string& name) { return amr::test::tempDir("core_" + name); }
size_t filesIn(const fs::path& d) { return size_t(std::distance(fs::directory_iterator(d), {})); }
}  // namespace

TEST(Sha256, Fips180Vectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Pose2, WrapAngleRange) {
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);
  EXPECT_NEAR(wrapAngle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.25), -0.25, 1e-15);
}

TEST(Pose2, ComposeInverseBetween) {
  const Pose2 a{1.0, 2.0, 0.5}, d{0.3, -0.2, 0.1};
  const Pose2 b = a.compose(d);
  EXPECT_NEAR(b.x, 1.0 + std::cos(0.5) * 0.3 + std::sin(0.5) * 0.2, 1e-12);
  EXPECT_NEAR(b.y, 2.0 + std::sin(0.5) * 0.3 - std::cos(0.5) * 0.2, 1e-12);
  EXPECT_NEAR(b.yaw, 0.6, 1e-12);
  const Pose2 back = a.between(b);
  EXPECT_NEAR(back.x, d.x, 1e-12);
  EXPECT_NEAR(back.y, d.y, 1e-12);
  EXPECT_NEAR(back.yaw, d.yaw, 1e-12);
  const Pose2 id = a.compose(a.inverse());
  EXPECT_NEAR(id.x, 0, 1e-12);
  EXPECT_NEAR(id.y, 0, 1e-12);
  EXPECT_NEAR(id.yaw, 0, 1e-12);
}

TEST(Tum, RoundTripAndBadRow) {
  const auto d = tempDir("tum");
  std::vector<StampedPose2> poses{{0.0, {1, 2, 0.3}}, {0.5, {-1.5, 0.25, -3.0}}, {1.0, {0, 0, kPi}}};
  writeTum(d / "a.tum", poses);
  const auto back = readTum(d / "a.tum");
  ASSERT_EQ(back.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_DOUBLE_EQ(back[i].t, poses[i].t);
    EXPECT_DOUBLE_EQ(back[i].pose.x, poses[i].pose.x);
    EXPECT_NEAR(wrapAngle(back[i].pose.yaw - poses[i].pose.yaw), 0.0, 1e-12);
  }
  std::ofstream(d / "bad.tum") << "# header\n0 1 2 0 0 0 0 1\n1 1 2 0 0 0 1\n";
  try {
    readTum(d / "bad.tum");
    FAIL() << "expected BadInput";
  } catch (const BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tum:3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("7 fields"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, NothingLeftBehindWithoutCommit) {
  const auto d = tempDir("atomic");
  {
    AtomicFile f(d / "out.txt");
    f.stream() << "partial";
  }
  EXPECT_EQ(filesIn(d), 0u);
  writeFileAtomically(d / "out.txt", "whole");
  EXPECT_EQ(slurp(d / "out.txt"), "whole");
  EXPECT_EQ(filesIn(d), 1u);
}

TEST(RunLog, CompleteAndFailed) {
  const auto d = tempDir("runlog");
  const char* argv[] = {"tool", "--x", "1"};
  std::ofstream(d / "input.txt") << "abc";
  {
    RunLog log("tool", 3, argv, d / "ok");
    log.addInput(d / "input.txt");
    log.metrics()["ate_rmse"] = 0.01;
    log.finish();
  }
  const auto ok = nlohmann::json::parse(slurp(d / "ok" / "run.json"));
  EXPECT_TRUE(ok["complete"].get<bool>());
  EXPECT_EQ(ok["exit_status"].get<int>(), 0);
  EXPECT_EQ(ok["inputs"][0]["sha256"], sha256Hex("abc"));
  EXPECT_EQ(ok["inputs"][0]["size"].get<int>(), 3);
  EXPECT_DOUBLE_EQ(ok["metrics"]["ate_rmse"].get<double>(), 0.01);
  EXPECT_EQ(ok["command_line"].size(), 3u);
  { RunLog log("tool", 1, argv, d / "aborted"); }
  const auto bad = nlohmann::json::parse(slurp(d / "aborted" / "run.json"));
  EXPECT_FALSE(bad["complete"].get<bool>());
  EXPECT_FALSE(bad["error"].get<std::string>().empty());
}

TEST(App, GuardedMainExitCodes) {
  auto run = [](auto body) {
    CLI::App app{"t", "t"};
    app::setupApp(app);
    const char* argv[] = {"t"};
    return app::guardedMain(app, 1, const_cast<char**>(argv), body);
  };
  EXPECT_EQ(run([] { return 0; }), 0);
  EXPECT_EQ(run([]() -> int { throw BadInput("f: bad"); }), 2);
  EXPECT_EQ(run([]() -> int { throw NoSolution("none"); }), 3);
  EXPECT_EQ(run([]() -> int { throw std::runtime_error("bug"); }), 1);
  CLI::App app{"t", "t"};
  app::setupApp(app);
  const char* argv[] = {"t", "--no-such-option"};
  EXPECT_EQ(app::guardedMain(app, 2, const_cast<char**>(argv), [] { return 0; }), 2);
}

// The bug of issue 14: a RunLog made inside the body is destroyed by the exception before the handler runs;
// run.json must still carry the exit status the process returns and the message, for every kind of failure.
TEST(App, RunJsonRecordsTheRealExitStatusOfEveryFailure) {
  const auto d = tempDir("runlog_exit");
  auto run = [&](const std::string& name, const std::function<void()>& fail) {
    CLI::App app{"t", "t"};
    app::setupApp(app);
    const char* argv[] = {"t"};
    const int code = app::guardedMain(app, 1, const_cast<char**>(argv), [&]() -> int {
      RunLog log("t", 1, argv, d / name);
      fail();
      log.finish();
      return 0;
    });
    const auto j = nlohmann::json::parse(slurp(d / name / "run.json"));
    EXPECT_FALSE(j.at("complete").get<bool>()) << name;
    EXPECT_EQ(j.at("exit_status").get<int>(), code) << name;
    return std::make_pair(code, j.at("error").get<std::string>());
  };
  EXPECT_EQ(run("bad", [] { throw BadInput("in.txt: bad"); }), std::make_pair(2, std::string("in.txt: bad")));
  EXPECT_EQ(run("none", [] { throw NoSolution("no path"); }), std::make_pair(3, std::string("no path")));
  EXPECT_EQ(run("bug", [] { throw std::logic_error("bug"); }), std::make_pair(1, std::string("bug")));
  // SIGINT / SIGTERM: recorded by the handler, raised at the next cancellation point (every Progress update).
  EXPECT_EQ(run("sigint",
                [] {
                  std::raise(SIGINT);
                  Progress p("t", 10);
                  for (size_t i = 0; i < 10; ++i) p.update(i);
                }),
            std::make_pair(130, std::string("interrupted by SIGINT")));
  EXPECT_EQ(run("sigterm",
                [] {
                  std::raise(SIGTERM);
                  throwIfInterrupted();
                }),
            std::make_pair(143, std::string("interrupted by SIGTERM")));
}

TEST(App, ParseNumbers) {
  const auto v = app::parseNumbers("1.5,-2,3e-1", 3, "--init");
  EXPECT_DOUBLE_EQ(v[2], 0.3);
  EXPECT_THROW(app::parseNumbers("1,2", 3, "--init"), BadInput);
  EXPECT_THROW(app::parseNumbers("1,x,3", 3, "--init"), BadInput);
  EXPECT_THROW(app::parseNumbers("1,nan,3", 3, "--init"), BadInput);
}

TEST(Csv, HeaderRowsAndShortestNumbers) {
  const auto d = tempDir("csv");
  CsvWriter w(d / "steps.csv", {"t", "step_ms"});
  w.row({0.1, 2.0});
  w.row({1.0 / 3.0, 1e-9});
  EXPECT_THROW(w.row({1.0}), std::logic_error);
  w.commit();
  EXPECT_EQ(slurp(d / "steps.csv"), "t,step_ms\n0.1,2\n0.3333333333333333,1e-09\n");
}

TEST(App, IniConfigSetsOptionsAndRejectsUnknownKeys) {
  const auto d = tempDir("ini");
  std::ofstream(d / "good.ini") << "# comment\nradius = 0.3\n";
  std::ofstream(d / "bad.ini") << "raduis = 0.3\n";
  auto run = [&](const std::string& ini, double& radius) {
    CLI::App app{"t", "t"};
    app::setupApp(app);
    app.add_option("--radius", radius);
    const std::string cfg = (d / ini).string();
    const char* argv[] = {"t", "--config", cfg.c_str()};
    return app::guardedMain(app, 3, const_cast<char**>(argv), [] { return 0; });
  };
  double radius = 0;
  EXPECT_EQ(run("good.ini", radius), 0);
  EXPECT_DOUBLE_EQ(radius, 0.3);
  EXPECT_EQ(run("bad.ini", radius), 2);
}

TEST(AllocationLimit, RefusesAboveTheCapInsideTheScopeOnly) {
  const auto refused = AllocationLimit::refusals();
  {
    AllocationLimit cap(1 << 20);
    EXPECT_EQ(AllocationLimit::current(), size_t(1) << 20);
    std::vector<char> small(1000);
    EXPECT_THROW(std::vector<char>(size_t(2) << 20), std::bad_alloc);
    struct alignas(64) Block { char bytes[64]; };  // over-aligned: operator new(size_t, align_val_t)
    std::vector<Block> fewBlocks(10);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(fewBlocks.data()) % 64, 0u);
    EXPECT_THROW(std::vector<Block>(size_t(1) << 15), std::bad_alloc);
    EXPECT_EQ(AllocationLimit::refusals(), refused + 2);
    {
      AllocationLimit wider(size_t(8) << 20);  // nested scopes keep the smaller cap
      EXPECT_EQ(AllocationLimit::current(), size_t(1) << 20);
    }
  }
  EXPECT_EQ(AllocationLimit::current(), SIZE_MAX);
  std::vector<char> big(size_t(2) << 20);  // no cap outside
  EXPECT_EQ(big.size(), size_t(2) << 20);
}

TEST(AllocationLimit, BoundFromTheFile) {
  const auto d = tempDir("alloc");
  std::ofstream(d / "plain.bin", std::ios::binary) << std::string(1000, 'x');
  std::ofstream(d / "packed.gz", std::ios::binary) << std::string("\x1f\x8b", 2) << std::string(998, 'x');
  const size_t floor = size_t(32) << 20;
  EXPECT_EQ(AllocationLimit::forInput(d / "plain.bin"), floor + 4 * 1000);
  EXPECT_EQ(AllocationLimit::forInput(d / "packed.gz"), floor + 4 * 1032 * 1000);
}
