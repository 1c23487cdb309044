#include "demix/loading/platen.hpp"

#include "demix/core/ramp.hpp"

namespace demix {

double Platen::travel(double t) const { return rampTravel(t, ramp); }

}  // namespace demix
