#include "demix/dem/contacts.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "demix/core/exact_sum.hpp"
#include "demix/geometry/pair_search.hpp"

namespace demix {

std::size_t Contacts::n_active() const {
  return std::size_t(std::count_if(forces.begin(), forces.end(), [](const LinkForces& f) { return f.normalForce < 0; }));
}

double Contacts::frictionEnergy() const {
  ExactSum e(frictionWorkBefore);
  for (double w : frictionWork) e.add(w);
  return e.value();
}

namespace {
// The two largest of a set of values (squared displacements): the same
// whatever the order they come in, so on any number of threads.
struct TwoLargest {
  double first = 0, second = 0;
  void add(double d) {
    if (d > first) {
      second = first;
      first = d;
    } else if (d > second) {
      second = d;
    }
  }
};
#pragma omp declare reduction(twoLargest : TwoLargest : omp_out.add(omp_in.first), omp_out.add(omp_in.second))
}  // namespace

void updateContactList(Contacts& c, const Particles& p, const CohesiveLinks& links, bool force) {
  if (!force && !c.positionAtBuild.empty()) {
    // A pair left out was more than the skin apart: it can touch only once
    // its two DEs have moved more than the skin between them, which takes
    // the two largest moves' sum past it (one fast fragment alone, half as
    // often as twice the largest would).
    TwoLargest moved;
    const auto n = std::ptrdiff_t(p.size());
#pragma omp parallel for schedule(static) reduction(twoLargest : moved)
    for (std::ptrdiff_t i = 0; i < n; ++i) moved.add((p.position[i] - c.positionAtBuild[i]).squaredNorm());
    if (std::sqrt(moved.first) + std::sqrt(moved.second) < c.params.skin) return;
  }
  rebuildContactList(c, p, links, findPairs(p.position, p.radius, 1.0, c.params.skin));
}

void rebuildContactList(Contacts& c, const Particles& p, const CohesiveLinks& links,
                        std::vector<std::array<int, 2>> pairs) {
  // Linked pairs stay listed with their link: the force loop skips them
  // while the link holds, so a link that breaks needs no rebuild.
  std::vector<std::array<int, 2>>& kept = pairs;
  // Each pair's link, state and carried shear history are its own: fixed
  // blocks of pairs, on any thread, give the same lists.
  constexpr std::ptrdiff_t kBlock = 1024;
  const auto n = std::ptrdiff_t(kept.size()), nOld = std::ptrdiff_t(c.pairs.size());
  std::vector<int> linkOf(kept.size(), -1);
  std::vector<LinkState> state(kept.size());
  std::vector<double> share(kept.size());
  std::vector<Vec3> rolling(c.params.rolling.enabled() ? kept.size() : 0, Vec3::Zero());
  std::vector<Vec3> rollingSpring(c.rollingDamped() ? kept.size() : 0, Vec3::Zero());
  std::vector<std::uint8_t> live(kept.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < n; b += kBlock) {
    // Both lists are sorted: the block's first pair is looked up, the rest followed.
    std::ptrdiff_t old = std::lower_bound(c.pairs.begin(), c.pairs.end(), kept[b]) - c.pairs.begin();
    for (std::ptrdiff_t k = b; k < std::min(n, b + kBlock); ++k) {
      auto [i, j] = kept[k];
      for (int e = links.adjacencyStart[i]; e < links.adjacencyStart[i + 1]; ++e) {
        const int l = links.adjacency[e] >> 1;
        if (links.ends[l][0] == i && links.ends[l][1] == j) linkOf[k] = l;
      }
      live[k] = pairActsAsContact(links, linkOf[k]);
      const double sum = p.radius[i] + p.radius[j];
      LinkStiffness s = linkStiffness(c.params.stiffness, p.radius[i], p.radius[j], sum);
      state[k] = {s.normal, s.shear, sum, Vec3::Zero()};
      share[k] = p.radius[i] / sum;
      while (old < nOld && c.pairs[old] < kept[k]) ++old;
      if (old < nOld && c.pairs[old] == kept[k]) {  // listed before: its shear history goes on
        state[k].shearForce = c.state[old].shearForce;
        if (!rolling.empty() && old < std::ptrdiff_t(c.rolling.size())) rolling[k] = c.rolling[old];
        if (!rollingSpring.empty() && old < std::ptrdiff_t(c.rollingSpring.size()))
          rollingSpring[k] = c.rollingSpring[old];
      }
    }
  }
  c.frictionWorkBefore = c.frictionEnergy();
  c.frictionWork.assign(kept.size(), 0.0);
  c.pairs = std::move(kept);
  c.link = std::move(linkOf);
  c.live = std::move(live);
  c.state = std::move(state);
  c.shareI = std::move(share);
  c.rolling = std::move(rolling);
  c.rollingSpring = std::move(rollingSpring);
  c.forces.assign(c.pairs.size(), LinkForces{0.0, Vec3::Zero(), Vec3::Zero()});
  buildAdjacency(c.pairs, p.size(), c.adjacencyStart, c.adjacency);
  c.positionAtBuild = p.position;
  ++c.builds;
}

}  // namespace demix
