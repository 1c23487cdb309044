// Faults a long run meets, injected repeatably: a disk that fills up at each
// kind of write (series.csv, frames, summary.json, checkpoints), one that
// stalls while a checkpoint is written and the run killed there, and too
// little memory. After each: the user's files are untouched, the message
// names the file and the cause, and a restart, where one is possible, gives
// the straight run's bits. (Bytes flipped in checkpoints:
// EveryContributor.AFlippedByteInAnyDatasetIsRefusedNamingIt.)
// docs/reliability.md lists them.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <thread>

#include "cli_fixture.hpp"

namespace fs = std::filesystem;
using demix::test_support::CommandResult;

namespace {

// Every kind of output (tests/data/every_contributor.toml), a checkpoint
// every 300 steps (956 steps in all), in a few seconds.
std::string scenarioText() {
  std::ifstream in(DEMIX_SOURCE_DIR "/tests/data/every_contributor.toml");
  std::stringstream t;
  t << in.rdbuf();
  return t.str();
}

class Faults : public demix::test_support::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    write("s.toml", scenarioText());
    write("notes.txt", "the user's own file\n");
  }
  // demix with a disk that fills up after `bytes` written to files whose path has `match`.
  CommandResult withFullDisk(const std::string& match, long bytes, const std::vector<std::string>& args) {
    setenv("LD_PRELOAD", FULL_DISK_LIBRARY, 1);
    setenv("DEMIX_FULL_DISK_MATCH", match.c_str(), 1);
    setenv("DEMIX_FULL_DISK_AFTER", std::to_string(bytes).c_str(), 1);
    const pid_t pid = start(args);
    for (const char* v : {"LD_PRELOAD", "DEMIX_FULL_DISK_MATCH", "DEMIX_FULL_DISK_AFTER"}) unsetenv(v);
    return wait(pid);
  }
  // Folders of the test directory whose name holds `part` (staging folders).
  std::vector<fs::path> folders(const std::string& part) const {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.is_directory() && e.path().filename().string().find(part) != std::string::npos) out.push_back(e.path());
    return out;
  }
  // The straight run's files, once per test: series.csv and the checkpoint's size.
  void straight() {
    ASSERT_EQ(demix("run s.toml --checkpoint-every 300steps -o straight").status, 0) << read("stderr.txt");
    straightSeries_ = read("straight/series.csv");
    checkpointBytes_ = long(fs::file_size(dir_ / "straight/checkpoint.h5"));
  }
  void expectUserFilesUntouched() {
    EXPECT_EQ(read("notes.txt"), "the user's own file\n");
    if (!straightSeries_.empty()) EXPECT_EQ(read("straight/series.csv"), straightSeries_) << "an earlier result changed";
  }
  std::string straightSeries_;
  long checkpointBytes_ = 0;
};

}  // namespace

TEST_F(Faults, AFullDiskAtEachKindOfWriteStopsWithTheFileAndTheCauseAndLeavesNoStagingFolder) {
  straight();
  // Without checkpoints nothing can be gone on from: the staging folder goes, the disk is freed.
  for (const char* file : {"series.csv", "frames/", "summary.json", "fragments.csv"}) {
    const CommandResult r = withFullDisk(file, 500, {"run", "s.toml", "-o", "out"});
    EXPECT_EQ(r.status, 5) << file << ": " << r.err;
    EXPECT_NE(r.err.find("cannot write: no space left on the device (the disk is full)"), std::string::npos)
        << file << ": " << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << file;
    EXPECT_TRUE(folders(".demix-staging-").empty()) << file << ": a staging folder was left behind";
    expectUserFilesUntouched();
  }
  // The first checkpoint cannot be written: no good one, nothing kept.
  const CommandResult r = withFullDisk("checkpoint.h5", 1000, {"run", "s.toml", "--checkpoint-every", "300steps", "-o", "out"});
  EXPECT_EQ(r.status, 5) << r.err;
  EXPECT_NE(r.err.find("checkpoint.h5: cannot write: no space left"), std::string::npos) << r.err;
  EXPECT_TRUE(folders(".demix-staging-").empty());
  // An earlier result, named by -o, is as it was when the run that would replace it fails.
  const CommandResult over = withFullDisk("series.csv", 2000, {"run", "s.toml", "-o", "straight"});
  EXPECT_EQ(over.status, 5) << over.err;
  expectUserFilesUntouched();
}

TEST_F(Faults, AFullDiskAfterACheckpointKeepsItAndItsRestartGivesTheStraightRunsBits) {
  straight();
  // The first checkpoint fits, the second does not.
  const CommandResult r = withFullDisk("checkpoint.h5", checkpointBytes_ + checkpointBytes_ / 2,
                                       {"run", "s.toml", "--checkpoint-every", "300steps", "-o", "out"});
  EXPECT_EQ(r.status, 5) << r.err;
  EXPECT_NE(r.err.find("no space left on the device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("its checkpoint of t = "), std::string::npos) << r.err;
  const auto staging = folders("out.demix-staging-");
  ASSERT_EQ(staging.size(), 1u) << "the staging folder with its good checkpoint is kept";
  EXPECT_TRUE(fs::exists(staging[0] / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(staging[0] / "checkpoint.h5.tmp"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex("go on with: demix run (\\S+) --restart (\\S+)")));
  const CommandResult again = demix({"run", "s.toml", "--restart", m[2].str(), "--checkpoint-every", "300steps"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(read("out/series.csv"), straightSeries_) << "the restart departs from the straight run";
  expectUserFilesUntouched();
}

TEST_F(Faults, ARunKilledWhileWritingACheckpointRestartsFromTheOneBefore) {
  straight();
  // The disk stalls inside the second checkpoint's write; the run is killed there.
  setenv("LD_PRELOAD", FULL_DISK_LIBRARY, 1);
  setenv("DEMIX_FULL_DISK_MATCH", "checkpoint.h5", 1);
  setenv("DEMIX_FULL_DISK_AFTER", std::to_string(checkpointBytes_ + checkpointBytes_ / 2).c_str(), 1);
  setenv("DEMIX_FULL_DISK_STALL", "1", 1);
  const pid_t pid = start({"run", "s.toml", "--checkpoint-every", "300steps", "-o", "out"});
  for (const char* v : {"LD_PRELOAD", "DEMIX_FULL_DISK_MATCH", "DEMIX_FULL_DISK_AFTER", "DEMIX_FULL_DISK_STALL"})
    unsetenv(v);
  fs::path tmp;
  for (int k = 0; k < 600 && tmp.empty(); ++k) {  // up to a minute for the second checkpoint to start
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (const fs::path& s : folders("out.demix-staging-"))
      if (fs::exists(s / "checkpoint.h5.tmp") && fs::exists(s / "checkpoint.h5")) tmp = s / "checkpoint.h5.tmp";
  }
  ASSERT_FALSE(tmp.empty()) << "the second checkpoint never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGKILL);
  EXPECT_EQ(wait(pid).status, 128 + SIGKILL);
  const fs::path good = tmp.parent_path() / "checkpoint.h5";
  const CommandResult again = demix({"run", "s.toml", "--restart", good.string(), "--checkpoint-every", "300steps"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(read("out/series.csv"), straightSeries_);
  expectUserFilesUntouched();
}

TEST_F(Faults, TooLittleMemoryIsOneMessageWithTheStageAndTheEstimate) {
  // 512,000 DEs of a lattice (an assembly file, read in a second), in an
  // address space of 400 MiB: room for the program and its libraries, not
  // for the model (about 0.5 GB resident).
  {
    std::ofstream dea(dir_ / "lattice.dea");
    dea << "demix-assembly 2\nvolume 0.004096\ncount 512000\n";
    for (int i = 0; i < 80; ++i)
      for (int j = 0; j < 80; ++j)
        for (int k = 0; k < 80; ++k) dea << (2 * i + 1) * 1e-3 << ' ' << (2 * j + 1) * 1e-3 << ' ' << (2 * k + 1) * 1e-3 << " 0.001 1\n";
  }
  write("lattice.toml", "[packing]\nassembly = \"lattice.dea\"\n[material]\ndensity = 2400\nyoung_modulus = 30e9\n"
                        "poisson_ratio = 0.2\nalpha = 3.7\nbeta = 2.4\ngamma = 2.4\n[loading]\ntest = \"compression\"\n");
  rlimit before{};
  getrlimit(RLIMIT_AS, &before);
  rlimit small = before;
  small.rlim_cur = rlim_t(400) << 20;
  setrlimit(RLIMIT_AS, &small);
  const pid_t pid = start({"run", "lattice.toml", "-o", "lattice"});
  setrlimit(RLIMIT_AS, &before);
  const CommandResult r = wait(pid);
  EXPECT_EQ(r.status, 6) << r.err;
  EXPECT_NE(r.err.find("demix: error: out of memory while building the model; the size guard estimated"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "lattice"));
  EXPECT_TRUE(folders(".demix-staging-").empty());
  expectUserFilesUntouched();
}

// "It stopped at 40 ms; let it go on to 60 ms": a finished result goes on
// from its final checkpoint into a new folder, and ends where one longer run
// ends, bit for bit; the result it went on from stays as it was.
TEST_F(Faults, AFinishedRunGoesOnIntoANewFolderAndEndsAsOneLongerRun) {
  ASSERT_EQ(demix("run s.toml --set loading.duration=1e-4 --checkpoint-every 300steps -o first").status, 0)
      << read("stderr.txt");
  const std::string first = read("first/series.csv");
  ASSERT_EQ(demix("run s.toml -o longer").status, 0) << read("stderr.txt");
  const CommandResult r = demix("run s.toml --restart first/checkpoint.h5 -o second");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("going on from the result"), std::string::npos) << r.err;
  EXPECT_EQ(read("first/series.csv"), first) << "the result it went on from changed";
  const std::string second = read("second/series.csv"), longer = read("longer/series.csv");
  EXPECT_EQ(second.substr(0, first.size()), first) << "the new result starts with the first one's series";
  const auto lastRow = [](const std::string& t) {
    const std::size_t end = t.find_last_not_of('\n'), start = t.rfind('\n', end);
    return t.substr(start + 1, end - start);
  };
  EXPECT_EQ(lastRow(second), lastRow(longer)) << "the end differs from one run of the whole duration";
  // Anything but the duration, the outputs and the checkpoints is refused, named.
  const CommandResult other =
      demix("run s.toml --restart first/checkpoint.h5 --set material.cohesion=13e6 -o third");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("key 'material.cohesion' differs"), std::string::npos) << other.err;
  EXPECT_NE(demix("run s.toml --restart first/checkpoint.h5").err.find("name a new result folder with -o NEW"),
            std::string::npos);
  EXPECT_NE(demix("run s.toml --restart first/checkpoint.h5 -o first").err.find("the result the run goes on from"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "third"));
  EXPECT_EQ(read("first/series.csv"), first);
}
