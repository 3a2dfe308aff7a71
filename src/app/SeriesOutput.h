#pragma once
// The time series of a transient scene: -output_series (particles, fields, bonds)
// written at every output time into DIR/<kind>_series.h5 + .xmf (io::Series). The
// scene says what each kind holds; this class opens, trims at a restart, writes a step
// of every kind and reports the cost. Collective throughout.
#include "app/Options.h"
#include "app/Output.h"
#include "app/ParticleOutput.h"
#include "io/FieldFile.h"
#include "io/Series.h"
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace app {

class SeriesOutput {
public:
  // -output_series, read (or declared for -help) once.
  void readOptions(OptionReader &opt);

  // What one step of each kind holds, at the time it is written.
  struct Sources {
    std::function<std::pair<long long, std::vector<io::Column>>()> particles; // this rank's n and its columns
    std::function<std::vector<io::FieldSet>()> fields;
    std::function<BondLines()> bonds;
    const double *length = nullptr; // the fluid box and its cells (fields)
    const int *cells = nullptr;
  };
  // Opens the series (every > 0: the output interval; else none is written). A restart
  // (keepUntil >= 0, the checkpoint's time) keeps the steps up to it and trims a series
  // it will not write as well.
  void open(MPI_Comm comm, const OutputDir &out, double every, double keepUntil);
  // One step of each series at time t; with onlyMissing, of those without a step at t.
  void write(double t, const Sources &src, bool onlyMissing = false);
  // series_steps, series_write_s, series_bytes.
  void report(Json &s) const;

private:
  bool particles_ = false, fields_ = false, bonds_ = false;
  double every_ = 0;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::unique_ptr<io::Series> p_, f_, b_;
};

} // namespace app
