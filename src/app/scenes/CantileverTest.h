#pragma once
// Cantilever: one fibre along z, base clamped, uniform lateral load q per
// length in +x, no fluid; local damping to static equilibrium.
//   L = distance from the centre of the top clamped sphere to the tip sphere
//   centre, (n - c) L_b for n spheres of which c are clamped.
//   Load lumped by tributary length: q L_b on every free sphere, q L_b / 2 on
//   the tip (the lumping that represents a uniform q on [0, L]); set
//   uniformLumping to put q L_b on the tip as well.
//   Beam theory: delta = q L^4 / (8 E I). A bond of radius R = lambda r resists
//   bending by k_bn pi R^4/4 per relative rotation, over a length L_b, so the
//   chain's bending stiffness is E I = k_bn L_b pi R^4 / 4: with the fibre's
//   I = pi d^4/64, E = k_bn L_b lambda^4 (lambda = 1: E = k_bn L_b).
#include "app/scenes/FibreTest.h"

namespace app {

// The largest beam-theory tip deflection over L the cantilever accepts.
constexpr double kMaxCantileverDeflection = 0.1;

struct CantileverParams : FibreTestParams { // fibre.ends ignored (bottom clamped)
  int clampedSpheres = 1;
  double loadPerLength = 0;    // q, N/m; <= 0: load giving a beam-theory tip deflection of 1 % of L
  bool uniformLumping = false;
  double tolerance = 1e-6;     // max unbalanced force over the per-sphere load, and kinetic over external work
  long maxSteps = 20000000;
  int checkEvery = 200;
};

struct CantileverResult {
  double tipDeflection = 0;       // x displacement of the tip sphere
  double beamTheoryDeflection = 0;
  double relativeError = 0;       // tip / beam - 1
  double length = 0, E = 0, I = 0, loadPerLength = 0; // E: bending modulus k_bn L_b lambda^4, I = pi d^4/64
  bool converged = false;
  long steps = 0;
  double dt = 0, criticalDt = 0;
};

CantileverResult runCantilever(MPI_Comm comm, const CantileverParams &p);

} // namespace app
