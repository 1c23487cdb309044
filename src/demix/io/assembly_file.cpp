#include "demix/io/assembly_file.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "demix/core/error.hpp"

namespace demix {

namespace {
constexpr const char* kMagic = "demix-assembly";
constexpr int kVersion = 1;
}  // namespace

void saveAssembly(const Assembly& a, const std::string& path) {
  auto out = fmt::output_file(path);
  out.print("{} {}\n", kMagic, kVersion);
  out.print("# spheres: x y z radius [m], group (physical volume tag)\n");
  out.print("count {}\n", a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    out.print("{} {} {} {} {}\n", a.center[i].x(), a.center[i].y(), a.center[i].z(), a.radius[i], a.group[i]);
}

Assembly loadAssembly(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": assembly file not found or not readable");
  std::string line;
  long lineNo = 0;
  auto fail = [&](const std::string& what) { throw InputError(path + ":" + std::to_string(lineNo) + ": " + what); };
  auto next = [&]() {
    while (std::getline(in, line)) {
      ++lineNo;
      if (!line.empty() && line[0] != '#') return true;
    }
    return false;
  };
  if (!next()) fail("empty file, expected '" + std::string(kMagic) + " 1'");
  {
    std::istringstream h(line);
    std::string magic;
    int version = 0;
    h >> magic >> version;
    if (magic != kMagic) fail("not a demix assembly file (expected first line '" + std::string(kMagic) + " 1')");
    if (version != kVersion) fail("unsupported assembly file version " + std::to_string(version) + " (this demix reads 1)");
  }
  if (!next()) fail("expected 'count N'");
  std::size_t count = 0;
  {
    std::istringstream h(line);
    std::string word;
    h >> word >> count;
    if (word != "count" || h.fail()) fail("expected 'count N'");
  }
  Assembly a;
  a.center.reserve(count);
  a.radius.reserve(count);
  a.group.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (!next()) fail("file ends after " + std::to_string(i) + " of " + std::to_string(count) + " spheres");
    double v[4];
    int g = 0;
    const char* p = line.data();
    const char* end = line.data() + line.size();
    for (double& x : v) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      auto r = std::from_chars(p, end, x);
      if (r.ec != std::errc()) fail("expected 'x y z radius group' (five numbers)");
      p = r.ptr;
    }
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    auto r = std::from_chars(p, end, g);
    if (r.ec != std::errc()) fail("expected 'x y z radius group' (five numbers)");
    if (!(v[3] > 0) || !std::isfinite(v[0] + v[1] + v[2] + v[3])) fail("radius must be positive and coordinates finite");
    a.add({v[0], v[1], v[2]}, v[3], g);
  }
  if (next()) fail("more spheres than the announced count " + std::to_string(count));
  return a;
}

}  // namespace demix
