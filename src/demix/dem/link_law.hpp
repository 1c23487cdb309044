#pragma once
// Which law the cohesive links follow, apart so that a scenario can name it
// without the links.
#include <cstdint>

namespace demix {

/// The law the links follow: a choice in one table (dem/link_laws.hpp).
enum class LinkLaw : std::uint8_t {
  Elastic,   ///< Eq. (1): elastic for ever
  Concrete,  ///< Eqs. (2)-(5): brittle in tension with softening, Mohr-Coulomb in shear
  Brittle,   ///< Eq. (1) until S_int T in tension or S_int C0 in shear, then broken (laws/brittle_link.hpp)
};

}  // namespace demix
