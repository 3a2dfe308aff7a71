#pragma once
// What the fluid solver is asked to solve: material properties and boundary data.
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

} // namespace fvm
