#pragma once
// A time series in one HDF5 file, DIR/<stem>.h5, with its XDMF temporal collection
// DIR/<stem>.xmf. Step k is the group /step_<k> with attributes `time` and `xdmf` (the
// step's grid text), so the index is rebuilt from the HDF5 file alone. The file is
// closed after every step: a crash keeps every step written before it.
#include "io/RankZeroH5.h"
#include <functional>
#include <string>
#include <vector>

namespace io {

class Series {
public:
  // Collective. A new series; or, with keepUntil >= 0 (a restart at that time), the
  // existing file's steps at times up to keepUntil, those after it (written by the
  // run that crashed) removed, and the new steps appended.
  Series(MPI_Comm comm, const std::string &dir, const std::string &stem, double keepUntil = -1);

  // Writes the datasets of one step under `group`; returns the step's XDMF grid.
  using StepWriter = std::function<std::string(RankZeroH5 &f, const std::string &h5, const std::string &group)>;
  // Collective: one step at simulated time `time`.
  void add(double time, const StepWriter &write);

  int steps() const { return (int)times_.size(); }
  int kept() const { return kept_; } // steps kept from the file at a restart
  double lastTime() const { return times_.empty() ? -1 : times_.back(); }
  double writeSeconds() const { return seconds_; }
  long long bytes() const; // of the HDF5 file and its index, as they are on disk
  const std::string &path() const { return h5_; }

private:
  void writeIndex() const;
  MPI_Comm comm_;
  std::string dir_, stem_, h5_;
  std::vector<double> times_;
  std::vector<std::string> grids_; // rank 0's
  int next_ = 0, kept_ = 0;
  double seconds_ = 0;
};

} // namespace io
