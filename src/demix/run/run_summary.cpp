#include "demix/run/run_summary.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "demix/dem/contacts.hpp"
#include "demix/dem/link_laws.hpp"
#include "demix/fem/fe_model.hpp"

namespace demix {

namespace {
nlohmann::json finiteOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

/// The process's largest resident memory so far [bytes] (Linux gives ru_maxrss in KiB).
double peakMemoryBytes() {
  rusage u{};
  return getrusage(RUSAGE_SELF, &u) == 0 ? 1024.0 * double(u.ru_maxrss) : 0.0;
}
}  // namespace

nlohmann::json materialJson(const MicroMacroParams& m, const DemControls& c) {
  nlohmann::json j = {{"young_modulus", m.youngModulus}, {"poisson_ratio", m.poissonRatio}, {"alpha", m.alpha},
                      {"beta", m.beta},  {"gamma", m.gamma}, {"density", c.density},
                      {"interaction_range", c.interactionRange},
                      {"law", linkLaw(c.fracture ? c.law : LinkLaw::Elastic).name}};
  if (const auto& f = c.fracture) {
    constexpr double deg = 180 / std::numbers::pi;
    j["tensile_strength"] = f->tensileStrength;
    j["cohesion"] = f->cohesion;
    j["friction_angle"] = f->frictionAngle * deg;
    j["contact_friction_angle"] = c.contactFrictionAngle * deg;
    j["softening"] = f->softening;
    j["contact_restitution"] = c.contactRestitution;
    if (c.rolling.enabled()) {
      j["rolling_stiffness"] = c.rolling.stiffness;
      j["rolling_friction"] = c.rolling.friction;
      j["rolling_damping"] = c.rolling.damping;
    }
  }
  return j;
}

nlohmann::json toJson(const LabTestResult& r) {
  nlohmann::json j = {
          {"shear_modulus", r.shearModulus},
          {"stress", r.stress},
          {"strain", r.strain},
          {"kinetic_to_elastic", r.kineticToElastic},
          {"max_kinetic_to_elastic", r.maxKineticToElastic},
          {"time_step", r.timeStep},
          {"critical_time_step", r.criticalTimeStep},
          {"least_critical_time_step", finiteOrNull(r.leastCriticalTimeStep)},
          {"time_step_limited_by", r.timeStepLimit},
          {"steps", r.steps},
          {"duration", r.duration},
          {"particles", r.particles},
          {"links", r.links},
          {"links_per_particle", r.particles ? 2.0 * double(r.links) / double(r.particles) : 0.0},
          {"peak_stress", r.peakStress},
          {"strain_at_peak", r.strainAtPeak},
          {"broken_links", r.brokenLinks},
          {"broken_in_shear", r.brokenInShear},
          {"fragments", r.fragments.seed.n_fragments()},
          {"largest_fragment", r.fragments.seed.size.empty() ? 0 : r.fragments.seed.size[0]},
          {"dissipated_energy", r.dissipated},
          {"strain_tensor",
           {{r.fit.strain(0, 0), r.fit.strain(0, 1), r.fit.strain(0, 2)},
            {r.fit.strain(1, 0), r.fit.strain(1, 1), r.fit.strain(1, 2)},
            {r.fit.strain(2, 0), r.fit.strain(2, 1), r.fit.strain(2, 2)}}}};
  // A test that failed without an elastic sample has no moduli to give.
  if (r.moduliAt != LabTestResult::ModuliAt::Nowhere) {
    j["young_modulus"] = r.youngModulus;
    j["poisson_ratio"] = r.poissonRatio;
  }
  if (r.moduliAt == LabTestResult::ModuliAt::ElasticWindow)
    j["moduli_window"] = {{"up_to_share_of_peak", kElasticWindowShare},
                          {"stress", r.windowStress},
                          {"strain", r.windowStrain}};
  return j;
}

nlohmann::json toJson(const FragmentTables& t) {
  return {{"core_links", kCoreLinks},
          {"core_fragments", t.core.n_fragments()},
          {"largest_core_fragments", t.core.largest(5)},
          {"peeled_off_core", t.core.peeled}};
}

nlohmann::json toJson(const ZoneRunResult& r) {
  const auto vec = [](const Vec3& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  nlohmann::json zones = nlohmann::json::array();
  for (std::size_t z = 0; z < r.zoneNames.size(); ++z)
    zones.push_back({{"name", r.zoneNames[z]},
                     {"particles", r.zoneSizes[z]},
                     {"reaction", vec(r.reactions[z])},
                     {"peak_reaction", r.peakReactions[z]},
                     {"force_travel", vec(r.travels[z])}});
  nlohmann::json platens = nlohmann::json::array();
  for (const auto& w : r.platens)
    platens.push_back({{"name", w.name}, {"reaction", vec(w.reaction)}, {"peak_normal_force", w.peakNormalForce}});
  nlohmann::json drives = nlohmann::json::array();
  for (const auto& d : r.drives)
    drives.push_back({{"name", d.name}, {"reaction", vec(d.reaction)}, {"peak_force", d.peakForce}});
  return {{"zones", zones},
          {"fe_drives", drives},
          {"fe_nodes", r.feNodes},
          {"fe_elements", r.feElements},
          {"fe_contacts", r.feContacts},
          {"bond_links", r.bondLinks},
          {"time_step_limited_by", r.timeStepLimit},
          {"platens", platens},
          {"broken_links", r.brokenLinks},
          {"broken_in_shear", r.brokenInShear},
          {"fragments", r.fragments.seed.n_fragments()},
          {"largest_fragments", r.fragments.seed.largest(5)},
          {"kinetic_energy", r.energies.kinetic},
          {"elastic_energy", r.energies.elastic},
          {"work", r.energies.work},
          {"fracture_energy", r.energies.fracture},
          {"friction_energy", r.energies.friction},
          {"time_step", r.timeStep},
          {"critical_time_step", r.criticalTimeStep},
          {"least_critical_time_step", finiteOrNull(r.leastCriticalTimeStep)},
          {"steps", r.steps},
          {"stopped_after_peak", r.stoppedAfterPeak},
          {"settled_at", r.settledAt >= 0 ? nlohmann::json(r.settledAt) : nlohmann::json()},
          {"particles", r.particles},
          {"links", r.links}};
}

nlohmann::json fePartsJson(const FeModel& fe, std::vector<std::string>& brokenBars) {
  nlohmann::json parts = nlohmann::json::array();
  for (const FePart& part : fe.parts) {  // what each part weighs: a drop mass is checked here
    double mass = 0;
    if (part.body >= 0) mass = fe.bodies[part.body].mass;
    else
      for (int n = part.firstNode; n < part.firstNode + part.nodeCount; ++n) mass += fe.nodes.mass[n];
    nlohmann::json entry{{"name", part.name}, {"mass", mass}};
    if (part.kind == FePart::Kind::Bar) {  // whether it broke: the test's "bars not broken"
      int broken = 0;
      double strain = 0, face = 0;
      for (int e = part.firstElement; e < part.firstElement + part.elementCount; ++e) {
        broken += fe.beams.broken[e] != 0;
        strain = std::max(strain, fe.beams.plasticStrain[e]);
        face = std::max(face, fe.beams.faceStrain[e]);
      }
      entry["broken_elements"] = broken;
      entry["largest_plastic_strain"] = strain;
      entry["largest_face_strain"] = face;
      if (broken) brokenBars.push_back(fmt::format("{} ({} element{})", part.name, broken, broken > 1 ? "s" : ""));
    }
    parts.push_back(entry);
  }
  return parts;
}

nlohmann::json stepTiming(const Model& m, double loopSeconds, std::size_t links, std::string& line) {
  const Model::StepProfile p = m.stepProfile();
  nlohmann::json parts = nlohmann::json::object();
  double inSteps = 0;
  std::string shares;
  const double steps = double(std::max(1L, p.steps));
  for (const auto& [name, s] : p.seconds) inSteps += s;
  const double rest = std::max(0.0, loopSeconds - inSteps);
  for (const auto& [name, s] : p.seconds) {
    parts[name] = s / steps;
    if (s > 0.01 * loopSeconds) shares += fmt::format(", {} {:.0f} %", name, 100 * s / loopSeconds);
  }
  parts["outputs_and_loop"] = rest / steps;
  shares += fmt::format(", outputs and loop {:.0f} %", loopSeconds > 0 ? 100 * rest / loopSeconds : 0.0);
  const double peak = peakMemoryBytes();
  line = fmt::format("{:.1f} s in the loop, {:.3g} ms a step{}; {:.2f} GB of memory at the peak", loopSeconds,
                     1e3 * loopSeconds / steps, shares, peak / 1e9);
  nlohmann::json j = {{"run_seconds", loopSeconds},
                      {"peak_memory_bytes", peak},
                      {"steps_timed", p.steps},
                      {"seconds_per_step", parts},
                      {"link_updates_per_second", loopSeconds > 0 ? double(links) * double(p.steps) / loopSeconds : 0.0}};
  if (m.contacts()) j["contact_list_builds"] = m.contacts()->builds;  // each a serial pair search
  return j;
}

}  // namespace demix
