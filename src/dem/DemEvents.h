#pragma once
// The PetscLog events of the DEM phases, registered once per process.
#include <petsclog.h>

namespace dem {

struct DemEvents {
  PetscLogEvent forces, integrate, migrate, halo, neighbour;
};
const DemEvents &demEvents();

// An event open for one scope.
class EventScope {
public:
  explicit EventScope(PetscLogEvent e) : e_(e) { PetscLogEventBegin(e_, 0, 0, 0, 0); }
  ~EventScope() { PetscLogEventEnd(e_, 0, 0, 0, 0); }
  EventScope(const EventScope &) = delete;
  EventScope &operator=(const EventScope &) = delete;

private:
  PetscLogEvent e_;
};

} // namespace dem
