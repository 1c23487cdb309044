#pragma once
// One function per subcommand; each returns the exit status.
#include <string>
#include <vector>

namespace demix::cli {

struct CommonArgs {
  std::string scenario, output;
  std::vector<std::string> overrides;
  double maxMemoryGiB = 8;  ///< --max-memory: the size guard's limit
  std::string checkpointEvery;  ///< run --checkpoint-every: "1e-3" [s of simulated time] or "500steps"
  std::string restart;          ///< run --restart: the checkpoint to go on from
};

int pack(const CommonArgs& a);
int run(const CommonArgs& a);
int calibrate(const CommonArgs& a);
int metrics(const std::string& assembly, const std::string& mesh, double range);

}  // namespace demix::cli
