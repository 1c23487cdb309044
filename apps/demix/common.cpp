#include "common.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "demix/core/child_process.hpp"
#include "demix/core/error.hpp"
#include "demix/core/interrupt.hpp"
#include "demix/io/assembly_file.hpp"
#include "demix/io/summary.hpp"
#include "demix/mesh/gmsh_mesher.hpp"
#include "demix/packing/size_guard.hpp"
#include "demix/packing/sphere_padder.hpp"

namespace fs = std::filesystem;

namespace demix::cli {

void printNote(const std::string& text) {
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1)
    fmt::print(stderr, "demix: {}\n", text.substr(begin, end - begin));
  fmt::print(stderr, "demix: {}\n", text.substr(begin));
}

Assembly obtainAssembly(const Scenario& s, const CommonArgs& args, TetMesh& mesh, nlohmann::json& info) {
  return demix::obtainAssembly(s, args.maxMemoryGiB, mesh, info, printNote);
}

Scenario scenarioOf(const CommonArgs& args) {
  Scenario s = loadScenario(args.scenario, args.overrides);
  for (const auto& w : s.warnings) fmt::print(stderr, "demix: warning: {}\n", w);
  return s;
}

std::string outputDirectory(const Scenario& s, const CommonArgs& args) {
  return args.output.empty() ? s.output.directory : args.output;
}

}  // namespace demix::cli
