#pragma once
// Steady flow through a porous zone of thickness T centred in x (both scenes
// with a fixed medium use it): builds the fluid, solves without time marching,
// measures the pressure drop across the zone, writes fields and history.
#include "app/FluidOptions.h"
#include "app/Scene.h"
#include "fvm/FlowDiagnostics.h"
#include <memory>

namespace app {

class ZoneFlow : public Scene {
public:
  std::vector<int> grid() const override { return {set_.grid.cells[0], set_.grid.cells[1], set_.grid.cells[2]}; }
  void setup(RunContext &ctx) override;
  bool run(RunContext &ctx, Json &summary, std::string &failure) override;

protected:
  // Zone geometry and content, filled by the concrete scene.
  double thickness_ = 0;
  // Cell values inside a prescribed zone: fluid porosity and exchange coefficient.
  virtual void zoneCell(double &n, double &beta) const = 0;
  virtual void results(Json &summary, double dp) const = 0;
  void readCommon(OptionReader &opt, const mesh::GridSpec &def);
  // Fills the medium (porosity, exchange) once the grid, solver and cell
  // fields exist; the default prescribes the zone's cells.
  virtual void buildMedium(RunContext &ctx);
  // Fraction of cell i's x-extent inside the zone [Lx/2 - T/2, Lx/2 + T/2].
  double zoneFraction(PetscInt i) const;
  // The pressure drop across the zone after the solve, from the plane means pm of the
  // pressure in the clear fluid on each side (collective).
  double pressureDrop(MPI_Comm comm, const std::vector<double> &pm) const;
  // After the solve: extra output and summary keys (particle scenes add theirs).
  virtual void finishRun(RunContext &ctx, Json &summary, double dp) {}
  FluidSetup set_;
  std::unique_ptr<mesh::Grid> grid_;
  std::unique_ptr<fvm::Medium> medium_;
  std::unique_ptr<fvm::FlowSolver> solver_;
  std::unique_ptr<fvm::CellFields> cells_;
};

} // namespace app
