// Checkpoint and restart from the command line: a run killed halfway and
// restarted ends bit for bit where a straight run ends, on 1 and 2 threads;
// SIGINT saves the state; bad or foreign checkpoints and a changed scenario
// are refused with a clear message; a run that settles stops at the same
// step after a restart.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"
#include "demix/io/checkpoint.hpp"

namespace fs = std::filesystem;
using demix::test_support::CommandResult;

namespace {

// The bundled FE-strip Brazilian test at CI size (3,077 DEs, 1,608 FE
// nodes, concrete law with contacts): 1,430 steps of 0.28 us, about 5 s.
const std::vector<std::string> kBrazilian = {
    "run", DEMIX_SOURCE_DIR "/examples/08-brazilian-test/fe-strips.toml",
    "--set", "geometry.element_size=0.04", "--set", "packing.rmin=0.004044", "--set", "packing.rmax=0.01213",
    "--set", "loading.duration=4e-4", "--set", "output.frames=4", "--set", "output.plots=false",
    "--set", "material.alpha=3.79", "--set", "material.beta=2.77", "--set", "material.gamma=2.77", "--quiet"};

class Checkpoint : public demix::test_support::CliTest {
 protected:
  std::vector<std::string> brazilian(const std::vector<std::string>& extra) const {
    std::vector<std::string> a = kBrazilian;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  // The checkpoint in the staging folder of the run writing `target`, or "".
  fs::path stagingCheckpoint(const std::string& target) const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.rfind(target + ".demix-staging-", 0) == 0 && fs::exists(e.path() / "checkpoint.h5"))
        return e.path() / "checkpoint.h5";
    }
    return {};
  }
  fs::path waitForCheckpoint(const std::string& target) const {
    fs::path c;
    for (int i = 0; i < 2000 && (c = stagingCheckpoint(target)).empty(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return c;
  }
  std::vector<std::string> frames(const std::string& dir) const {
    std::vector<std::string> f;
    for (const auto& e : fs::directory_iterator(dir_ / dir / "frames")) f.push_back(e.path().filename().string());
    std::sort(f.begin(), f.end());
    return f;
  }
  void expectError(const CommandResult& r, const std::string& part) const {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << "expected '" << part << "' in: " << r.err;
  }
};

}  // namespace

TEST_F(Checkpoint, AKilledRunRestartedEndsBitForBitAsAStraightOne) {
  ASSERT_EQ(demix(brazilian({"--threads", "2", "--checkpoint-every", "100steps", "-o", "straight2"})).status, 0);
  ASSERT_EQ(demix(brazilian({"--threads", "1", "--checkpoint-every", "1e-4", "-o", "straight1"})).status, 0);
  // Killed (no chance to clean up) on 1 thread once it saved a checkpoint; restarted on 2.
  const pid_t pid = start(brazilian({"--threads", "1", "--checkpoint-every", "100steps", "-o", "killed"}));
  const fs::path saved = waitForCheckpoint("killed");
  ASSERT_FALSE(saved.empty());
  kill(pid, SIGKILL);
  ASSERT_EQ(wait(pid).status, 128 + SIGKILL);
  const demix::CheckpointInfo info = demix::readCheckpointInfo(saved);
  EXPECT_GT(info.step, 0);
  EXPECT_LT(info.step, 1430);  // halfway, not at the end
  CommandResult r = demix(brazilian({"--threads", "2", "--restart", saved.string()}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("going on from"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(saved.parent_path()));  // the staging folder became the result

  for (const char* other : {"straight1", "killed"}) {
    SCOPED_TRACE(other);
    EXPECT_EQ(demix::checkpointDifference(dir_ / "straight2/checkpoint.h5", dir_ / other / "checkpoint.h5"), "");
    EXPECT_EQ(read(std::string(other) + "/series.csv"), read("straight2/series.csv"));
    EXPECT_EQ(frames(other), frames("straight2"));
    EXPECT_EQ(read(std::string(other) + "/dem.pvd"), read("straight2/dem.pvd"));
  }
}

TEST_F(Checkpoint, SigintSavesTheStateAndTheRunGoesOn) {
  ASSERT_EQ(demix(brazilian({"-o", "straight"})).status, 0);
  const pid_t pid = start(brazilian({"--checkpoint-every", "1000000steps", "-o", "out"}));
  // Into the time loop: the staging folder holds series.csv once the run has started.
  for (int i = 0; i < 1000; ++i) {
    bool running = false;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().rfind("out.demix-staging-", 0) == 0 && fs::exists(e.path() / "dem.pvd"))
        running = true;
    if (running) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  CommandResult r = wait(pid);
  ASSERT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("go on with: demix run"), std::string::npos) << r.err;
  // The printed line keeps saving checkpoints, and leaves -o out.
  const std::string goOn = r.err.substr(r.err.find("go on with:"));
  EXPECT_NE(goOn.find("--checkpoint-every 1000000steps"), std::string::npos) << goOn;
  EXPECT_EQ(goOn.find(" -o "), std::string::npos) << goOn;
  const fs::path saved = stagingCheckpoint("out");
  ASSERT_FALSE(saved.empty()) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  r = demix(brazilian({"--restart", saved.string()}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read("out/series.csv"), read("straight/series.csv"));
}

TEST_F(Checkpoint, ProgressIntoAFileIsPlainLinesThatMarkTheCheckpoints) {
  // --progress with stderr in a file: no carriage returns or escape codes,
  // the stage's simulated time, a line per checkpoint and the final line.
  std::vector<std::string> a = brazilian({"--progress", "--checkpoint-every", "200steps", "-o", "out"});
  a.erase(std::find(a.begin(), a.end(), "--quiet"));
  CommandResult r = demix(a);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\033'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("checkpoint saved at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("steps done in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" ms"), std::string::npos) << r.err;
}

TEST_F(Checkpoint, ATruncatedOrForeignFileIsRefused) {
  const pid_t pid = start(brazilian({"--checkpoint-every", "100steps", "-o", "out"}));
  const fs::path saved = waitForCheckpoint("out");
  ASSERT_FALSE(saved.empty());
  kill(pid, SIGKILL);
  wait(pid);
  // Half a checkpoint, as a full disk would leave it.
  std::ifstream in(saved, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write("half.h5", bytes.substr(0, bytes.size() / 2));
  expectError(demix(brazilian({"--restart", "half.h5"})), "not a demix checkpoint");
  write("text.h5", "just text\n");
  expectError(demix(brazilian({"--restart", "text.h5"})), "not a demix checkpoint");
  const hid_t f = H5Fcreate((dir_ / "other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  expectError(demix(brazilian({"--restart", "other.h5"})), "an HDF5 file, but not a demix checkpoint");
  expectError(demix(brazilian({"--restart", "missing.h5"})), "no such checkpoint file");
  // A checkpoint taken out of its staging folder cannot go on writing its run.
  fs::copy_file(saved, dir_ / "moved.h5");
  write("notes.txt", "mine");
  expectError(demix(brazilian({"--restart", "moved.h5"})), "was the checkpoint moved?");
  EXPECT_EQ(read("notes.txt"), "mine");  // the folder it lies in is the user's: left as it was
  EXPECT_TRUE(fs::exists(dir_ / "moved.h5"));
}

TEST_F(Checkpoint, ARestartOfAnotherScenarioIsRefusedAndSaysWhatDiffers) {
  const pid_t pid = start(brazilian({"--checkpoint-every", "100steps", "-o", "out"}));
  const fs::path saved = waitForCheckpoint("out");
  ASSERT_FALSE(saved.empty());
  kill(pid, SIGKILL);
  wait(pid);
  std::vector<std::string> other = brazilian({"--restart", saved.string()});
  other[std::find(other.begin(), other.end(), "loading.duration=4e-4") - other.begin()] = "loading.duration=5e-4";
  expectError(demix(other), "the --set options differ");
  // The same file edited: the message quotes the line.
  std::ifstream in(DEMIX_SOURCE_DIR "/examples/08-brazilian-test/fe-strips.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.find("young_modulus = 25e9")) + "young_modulus = 26e9" +
         text.substr(text.find("young_modulus = 25e9") + 20);
  write("edited.toml", text);
  std::vector<std::string> edited = brazilian({"--restart", saved.string()});
  edited[1] = (dir_ / "edited.toml").string();
  expectError(demix(edited), "saved `young_modulus = 25e9`, now `young_modulus = 26e9`");
  // A lab test has no checkpoints.
  write("lab.toml",
        "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n[material]\ndensity = 2400\n"
        "young_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = 3\ngamma = 3\n[loading]\ntest = \"tension\"\n");
  expectError(demix({"run", "lab.toml", "--checkpoint-every", "10steps", "-o", "lab"}), "are for zone runs");
  expectError(demix(brazilian({"--checkpoint-every", "often", "-o", "often"})), "--checkpoint-every often: expected");
}

TEST_F(Checkpoint, ARunWithBondLinksRestartsToTheSameBarFiles) {
  // The pull-out (examples/11) for 1 ms, without frames: bar_profile.csv
  // gets its rows at the end only, so the checkpoint saves it empty, and
  // the restart must still write its header. Killed after a checkpoint,
  // restarted: the same series, bar profile, peaks and state as a straight run.
  const std::vector<std::string> pullOut = {"run", DEMIX_SOURCE_DIR "/examples/11-pull-out/ha12.toml", "--set",
                                            "loading.duration=1e-3", "--set", "output.frames=0", "--set",
                                            "output.plots=false", "--quiet", "--checkpoint-every", "1000steps"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = pullOut;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(demix(with({"-o", "straight"})).status, 0);
  const pid_t pid = start(with({"-o", "killed"}));
  const fs::path saved = waitForCheckpoint("killed");
  ASSERT_FALSE(saved.empty());
  kill(pid, SIGKILL);
  wait(pid);
  EXPECT_LT(demix::readCheckpointInfo(saved).step, 5000);  // of 5,421: halfway, not at the end
  CommandResult r = demix(with({"--restart", saved.string()}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read("killed/bar_profile.csv"), read("straight/bar_profile.csv"));
  EXPECT_EQ(read("killed/bar_profile.csv").rfind("time,bar,position,", 0), 0u);
  EXPECT_EQ(read("killed/series.csv"), read("straight/series.csv"));
  EXPECT_EQ(demix::checkpointDifference(dir_ / "straight/checkpoint.h5", dir_ / "killed/checkpoint.h5"), "");
  const std::string a = read("straight/summary.json"), b = read("killed/summary.json");
  const auto peak = [](const std::string& j) { return j.substr(j.find("\"peak_mean_bond_stress\""), 50); };
  EXPECT_EQ(peak(a), peak(b));
}

TEST_F(Checkpoint, ASettledRunStopsAtTheSameStepAfterARestart) {
  // [loading.settle] ends a run once its probes have been still over a
  // whole window. The window's samples are part of the checkpoint: a run
  // killed before it settled and restarted stops at the very step a
  // straight run stops at, not a window later. The pull-out's free end is
  // "still" within 1 m, so the run ends once 0.3 ms of samples are in.
  const std::vector<std::string> pullOut = {
      "run", DEMIX_SOURCE_DIR "/examples/11-pull-out/ha12.toml", "--set", "loading.duration=6e-4", "--set",
      "output.frames=0", "--set", "output.plots=false", "--set", "loading.settle.window=3e-4", "--set",
      "loading.settle.probes=[\"free_end\"]", "--set", "loading.settle.travel=[1]", "--quiet", "--checkpoint-every",
      "400steps"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = pullOut;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  CommandResult straight = demix(with({"-o", "straight"}));
  ASSERT_EQ(straight.status, 0) << straight.err;
  const auto summary = [&](const char* dir) {
    return nlohmann::json::parse(std::ifstream(dir_ / dir / "summary.json"))["result"];
  };
  const long steps = summary("straight")["steps"].get<long>();
  EXPECT_LT(steps, 3253);  // of the 0.6 ms
  EXPECT_GE(summary("straight")["settled_at"].get<double>(), 3e-4);
  const pid_t pid = start(with({"-o", "killed"}));
  const fs::path saved = waitForCheckpoint("killed");
  ASSERT_FALSE(saved.empty());
  kill(pid, SIGKILL);
  wait(pid);
  EXPECT_LT(demix::readCheckpointInfo(saved).step, 1600);  // before the window is full
  CommandResult r = demix(with({"--restart", saved.string()}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("settled at"), std::string::npos) << r.err;
  EXPECT_EQ(summary("killed")["steps"].get<long>(), steps);
  EXPECT_EQ(read("killed/series.csv"), read("straight/series.csv"));
  EXPECT_EQ(demix::checkpointDifference(dir_ / "straight/checkpoint.h5", dir_ / "killed/checkpoint.h5"), "");
}
