#pragma once
// The PetscLog events of the DEM phases, registered once per process.
#include "sys/LogEvents.h"

namespace dem {

struct DemEvents {
  PetscLogEvent forces, integrate, migrate, halo, neighbour;
};
const DemEvents &demEvents();

using EventScope = sys::EventScope;

} // namespace dem
