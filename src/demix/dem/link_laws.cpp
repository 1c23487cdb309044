#include "demix/dem/link_laws.hpp"

#include <stdexcept>

namespace demix {

namespace {
constexpr LinkLawKernel kLinkLaws[] = {
    {LinkLaw::Elastic, "elastic", updateElasticLinks},
    {LinkLaw::Concrete, "concrete", updateConcreteLinks},
};
}  // namespace

std::span<const LinkLawKernel> linkLaws() { return kLinkLaws; }

const LinkLawKernel& linkLaw(LinkLaw law) {
  for (const auto& k : kLinkLaws)
    if (k.law == law) return k;
  throw std::logic_error("link law without a kernel");
}

}  // namespace demix
