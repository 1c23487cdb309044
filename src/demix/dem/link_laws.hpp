#pragma once
// The link laws, one table: a law is a kernel that updates every link of a
// batch (its forces and its history) from the particles' motion, written
// in its own file under laws/, plus one line in link_laws.cpp.
#include <span>
#include <string_view>

#include "demix/dem/cohesive_links.hpp"

namespace demix {

struct LinkLawKernel {
  LinkLaw law;
  const char* name;  ///< as users and files call it (material.law)
  /// What it can do: its links break (they keep LinkFracture's arrays and
  /// hand broken pairs to the contacts), soften before breaking, and scale
  /// their strengths with the strain rate (material.strain_rate_*).
  bool breaks, softens, rateDependent;
  /// Forces at t of links [0, n) into l.forces, histories advanced over dt;
  /// parallel over links, each writing only its own entries.
  void (*update)(CohesiveLinks& l, const Particles& p, double dt);
};

std::span<const LinkLawKernel> linkLaws();
const LinkLawKernel& linkLaw(LinkLaw law);
/// The law called `name`, or null.
const LinkLawKernel* linkLawNamed(std::string_view name);

// The kernels (laws/elastic_link.cpp, laws/concrete_link.cpp, laws/brittle_link.cpp).
void updateElasticLinks(CohesiveLinks& l, const Particles& p, double dt);
void updateBrittleLinks(CohesiveLinks& l, const Particles& p, double dt);
void updateConcreteLinks(CohesiveLinks& l, const Particles& p, double dt);
/// The same, every link through the whole law one after the other, where
/// updateConcreteLinks vectorises the common case across links: the
/// reference it must match bit for bit (tests, bench_link_layout).
void updateConcreteLinksLinkByLink(CohesiveLinks& l, const Particles& p, double dt);

}  // namespace demix
