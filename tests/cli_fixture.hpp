#pragma once
// The command line as a user runs it: each test gets a fresh folder as its
// working directory, and demix starts from an argument vector (no shell, so
// an argument is passed exactly as written, quotes and all).
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace demix::test_support {

struct CommandResult {
  int status;       ///< exit status, or 128 + signal
  std::string err;  ///< what it printed on stderr
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("demix_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// demix with `args` in the test folder; stdout to stdout.txt, stderr to `errFile`.
  pid_t start(const std::vector<std::string>& args, const std::string& errFile = "stderr.txt") {
    std::vector<std::string> all = {DEMIX_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    const std::string out = (dir_ / "stdout.txt").string(), err = (dir_ / errFile).string();
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addchdir_np(&fa, dir_.c_str());
    pid_t pid = -1;
    if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&fa);
    return pid;
  }
  CommandResult wait(pid_t pid, const std::string& errFile = "stderr.txt") {
    int st = 0;
    waitpid(pid, &st, 0);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), read(errFile)};
  }
  CommandResult demix(const std::vector<std::string>& args) { return wait(start(args)); }
  /// Words split on blanks; '...' quotes a word as the shell would (no other expansion).
  CommandResult demix(const std::string& line) {
    std::vector<std::string> args;
    std::string word;
    bool inWord = false, quoted = false;
    for (char c : line) {
      if (quoted) {
        if (c == '\'') quoted = false;
        else word += c;
      } else if (c == '\'') {
        quoted = inWord = true;
      } else if (c == ' ' || c == '\t' || c == '\n') {
        if (inWord) args.push_back(word), word.clear(), inWord = false;
      } else {
        word += c;
        inWord = true;
      }
    }
    if (inWord) args.push_back(word);
    return demix(args);
  }
  void write(const std::string& name, const std::string& text) {
    std::filesystem::create_directories((dir_ / name).parent_path());
    std::ofstream(dir_ / name) << text;
  }
  std::string read(const std::string& name) const {
    std::ifstream in(dir_ / name);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  std::filesystem::path dir_;
};

/// Columns of a CSV file with a header (series.csv) by name, as numbers;
/// a name the header lacks fails the test.
inline std::vector<std::vector<double>> csvColumns(const std::filesystem::path& file,
                                                   const std::vector<std::string>& names) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  std::vector<std::size_t> at;
  for (const auto& n : names) {
    at.push_back(std::size_t(std::find(header.begin(), header.end(), n) - header.begin()));
    EXPECT_LT(at.back(), header.size()) << file << " has no column " << n;
  }
  std::vector<std::vector<double>> out(names.size());
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream r(line);
    for (std::string c; std::getline(r, c, ',');) row.push_back(c);
    for (std::size_t k = 0; k < names.size(); ++k)
      out[k].push_back(at[k] < row.size() ? std::strtod(row[at[k]].c_str(), nullptr) : NAN);
  }
  return out;
}

}  // namespace demix::test_support
