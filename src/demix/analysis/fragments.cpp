#include "demix/analysis/fragments.hpp"

#include <algorithm>
#include <numeric>

namespace demix {

namespace {

template <class Counts>
std::vector<double> shareOfLinks(const CohesiveLinks& l, std::size_t n, Counts counts) {
  std::vector<double> d(n, 0.0);
  if (!l.canBreak()) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const int a = l.adjacencyStart[i], b = l.adjacencyStart[i + 1];
    if (b == a) continue;
    int broken = 0;
    for (int e = a; e < b; ++e) broken += counts(l.fracture.broken[l.adjacency[e] >> 1]);
    d[i] = double(broken) / double(b - a);
  }
  return d;
}

}  // namespace

std::vector<double> damagePerParticle(const CohesiveLinks& l, std::size_t n) {
  return shareOfLinks(l, n, [](std::uint8_t b) { return b != kIntact; });
}

std::vector<double> damagePerParticle(const CohesiveLinks& l, std::size_t n, LinkBreak how) {
  return shareOfLinks(l, n, [how](std::uint8_t b) { return b == how; });
}

namespace {

// The k-core: DEs peeled off, one after another, while they keep fewer than
// k intact links to DEs still in; what is left does not depend on the order.
std::vector<char> coreMembers(const CohesiveLinks& l, std::size_t n, int k) {
  std::vector<char> in(n, 1);
  if (k <= 1) return in;
  auto intact = [&](int link) { return !(l.canBreak() && l.fracture.broken[link]); };
  std::vector<int> degree(n, 0), queue;
  for (std::size_t m = 0; m < l.size(); ++m)
    if (intact(int(m))) ++degree[l.ends[m][0]], ++degree[l.ends[m][1]];
  for (std::size_t i = 0; i < n; ++i)
    if (degree[i] < k) in[i] = 0, queue.push_back(int(i));
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    for (int e = l.adjacencyStart[i]; e < l.adjacencyStart[i + 1]; ++e) {
      const int link = l.adjacency[e] >> 1;
      if (!intact(link)) continue;
      const int j = l.ends[link][0] == i ? l.ends[link][1] : l.ends[link][0];
      if (in[j] && --degree[j] < k) in[j] = 0, queue.push_back(j);
    }
  }
  return in;
}

}  // namespace

Fragments findFragments(const CohesiveLinks& l, const std::vector<double>& mass, int minLinks) {
  const std::size_t n = mass.size();
  const std::vector<char> in = coreMembers(l, n, minLinks);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t k = 0; k < l.size(); ++k) {
    if (l.canBreak() && l.fracture.broken[k]) continue;
    if (!in[l.ends[k][0]] || !in[l.ends[k][1]]) continue;
    int a = root(l.ends[k][0]), b = root(l.ends[k][1]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the smallest index
  }
  std::vector<int> rootIndex(n, -1);
  std::vector<std::size_t> sizes;
  std::vector<double> masses;
  std::vector<int> firstMember;
  std::vector<int> provisional(n, -1);
  Fragments f;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in[i]) {
      ++f.peeled;
      continue;
    }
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
  for (std::size_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = int(k);
    f.size.push_back(sizes[order[k]]);
    f.mass.push_back(masses[order[k]]);
  }
  f.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) f.id[i] = provisional[i] < 0 ? -1 : rank[provisional[i]];
  return f;
}

Fragments findFragments(const CohesiveLinks& l, const Particles& p, int minLinks) {
  Fragments f = findFragments(l, p.mass, minLinks);
  f.centre.assign(f.n_fragments(), Vec3::Zero());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (f.id[i] >= 0) f.centre[f.id[i]] += p.mass[i] * p.position[i];
  for (std::size_t k = 0; k < f.n_fragments(); ++k)
    if (f.mass[k] > 0) f.centre[k] /= f.mass[k];
  return f;
}

FragmentTables fragmentTables(const CohesiveLinks& l, const Particles& p) {
  FragmentTables t{findFragments(l, p), findFragments(l, p, kCoreLinks)};
  t.seed.id.clear();
  t.core.id.clear();
  return t;
}

}  // namespace demix
