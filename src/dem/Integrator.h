#pragma once
// Velocity-Verlet halves on the owned particles, honouring the constraint flags
// (fixed translation per axis, fixed rotation, prescribed velocity).
#include "dem/Particles.h"

namespace dem {

// v += dt/2 F/m, w += dt/2 T/I; x += dt v; with orient, q turned by w dt. Returns the
// largest squared displacement since the last rebuild (x - x0).
double integrateFirst(Particles &P, double dt, bool orient);
// v += dt/2 F/m, w += dt/2 T/I.
void integrateSecond(Particles &P, double dt);

} // namespace dem
