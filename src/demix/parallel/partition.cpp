#include "demix/parallel/partition.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace demix {

namespace {

void bisect(const std::vector<Vec3>& x, const std::vector<double>& w, std::vector<int>& ids, std::size_t begin,
            std::size_t end, int firstPart, int parts, std::vector<int>& part) {
  if (parts == 1) {
    for (std::size_t k = begin; k < end; ++k) part[ids[k]] = firstPart;
    return;
  }
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (std::size_t k = begin; k < end; ++k) lo = lo.cwiseMin(x[ids[k]]), hi = hi.cwiseMax(x[ids[k]]);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  // Sorted along the axis, ties by index: a total order, so the same cut everywhere.
  std::sort(ids.begin() + long(begin), ids.begin() + long(end), [&](int a, int b) {
    return x[a][axis] < x[b][axis] || (x[a][axis] == x[b][axis] && a < b);
  });
  const int left = parts / 2;
  double total = 0;
  for (std::size_t k = begin; k < end; ++k) total += w[ids[k]];
  const double target = total * left / parts;
  std::size_t cut = begin;
  double acc = 0;
  while (cut < end && acc + 0.5 * w[ids[cut]] < target) acc += w[ids[cut++]];
  // Each side keeps at least as many points as it has parts.
  cut = std::clamp(cut, begin + std::size_t(left), end - std::size_t(parts - left));
  bisect(x, w, ids, begin, cut, firstPart, left, part);
  bisect(x, w, ids, cut, end, firstPart + left, parts - left, part);
}

}  // namespace

std::vector<int> bisectCoordinates(const std::vector<Vec3>& points, const std::vector<double>& weight, int parts) {
  if (parts < 1) throw std::invalid_argument("bisectCoordinates: parts must be at least 1");
  if (points.size() < std::size_t(parts) || weight.size() != points.size())
    throw std::invalid_argument("bisectCoordinates: fewer points than parts, or a weight missing");
  std::vector<int> ids(points.size()), part(points.size(), 0);
  std::iota(ids.begin(), ids.end(), 0);
  bisect(points, weight, ids, 0, points.size(), 0, parts, part);
  return part;
}

}  // namespace demix
