#pragma once
// The force contributors, one file each in this folder; table.cpp orders them.
#include "demix/model/force_contributor.hpp"

namespace demix {
// How the links' records are saved in checkpoints: rows of doubles.
template <>
struct RowLayout<LinkState> : DoublesRow<LinkState> {};
template <>
struct RowLayout<LinkForces> : DoublesRow<LinkForces> {};
}  // namespace demix

namespace demix::forces {

extern const ForceContributor kCohesiveLinks;  // cohesive_links.cpp
extern const ForceContributor kContacts;       // contacts.cpp
extern const ForceContributor kPlatens;        // platens.cpp
extern const ForceContributor kFeInternal;     // fe_internal.cpp
extern const ForceContributor kFeContact;      // fe_contact.cpp
extern const ForceContributor kBarContact;     // bar_contact.cpp
extern const ForceContributor kBond;          // bond.cpp
extern const ForceContributor kGravity;        // gravity.cpp
extern const ForceContributor kDamping;        // damping.cpp

/// Add to F[i], T[i] for i in [begin, end) what pair interactions listed in
/// CSR form (entries pair * 2 + side, side 1 when the particle is J) exert,
/// in the fixed order of each particle's list: links and contacts share it.
/// `moment` (or null): pure moments per pair, M on I and -M on J (rolling
/// resistance), gathered in the same pass. `live` (or null): 0 for pairs
/// whose force and moment are zero, skipped without reading them.
void addPairForces(std::size_t begin, std::size_t end, const int* start, const int* adjacency, const LinkForces* f,
                   const double* shareI, const Vec3* moment, Vec3* F, Vec3* T, const std::uint8_t* live = nullptr);

}  // namespace demix::forces
