#pragma once
// What the fluid solver is asked to solve: material properties and boundary data.
#include <algorithm>
#include <functional>

namespace fvm {

struct FluidProperties {
  double density = 1000.0;  // rho_f, kg/m^3
  double viscosity = 1e-3;  // mu_f, Pa s
  bool convection = true;   // keep rho div(n U U); off gives the (Darcy-)Brinkman-Stokes limit
  // Convection scheme: Hybrid = central where the cell Peclet number |rho n u| h/(mu n) <= 2,
  // blended towards upwind (weight 1 - 2/Pe) above it (bounded, an M-matrix); Central = central everywhere;
  // CentralDeferred = central solution, upwind matrix plus deferred correction.
  enum class Convection { Hybrid, Central, CentralDeferred } scheme = Convection::Hybrid;
};

// Inlet (x = 0): prescribed superficial normal velocity, no tangential velocity.
// Outlet (x = Lx): prescribed pressure, zero normal gradient of velocity.
struct FlowBoundary {
  std::function<double(double y, double z)> inletSuperficial = [](double, double) { return 0.0; };
  double outletPressure = 0.0;
};

// Weight of a cell's continuity row: the momentum diagonal there (exchange, viscous
// and, in a time step, rho n/dt) times the smallest cell size, so that a relative mass
// defect and a relative momentum defect count alike in every residual norm. Unscaled,
// the continuity rows carry far less weight than the momentum rows: an inexact solve
// leaves mass defects, which the next Picard linearisation turns back into momentum
// residual. The assembler and the Schur preconditioner both use it.
inline double continuityScale(const FluidProperties &f, const double h[3], double n, double beta, double dt) {
  const double hmin = std::min(h[0], std::min(h[1], h[2]));
  double diag = beta + f.viscosity * n * (2 / (h[0] * h[0]) + 2 / (h[1] * h[1]) + 2 / (h[2] * h[2]));
  if (dt > 0) diag += f.density * n / dt;
  return diag * hmin;
}

} // namespace fvm
