#include "demix/dem/link_laws.hpp"

#include <stdexcept>

namespace demix {

namespace {
constexpr LinkLawKernel kLinkLaws[] = {
    //                          breaks softens rate-dependent
    {LinkLaw::Elastic, "elastic", false, false, false, updateElasticLinks},
    {LinkLaw::Concrete, "concrete", true, true, true, updateConcreteLinks},
    {LinkLaw::Brittle, "brittle", true, false, false, updateBrittleLinks},
};
}  // namespace

std::span<const LinkLawKernel> linkLaws() { return kLinkLaws; }

const LinkLawKernel& linkLaw(LinkLaw law) {
  for (const auto& k : kLinkLaws)
    if (k.law == law) return k;
  throw std::logic_error("link law without a kernel");
}

const LinkLawKernel* linkLawNamed(std::string_view name) {
  for (const auto& k : kLinkLaws)
    if (name == k.name) return &k;
  return nullptr;
}

}  // namespace demix
