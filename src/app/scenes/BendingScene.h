#pragma once
// bending: the permeability scene's bundle with only the bottom end (z = 0) of
// each fibre clamped, in transient coupled flow (seed Fig. 4-5). Measures the
// tip displacement history and compares the final tip displacement with
// cantilever theory under the fluid load per length measured in the run.
//
// One fluid step of k DEM steps (k = -couple_interval, shortened so that steps end
// on every output, checkpoint and the end time), through couple::Coupler:
//   1. the reaction of the forces at the current state into the medium
//   2. one backward-Euler fluid step
//   3. the forces re-sampled with the new fluid state and frozen in each particle;
//      every DEM step relaxes the drag exactly against the particle's velocity
//   4. k DEM steps
//   5. void fraction from the new positions (transient: q = -dn/dt) and the fluid
//      forces there: the state at the step's end, which outputs, snapshots and
//      checkpoints hold and the next step's reaction starts from.
// docs/bending.md explains the choices. The scene's jobs are split by file: options and
// set-up (BendingScene.cpp), the step loop (BendingSteps.cpp), the final outputs and
// summary (BendingResults.cpp).
#include "app/BundleOptions.h"
#include "app/DemOptions.h"
#include "app/FluidOptions.h"
#include "app/ParticleOutput.h"
#include "app/Scene.h"
#include "app/SeriesOutput.h"
#include "couple/Coupler.h"
#include "dem/FibreBuilder.h"
#include "io/Checkpoint.h"
#include <memory>

namespace app {

class BendingScene : public Scene {
public:
  std::vector<std::string> defaultEffects() const override {
    return {"flow", "motion", "bonds", "drag", "pressure_gradient_force"};
  }
  std::vector<std::string> supportedEffects() const override;
  std::vector<std::string> requiredEffects() const override { return {"flow", "motion", "bonds"}; }
  std::vector<int> grid() const override { return {set_.grid.cells[0], set_.grid.cells[1], set_.grid.cells[2]}; }
  std::string fluidMode() const override { return "transient coupled solve (implicit fluid steps, DEM sub-steps)"; }
  void readOptions(OptionReader &opt) override;
  void setup(RunContext &ctx) override;
  bool run(RunContext &ctx, Json &s, std::string &failure) override;

private:
  // What the run counts, for the summary.
  struct Totals {
    double wallStart = 0, wallLast = 0; // MPI_Wtime at the start and at the last progress line
    long firstStep = 0;                 // the DEM step the run started from
    double tipMax = 0, tipMean = 0;
    long linear = 0, fluidSteps = 0;
    int maxPicard = 0;
    double maxCfl = 0;
    long long ckBytes = 0;
    int checkpoints = 0;
    double ckSeconds = 0, captureSeconds = 0;
  };
  // The fluid load on the free fibres and cantilever theory under it (collective).
  struct BeamLoad {
    double qMean = 0, qDrag = 0, tipX = 0, disc = 0, worst = 0, theory = 0;
  };

  // Set-up (BendingScene.cpp).
  void buildBundle();
  Vec startDem(MPI_Comm comm); // the checkpoint's medium on a restart, else null
  void buildCoupler(const RunContext &ctx, Vec savedMedium);
  void chooseFluidStep(RunContext &ctx);

  // The step loop (BendingSteps.cpp); each returns false with failure set on a failed step.
  bool fluidStep(RunContext &ctx, History &hist, std::string &failure);
  void moveParticles(RunContext &ctx, int k, bool last);
  std::string divergence(MPI_Comm comm, double time); // why the state is unusable, or empty
  void saveState(RunContext &ctx, History &hist, bool output, double time);
  void progress(RunContext &ctx, double time);
  bool keepLastGood(RunContext &ctx, const std::string &why, std::string &failure);
  long stepAt(double t) const { return originStep_ + std::llround((t - originTime_) / dtDem_); }
  double timeAt(long n) const { return originTime_ + (n - originStep_) * dtDem_; }
  bool isEvent(long n, double every) const;
  long nextBoundary(long n) const;
  void tipDisplacement(MPI_Comm comm, double &mx, double &mean) const;
  io::RunRecord record(long fluidSteps, long demStep, double time) const;

  // The final outputs and summary (BendingResults.cpp).
  void writeFinalState(RunContext &ctx);
  BeamLoad beamLoad(MPI_Comm comm) const;
  void summarise(RunContext &ctx, Json &s, const BeamLoad &b);
  DemColumns demColumns() const;
  std::vector<io::Column> particleColumns(const DemColumns &dc) const;
  fvm::CellFields &cells();
  SeriesOutput::Sources seriesSources();
  double bendingStiffness() const;
  double bendingPeriod() const;

  FluidSetup set_;
  FibreSetup fibre_;
  dem::ContactParams contact_;
  CouplingSetup coupling_;
  double ckInterval_ = 0, startTime_ = 0;
  std::string restart_;
  bool dtGiven_ = false, intervalGiven_ = false;
  long startFluidSteps_ = 0, endStep_ = 0, originStep_ = 0;
  double originTime_ = 0;
  std::vector<std::string> effects_;
  std::unique_ptr<io::Checkpoint> snapshot_;
  SeriesOutput series_;
  std::unique_ptr<DemColumns> stepColumns_; // the arrays of the last series step's columns
  double boxLength_[3] = {0, 0, 0};
  int boxCells_[3] = {0, 0, 0};
  std::unique_ptr<fvm::CellFields> cells_;
  dem::FibreSpec fibreSpec_;
  double n_ = 0.65, thickness_ = 0.005, endTime_ = 0.02, outInterval_ = 0, damping_ = 0.7;
  BundleSetup bundle_;
  int interval_ = 0, nsf_ = 0, clamped_ = 1;
  long nGlobal_ = 0;
  double dtDem_ = 0;
  Totals tot_;
  dem::BundleLayout layout_;
  std::unique_ptr<mesh::Grid> grid_;
  std::unique_ptr<fvm::Medium> medium_;
  std::unique_ptr<fvm::FlowSolver> solver_;
  std::unique_ptr<dem::DemSystem> dem_;
  std::unique_ptr<couple::Coupler> coupler_;
  std::vector<dem::V3> axes_;
  couple::VoidFractionReport vfReport_;
};

} // namespace app
