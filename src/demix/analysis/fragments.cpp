#include "demix/analysis/fragments.hpp"

#include <algorithm>
#include <numeric>

namespace demix {

std::vector<double> damagePerParticle(const CohesiveLinks& l, std::size_t n) {
  std::vector<double> d(n, 0.0);
  if (!l.fracture.enabled) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const int a = l.adjacencyStart[i], b = l.adjacencyStart[i + 1];
    if (b == a) continue;
    int broken = 0;
    for (int e = a; e < b; ++e) broken += l.fracture.broken[l.adjacency[e] >> 1];
    d[i] = double(broken) / double(b - a);
  }
  return d;
}

Fragments findFragments(const CohesiveLinks& l, const std::vector<double>& mass) {
  const std::size_t n = mass.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t k = 0; k < l.size(); ++k) {
    if (l.fracture.enabled && l.fracture.broken[k]) continue;
    int a = root(l.ends[k][0]), b = root(l.ends[k][1]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the smallest index
  }
  std::vector<int> rootIndex(n, -1);
  std::vector<std::size_t> sizes;
  std::vector<double> masses;
  std::vector<int> firstMember;
  std::vector<int> provisional(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int r = root(int(i));
    if (rootIndex[r] < 0) {
      rootIndex[r] = int(sizes.size());
      sizes.push_back(0);
      masses.push_back(0);
      firstMember.push_back(int(i));
    }
    provisional[i] = rootIndex[r];
    ++sizes[rootIndex[r]];
    masses[rootIndex[r]] += mass[i];
  }
  std::vector<int> order(sizes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return sizes[a] != sizes[b] ? sizes[a] > sizes[b] : firstMember[a] < firstMember[b];
  });
  std::vector<int> rank(order.size());
  Fragments f;
  for (std::size_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = int(k);
    f.size.push_back(sizes[order[k]]);
    f.mass.push_back(masses[order[k]]);
  }
  f.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) f.id[i] = rank[provisional[i]];
  return f;
}

}  // namespace demix
