#include "demix/io/assembly_file.hpp"

#include <fmt/format.h>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "demix/core/error.hpp"
#include "demix/core/file_write.hpp"
#include "demix/geometry/pair_search.hpp"

namespace demix {

namespace {
constexpr const char* kMagic = "demix-assembly";
constexpr int kVersion = 2;  // 2 adds the meshed volume; 1 is still read
constexpr double kHeavyOverlap = 0.5;   // centres closer than this x (R_I + R_J): an error
constexpr double kMarkedOverlap = 0.95; // ... than this: a warning
constexpr double kFarthest = 1e9;       // [m]: no structure lies farther from the origin
constexpr double kLeastFraction = 0.3;  // a padding's solid fraction is about 0.6; far below: a wrong volume
}  // namespace

void checkOverlaps(const Assembly& a, const std::function<std::string(std::size_t)>& where) {
  // Padded assemblies overlap by at most their tolerance (1e-4 of R_I + R_J).
  // One search for the marked pairs; the heavy ones are among them.
  const auto marked = findPairs(a.center, a.radius, kMarkedOverlap);
  std::size_t heavy = 0, first = marked.size();
  for (std::size_t k = 0; k < marked.size(); ++k) {
    const auto [i, j] = marked[k];
    if ((a.center[i] - a.center[j]).norm() < kHeavyOverlap * (a.radius[i] + a.radius[j]) && heavy++ == 0) first = k;
  }
  if (heavy > 0) {
    const auto [i, j] = marked[first];
    const double d = (a.center[i] - a.center[j]).norm();
    throw InputError(fmt::format("{}: spheres {} and {} ({}) {}: their centres are {:.3g} m apart against radii "
                                 "{:.3g} and {:.3g} m ({} such pair{}); an assembly's spheres may touch, not overlap "
                                 "by half",
                                 where(i), i + 1, j + 1, where(j), d == 0 ? "lie at one centre" : "overlap heavily", d,
                                 a.radius[i], a.radius[j], heavy, heavy > 1 ? "s" : ""));
  }
  if (!marked.empty()) {
    const auto [i, j] = marked.front();
    fmt::print(stderr, "demix: warning: {}: spheres {} and {} ({}) overlap by more than 5 % of their radii sum ({} "
               "such pair{}); links there start prestressed\n",
               where(i), i + 1, j + 1, where(j), marked.size(), marked.size() > 1 ? "s" : "");
  }
}

void saveAssembly(const Assembly& a, const std::string& path) {
  TextFile out(path);
  out.print("{} {}\n", kMagic, kVersion);
  out.print("# the meshed volume the spheres fill [m^3] (0: not known); the DE masses come from it\n");
  out.print("volume {}\n", a.volume);
  out.print("# spheres: x y z radius [m], group (physical volume tag)\n");
  out.print("count {}\n", a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    out.print("{} {} {} {} {}\n", a.center[i].x(), a.center[i].y(), a.center[i].z(), a.radius[i], a.group[i]);
  out.close();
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
  if (!next()) fail("empty file, expected '" + std::string(kMagic) + " 2'");
  bool fileVersion1 = false;
  {
    std::istringstream h(line);
    std::string magic;
    int version = 0;
    h >> magic >> version;
    if (magic != kMagic) fail("not a demix assembly file (expected first line '" + std::string(kMagic) + " 2')");
    if (version < 1 || version > kVersion)
      fail("unsupported assembly file version " + std::to_string(version) + " (this demix reads 1 and 2)");
    if (version == 1) fileVersion1 = true;
  }
  double volume = 0;
  long volumeLine = 0;
  if (!fileVersion1) {
    if (!next()) fail("expected 'volume V'");
    volumeLine = lineNo;
    std::istringstream h(line);
    std::string word;
    h >> word >> volume;
    if (word != "volume" || h.fail() || !(volume >= 0) || !std::isfinite(volume))
      fail("expected 'volume V' with V >= 0 [m^3] (0: not known)");
  }
  if (!next()) fail("expected 'count N'");
  std::size_t count = 0;
  {
    std::istringstream h(line);
    std::string word;
    long long n = -1;
    h >> word >> n;
    if (word != "count" || h.fail() || n < 0) fail("expected 'count N' with N >= 0");
    // A sphere line holds at least 10 bytes ("0 0 0 1 0\n"): a count the
    // file cannot hold is a damaged file, not a reason to reserve memory.
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    if (!ec && std::uintmax_t(n) > bytes / 10)
      fail(fmt::format("count {} is more spheres than a file of {} bytes can hold", n, bytes));
    count = std::size_t(n);
  }
  Assembly a;
  std::vector<long> lineOf;  // for messages naming spheres
  lineOf.reserve(count);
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
    if (std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2]), v[3]}) > kFarthest)
      fail("coordinates and radius must lie within 1e9 m of the origin");
    a.add({v[0], v[1], v[2]}, v[3], g);
    lineOf.push_back(lineNo);
  }
  if (next()) fail("more spheres than the announced count " + std::to_string(count));
  if (volume > 0) {
    const double fraction = a.sphereVolume() / volume;
    lineNo = volumeLine;  // the message names the volume's line
    if (!(fraction >= kLeastFraction && fraction <= 1))
      fail(fmt::format("the spheres fill {:.3g} of the volume {:g} m^3, where a padding fills {} to 1; give the "
                       "volume they were padded in (0: not known)",
                       fraction, volume, kLeastFraction));
  }
  a.volume = volume;
  checkOverlaps(a, [&](std::size_t i) { return path + ":" + std::to_string(lineOf[i]); });
  return a;
}

}  // namespace demix
