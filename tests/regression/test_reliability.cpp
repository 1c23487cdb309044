// What a user can get wrong, and what demix must never do back: delete a
// file it did not write, run a shell command from a path, crash, mesh past
// the machine's memory, or fail without saying where. One test per class
// of mistake (docs/reliability.md).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_fixture.hpp"

namespace fs = std::filesystem;
using demix::test_support::CommandResult;

namespace {

class Reliability : public demix::test_support::CliTest {
 protected:
  // A padding job of about a second.
  void smallBox(const std::string& name = "box.toml", const std::string& extra = "") {
    write(name, "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n" + extra +
                    "[output]\ndirectory = \"out\"\nplots = false\n");
  }
  // A compression run long enough to be interrupted: about 160 s on 2 cores, always killed long before.
  void longRun(const std::string& name) {
    write(name, "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n"
                "[material]\ndensity = 2400\nyoung_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = 3\n"
                "gamma = 3\n[loading]\ntest = \"compression\"\ntransits = 5000\n"
                "[output]\ndirectory = \"out\"\nplots = false\nframes = 2\n");
  }
  bool stagingExists() const {
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().find(".demix-staging-") != std::string::npos) return true;
    return false;
  }
  void waitForStaging() {
    for (int i = 0; i < 400 && !stagingExists(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // into the time loop
  }
  static void expectError(const CommandResult& r, const std::string& part) {
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << "expected '" << part << "' in: " << r.err;
  }
};

}  // namespace

TEST_F(Reliability, OutputIsNeverTheWorkingDirectoryOrTheScenariosFolder) {
  smallBox();
  write("notes.txt", "mine");
  expectError(demix("pack box.toml -o ."), "working directory");
  expectError(demix("pack box.toml -o ./"), "working directory");
  expectError(demix("pack box.toml -o .."), "working directory");
  write("case/box.toml", read("box.toml"));
  expectError(demix({"pack", "case/box.toml", "-o", "case"}), "scenario's own folder");
  EXPECT_EQ(read("notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(dir_ / "case/box.toml"));
}

TEST_F(Reliability, AFolderLookingLikeAResultIsNotReplaced) {
  smallBox();
  write("out/summary.json", "{\"mine\": 1}");  // a summary.json alone does not make a demix result
  expectError(demix("pack box.toml"), "demix did not write");
  EXPECT_EQ(read("out/summary.json"), "{\"mine\": 1}");
  write("out.partial/keep.txt", "mine");  // nor is a folder named like the old staging folder demix's
  fs::remove_all(dir_ / "out");
  ASSERT_EQ(demix("pack box.toml").status, 0);
  EXPECT_EQ(read("out.partial/keep.txt"), "mine");
}

TEST_F(Reliability, AUsersNotesInAResultAreNeverDeleted) {
  smallBox();
  ASSERT_EQ(demix("pack box.toml").status, 0);
  write("out/notes.txt", "what I saw");
  expectError(demix("pack box.toml"), "notes.txt");
  EXPECT_EQ(read("out/notes.txt"), "what I saw");
  EXPECT_TRUE(fs::exists(dir_ / "out/assembly.dea"));  // the earlier result is whole
  fs::remove(dir_ / "out/notes.txt");
  ASSERT_EQ(demix("pack box.toml --set packing.seed=2").status, 0);  // a clean result is replaced
  auto j = nlohmann::json::parse(read("out/summary.json"));
  EXPECT_EQ(j["padding"]["seed"], 2);
}

TEST_F(Reliability, TrailingSlashKeepsTheNewResult) {
  smallBox();
  ASSERT_EQ(demix("pack box.toml -o res/").status, 0);
  ASSERT_EQ(demix("pack box.toml -o res/ --set packing.seed=3").status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "res/assembly.dea"));
  EXPECT_EQ(nlohmann::json::parse(read("res/summary.json"))["padding"]["seed"], 3);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) entries += e.path().filename().string().rfind("res", 0) == 0;
  EXPECT_EQ(entries, 1);  // no staging or moved-aside folder left
}

TEST_F(Reliability, APathWithAQuoteReachesNoShell) {
  // With plots on, the output path goes to the plot script: it must arrive as one argument.
  write("plot.toml", "[geometry]\nshape = \"box\"\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n");
  const std::string evil = "it's'; touch INJECTED; echo '";
  CommandResult r = demix({"pack", "plot.toml", "-o", evil});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "INJECTED"));
  EXPECT_TRUE(fs::exists(dir_ / evil / "assembly.dea"));
}

TEST_F(Reliability, ASecondRunOnTheSameTargetIsRefusedAndSignalsEndCleanly) {
  longRun("long.toml");
  const pid_t first = start({"run", "long.toml"}, "first.txt");
  ASSERT_GT(first, 0);
  waitForStaging();
  expectError(demix("run long.toml"), "another demix run");
  kill(first, SIGINT);
  CommandResult r = wait(first, "first.txt");
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("interrupted by SIGINT"), std::string::npos) << r.err;
  EXPECT_FALSE(stagingExists());
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // SIGTERM the same way; and SIGKILL leaves a staging folder the next run names and removes.
  const pid_t second = start({"run", "long.toml"}, "second.txt");
  waitForStaging();
  kill(second, SIGTERM);
  EXPECT_EQ(wait(second, "second.txt").status, 143);
  EXPECT_FALSE(stagingExists());
  const pid_t third = start({"run", "long.toml"}, "third.txt");
  waitForStaging();
  kill(third, SIGKILL);
  EXPECT_EQ(wait(third, "third.txt").status, 128 + SIGKILL);
  EXPECT_TRUE(stagingExists());
  smallBox("pack.toml");
  CommandResult after = demix("pack pack.toml");
  EXPECT_EQ(after.status, 0) << after.err;
  EXPECT_NE(after.err.find("did not finish"), std::string::npos) << after.err;
  EXPECT_FALSE(stagingExists());
}

TEST_F(Reliability, NonFiniteVectorComponentsAreRefused) {
  for (const char* v : {"[0.04, nan, 0.08]", "[0.04, 0.04, inf]", "[-nan, 0.04, 0.08]"}) {
    write("v.toml", std::string("[geometry]\nshape = \"box\"\nsize = ") + v + "\n");
    expectError(demix("pack v.toml -o out"), "key 'geometry.size'");
  }
  longRun("g.toml");
  expectError(demix("run g.toml --set loading.gravity=[0,0,nan]"), "--set loading.gravity=[0,0,nan]");
  write("z.toml", "[geometry]\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n[material]\ndensity = 2400\n"
                  "young_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = 3\ngamma = 3\n"
                  "[loading]\ntest = \"zones\"\nduration = 1e-4\n"
                  "[[loading.zone]]\nname = \"top\"\nface = \"zmax\"\nthickness = 0.01\ndisplacement = [0, inf, 0]\n");
  expectError(demix("run z.toml -o out"), "component 2 is inf");
}

TEST_F(Reliability, DamagedAssemblyFilesGiveAClearError) {
  write("twin.dea", "demix-assembly 1\ncount 3\n0 0 0 0.01 1\n0.05 0 0 0.01 1\n0 0 0 0.01 1\n");
  expectError(demix("metrics twin.dea"), "twin.dea:3: spheres 1 and 3 (twin.dea:5) lie at one centre");
  write("huge.dea", "demix-assembly 1\ncount 999999999999\n0 0 0 0.01 1\n");
  expectError(demix("metrics huge.dea"), "more spheres than a file of");
  write("negative.dea", "demix-assembly 1\ncount -5\n");
  expectError(demix("metrics negative.dea"), "expected 'count N' with N >= 0");
  write("s.toml", "[packing]\nassembly = \"twin.dea\"\n");
  expectError(demix("pack s.toml -o out"), "lie at one centre");
}

TEST_F(Reliability, MeshesAreCheckedAndNamedByTheirOwnTags) {
  // Five nodes, tets 7 and 9 on the same four nodes (listed twice), tet 8 flat.
  const std::string head = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
                           "5 1 1 0\n$EndNodes\n$Elements\n";
  write("twice.msh", head + "2\n7 4 2 1 1 1 2 3 4\n9 4 2 1 1 4 3 2 1\n$EndElements\n");
  write("flat.msh", head + "2\n7 4 2 1 1 1 2 3 4\n8 4 2 1 1 1 2 3 5\n$EndElements\n");
  write("twice.toml", "[geometry]\nshape = \"mesh_file\"\nfile = \"twice.msh\"\n");
  write("flat.toml", "[geometry]\nshape = \"mesh_file\"\nfile = \"flat.msh\"\n");
  expectError(demix("pack twice.toml -o out"), "element 7 and element 9 have the same four nodes");
  expectError(demix("pack flat.toml -o out"), "element 8 has zero volume");
  // A bad node count crashes Gmsh's own reader (found by fuzz/fuzz_msh): it reads in a child process.
  write("crash.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5MeshFor\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
                     "0 1 1 1\n$EndNodes\n$Elements\n2\n7 4 2 1 1 1 2 3 4\n8 4 2 1 1 2 3 4 5\n$EndElements\n");
  write("crash.toml", "[geometry]\nshape = \"mesh_file\"\nfile = \"crash.msh\"\n");
  expectError(demix("pack crash.toml -o out"), "crash.msh: Gmsh crashed reading this file");
}

TEST_F(Reliability, TooLargeAJobStopsBeforeMeshingWithTheEstimate) {
  write("big.toml", "[geometry]\nshape = \"box\"\nsize = [0.1, 0.1, 0.2]\ntets_per_edge = 1000\n");
  const auto t0 = std::chrono::steady_clock::now();
  CommandResult r = demix("pack big.toml -o out");
  expectError(r, "geometry.tets_per_edge = 1000");
  EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
  // An estimate, not meshing: 1.2e10 tets would take hours; 10 s leaves room for a loaded CI machine.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  // Millimetres for metres: a warning, then the guard.
  write("mm.toml", "[geometry]\nshape = \"box\"\nsize = [100, 100, 200]\n[packing]\nrmin = 3.5e-3\nrmax = 10.5e-3\n");
  CommandResult mm = demix("pack mm.toml -o out");
  expectError(mm, "packing.rmin");
  EXPECT_NE(mm.err.find("if you meant millimetres"), std::string::npos) << mm.err;
  // The limit is the user's to raise: the same small job passes with a generous one.
  smallBox();
  // 0.05 GiB is below the process's own 100 MB of the estimate; 4 GiB is far above this ~1,700-DE job.
  EXPECT_EQ(demix("pack box.toml --max-memory 0.05").status, 2);
  EXPECT_EQ(demix("pack box.toml --max-memory 4").status, 0);
}

TEST_F(Reliability, CommandLineMistakesExitTwoAndGlobalFlagsWorkAnywhere) {
  smallBox();
  for (const char* line : {"", "pack", "frobnicate", "pack box.toml --nope", "pack box.toml --threads 0",
                           "metrics", "pack box.toml -o"})
    EXPECT_EQ(demix(line).status, 2) << line;
  EXPECT_EQ(demix("--help").status, 0);
  EXPECT_EQ(demix("pack box.toml --quiet --threads 1").status, 0);
  CommandResult p = demix("pack box.toml --progress -o out2");
  EXPECT_EQ(p.status, 0) << p.err;
  EXPECT_NE(p.err.find("pad"), std::string::npos);
  expectError(demix("pack box.toml -o out3 --set geometry.colour=1"), "--set geometry.colour=1: key 'geometry.colour'");
}

TEST_F(Reliability, LoadsThatCanNeverActAreSaidSo) {
  const std::string base = "[geometry]\nsize = [0.04, 0.04, 0.08]\ntets_per_edge = 2\n[material]\ndensity = 2400\n"
                           "young_modulus = 30e9\npoisson_ratio = 0.2\nalpha = 4\nbeta = 3\ngamma = 3\n"
                           "[loading]\ntest = \"zones\"\nduration = 2e-5\n[output]\nplots = false\nframes = 0\n";
  write("away.toml", base + "[[loading.platen]]\nname = \"top\"\npoint = [0, 0, 0.08]\nnormal = [0, 0, -1]\n"
                            "velocity = [0, 0, 0.1]\n");
  CommandResult r = demix("run away.toml -o out");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("platen 'top' moves away from the sample"), std::string::npos) << r.err;
  write("late.toml", base + "[[loading.zone]]\nname = \"top\"\nface = \"zmax\"\nthickness = 0.01\n"
                            "displacement = [0, 0, -1e-5]\nstart = 1\n");
  r = demix("run late.toml -o out2");
  EXPECT_NE(r.err.find("zone 'top' starts at 1 s"), std::string::npos) << r.err;
  write("twice.toml", base + "[[loading.zone]]\nname = \"top\"\nface = \"zmax\"\nthickness = 0.01\n"
                             "[[loading.platen]]\nname = \"top\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n");
  expectError(demix("run twice.toml -o out3"), "the name 'top' is already used");
}
