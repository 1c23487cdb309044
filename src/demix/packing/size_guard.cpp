#include "demix/packing/size_guard.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "demix/core/error.hpp"
#include "demix/core/stage.hpp"

namespace demix {

namespace {
// Peak resident memory, measured (docs/reliability.md) and then taken about
// four times larger: an elastic run held 530 B per DE (21,125 DEs), a
// padding 280 B per tetrahedron after meshing (324k tets); Gmsh's own peak
// while meshing and a run's contacts and frames come on top. The process
// itself (Gmsh, VTK, the libraries) holds about 85 MB.
constexpr double kBytesPerTet = 2000;
constexpr double kBytesPerParticle = 2000;
constexpr double kBaseBytes = 100e6;
constexpr double kTetsPerCube = 6;          // tets per h^3 of volume (a cube cut in six)
constexpr double kSolidFraction = 0.66;     // of our packings
constexpr double kMillimetreHint = 20;      // [m]: larger structures get a warning
}  // namespace

SizeEstimate estimateSize(double volume, double elementSize, double meanRadius, double knownTets) {
  SizeEstimate e;
  e.tets = knownTets > 0 ? knownTets : elementSize > 0 ? kTetsPerCube * volume / std::pow(elementSize, 3) : 0;
  if (meanRadius > 0) e.particles = kSolidFraction * volume / (4.0 / 3.0 * std::numbers::pi * std::pow(meanRadius, 3));
  e.bytes = kBaseBytes + kBytesPerTet * e.tets + kBytesPerParticle * e.particles;
  return e;
}

SizeEstimate estimateRunSize(double particles) {
  SizeEstimate e;
  e.particles = particles;
  e.bytes = kBaseBytes + kBytesPerParticle * particles;
  return e;
}

void guardSize(const SizeEstimate& e, double limitBytes, const std::string& what) {
  noteMemoryEstimate(e.bytes, limitBytes);  // for the message if memory runs out all the same
  if (std::isfinite(e.bytes) && e.bytes <= limitBytes) return;
  auto count = [](double n) { return std::isfinite(n) && n < 1e15 ? fmt::format("{:.3g}", n) : std::string("too many"); };
  throw InputError(fmt::format("{} asks for about {} tetrahedra and {} DEs, which needs about {} GiB; the limit is "
                               "{:.3g} GiB. Coarsen it, or raise the limit with --max-memory GIB",
                               what, count(e.tets), count(e.particles), count(e.bytes / (1 << 30)),
                               limitBytes / (1 << 30)));
}

std::string unitsWarning(double largestExtent) {
  if (!(largestExtent > kMillimetreHint)) return "";
  return fmt::format("the structure is {:.4g} m across: lengths are in metres; if you meant millimetres, divide them "
                     "by 1000", largestExtent);
}

}  // namespace demix
