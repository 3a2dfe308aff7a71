#include "app/SeriesOutput.h"
#include "sys/PetscError.h"
#include <algorithm>
#include <sstream>
#include <unistd.h>

namespace app {

void SeriesOutput::readOptions(OptionReader &opt) {
  const std::string kinds =
      opt.text("-output_series", "particles,fields,bonds",
               "what is written at every -output_interval (> 0) to DIR/<kind>_series.h5 with an XDMF temporal "
               "collection <kind>_series.xmf: a comma list of particles, fields, bonds, or none");
  std::stringstream ss(kinds);
  for (std::string k; std::getline(ss, k, ',');) {
    if (k == "particles") particles_ = true;
    else if (k == "fields") fields_ = true;
    else if (k == "bonds") bonds_ = true;
    else if (k != "none")
      throw InputError("-output_series: unknown kind '" + k + "' (a comma list of particles, fields, bonds, or none)");
  }
}

void SeriesOutput::open(MPI_Comm comm, const OutputDir &out, double every, double keepUntil) {
  comm_ = comm;
  every_ = every;
  int rank = 0;
  sys::petscCheck(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  auto openOne = [&](bool on, const char *stem) -> std::unique_ptr<io::Series> {
    on = on && every > 0;
    int exists = 0;
    if (rank == 0) exists = access(out.file(std::string(stem) + ".h5").c_str(), F_OK) == 0;
    sys::petscCheck(MPI_Bcast(&exists, 1, MPI_INT, 0, comm), "MPI_Bcast");
    if (!on && !(keepUntil >= 0 && exists)) return nullptr;
    auto series = std::make_unique<io::Series>(comm, out.path(), stem, keepUntil);
    return on ? std::move(series) : nullptr;
  };
  p_ = openOne(particles_, "particles_series");
  f_ = openOne(fields_, "fields_series");
  b_ = openOne(bonds_, "bonds_series");
}

void SeriesOutput::write(double t, const Sources &src, bool onlyMissing) {
  auto due = [&](const std::unique_ptr<io::Series> &x) {
    return x && (!onlyMissing || x->lastTime() < t - 1e-9 * std::max(t, every_));
  };
  if (due(p_)) {
    auto [n, columns] = src.particles();
    long long total = 0;
    sys::petscCheck(MPI_Allreduce(&n, &total, 1, MPI_LONG_LONG, MPI_SUM, comm_), "MPI_Allreduce");
    p_->add(t, [&](io::RankZeroH5 &f, const std::string &h5, const std::string &g) {
      return io::xdmfPointGrid(h5, g, total, io::writeColumns(f, g, n, columns), t);
    });
  }
  if (due(f_)) {
    const auto sets = src.fields();
    f_->add(t, [&](io::RankZeroH5 &f, const std::string &h5, const std::string &g) {
      return io::xdmfCellGrid(h5, g, src.length, src.cells, io::writeFieldSets(f, g, sets), t);
    });
  }
  if (due(b_)) {
    const BondLines b = src.bonds();
    b_->add(t, [&](io::RankZeroH5 &f, const std::string &h5, const std::string &g) {
      return writeBondLines(f, h5, g, b, t);
    });
  }
}

void SeriesOutput::report(Json &s) const {
  int steps = 0;
  double seconds = 0, bytes = 0;
  for (const auto *x : {p_.get(), f_.get(), b_.get()})
    if (x) steps = std::max(steps, x->steps()), seconds += x->writeSeconds(), bytes += (double)x->bytes();
  s.set("series_steps", steps).set("series_write_s", seconds).set("series_bytes", bytes);
}

} // namespace app
