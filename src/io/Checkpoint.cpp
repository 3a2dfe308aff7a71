#include "io/Checkpoint.h"
#include "io/RankZeroH5.h"
#include "sys/Hdf5ErrorsOff.h"
#include "sys/PetscError.h"
#include <hdf5.h>
#include <petscviewerhdf5.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

namespace io {
namespace {

// 3: the medium is the one after the step's closing void fraction (docs/checkpoint.md).
const char *kFormat = "fibreperm-checkpoint-4";

// PETSc errors become return codes (no trace on stderr) and HDF5 keeps its
// error stack to itself while a checkpoint is read or written; restored on exit.
// Members in this order: PETSc's handler is pushed first and popped last.
class QuietErrors {
  struct PetscErrorsReturned {
    PetscErrorsReturned() {
      sys::petscCheck(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
    }
    ~PetscErrorsReturned() { PetscPopErrorHandler(); }
  } petsc_;
  sys::Hdf5ErrorsOff hdf5_;
};

// Order-independent checksum of 8-byte words: the sum over words of a mixed
// (word, position within its record) hash, so any rank count gets the same
// value and a changed or truncated word changes it.
uint64_t mix(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
uint64_t localSum(const void *data, size_t words, size_t recordWords) {
  uint64_t s = 0;
  const unsigned char *p = static_cast<const unsigned char *>(data);
  for (size_t k = 0; k < words; ++k) {
    uint64_t w;
    std::memcpy(&w, p + 8 * k, 8);
    s += mix(w ^ mix(k % recordWords + 1));
  }
  return s;
}
uint64_t globalSum(MPI_Comm comm, uint64_t local) {
  uint64_t g = 0;
  sys::petscCheck(MPI_Allreduce(&local, &g, 1, MPI_UINT64_T, MPI_SUM, comm), "MPI_Allreduce");
  return g;
}
std::string hex(uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", (unsigned long long)v);
  return b;
}
// The checksum of v over comm into *sum; an error code, not an exception, so the reader
// can report a failure as a damaged checkpoint.
PetscErrorCode vecSum(MPI_Comm comm, Vec v, uint64_t *sum) {
  PetscInt n, bs;
  const PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(v, &n));
  PetscCall(VecGetBlockSize(v, &bs));
  PetscCall(VecGetArrayRead(v, &a));
  const uint64_t s = localSum(a, (size_t)n, (size_t)std::max<PetscInt>(bs, 1));
  PetscCall(VecRestoreArrayRead(v, &a));
  *sum = 0;
  PetscCallMPI(MPI_Allreduce(&s, sum, 1, MPI_UINT64_T, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

// Every rank's copy of the whole of w, as bytes, into out.
PetscErrorCode gatherAll(Vec w, std::vector<char> &out) {
  PetscInt n;
  Vec all;
  VecScatter sc;
  const PetscScalar *a;
  PetscFunctionBeginUser;
  PetscCall(VecGetSize(w, &n));
  PetscCall(VecScatterCreateToAll(w, &sc, &all));
  PetscCall(VecScatterBegin(sc, w, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(sc, w, all, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecGetArrayRead(all, &a));
  out.assign(reinterpret_cast<const char *>(a), reinterpret_cast<const char *>(a) + 8 * (size_t)n);
  PetscCall(VecRestoreArrayRead(all, &a));
  PetscCall(VecScatterDestroy(&sc));
  PetscCall(VecDestroy(&all));
  PetscFunctionReturn(0);
}

// The four record sets of dem::DemState, in file order (writer and reader share it).
const char *const kDemSets[4] = {"particles", "bonds", "contacts", "broken"};
template <class State> auto demBuffers(State &d) {
  return std::array<decltype(&d.particles), 4>{&d.particles, &d.bonds, &d.contacts, &d.broken};
}

} // namespace

Checkpoint::Checkpoint(DM dmFluid, DM dmMedium) {
  sys::petscCheck(DMCreateGlobalVector(dmFluid, &fluid_), "DMCreateGlobalVector");
  sys::petscCheck(DMCreateGlobalVector(dmMedium, &medium_), "DMCreateGlobalVector");
}

Checkpoint::~Checkpoint() {
  VecDestroy(&fluid_);
  VecDestroy(&medium_);
}

void Checkpoint::capture(const RunRecord &run, Vec fluid, Vec medium, const dem::DemSystem &dem) {
  sys::petscCheck(VecCopy(fluid, fluid_), "VecCopy");
  sys::petscCheck(VecCopy(medium, medium_), "VecCopy");
  run_ = run;
  dem_ = dem.saveState();
  captured_ = true;
}

long long Checkpoint::write(MPI_Comm comm, const std::string &path) const {
  int rank;
  sys::petscCheck(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  const std::string partial = path + ".partial";
  const dem::DemState &d = dem_;
  try {
    RankZeroH5 f(comm, partial);
    f.attribute("/", "format", std::string(kFormat));
    for (const auto &kv : run_.identity) f.attribute("/", "identity_" + kv.first, kv.second);
    for (const auto &kv : run_.clock) f.attribute("/", "clock_" + kv.first, kv.second);
    // Fluid: DMDA vectors in natural ordering, as PETSc's viewer writes them.
    f.group("/fluid");
    for (auto fv : {std::make_pair(std::string("state"), fluid_), std::make_pair(std::string("medium"), medium_)}) {
      DM dm;
      sys::petscCheck(VecGetDM(fv.second, &dm), "VecGetDM");
      f.dmda("/fluid/" + fv.first, dm, fv.second);
      uint64_t sum;
      sys::petscCheck(vecSum(comm, fv.second, &sum), "io::vecSum");
      f.attribute("/", "checksum_fluid_" + fv.first, hex(sum));
    }
    // DEM records, bit-copied into doubles.
    f.group("/dem");
    const auto bufs = demBuffers(d);
    const size_t recBytes[] = {d.particleRecordBytes, dem::DemState::kBondBytes, dem::DemState::kContactBytes,
                               dem::DemState::kBrokenBytes};
    for (int k = 0; k < 4; ++k) {
      const std::vector<char> &buf = *bufs[k];
      const size_t words = buf.size() / 8, recWords = recBytes[k] / 8;
      long long mine = (long long)words, total = 0;
      sys::petscCheck(MPI_Allreduce(&mine, &total, 1, MPI_LONG_LONG, MPI_SUM, comm), "MPI_Allreduce");
      f.attribute("/", std::string("records_") + kDemSets[k], recWords ? (double)(total / (long long)recWords) : 0.0);
      f.attribute("/", std::string("record_bytes_") + kDemSets[k], (double)recBytes[k]);
      f.attribute("/", std::string("checksum_dem_") + kDemSets[k],
                  hex(globalSum(comm, localSum(buf.data(), words, std::max<size_t>(recWords, 1)))));
      std::vector<double> w(words); // 8-byte aligned for HDF5
      if (words) std::memcpy(w.data(), buf.data(), 8 * words);
      f.rows(std::string("/dem/") + kDemSets[k], w.data(), (long long)words, 1); // read only when records_ > 0
    }
    for (auto kv : {std::make_pair("dem_step", (double)d.step), std::make_pair("dem_time", d.time),
                    std::make_pair("dem_dt", d.dt), std::make_pair("dem_max_bond_length", d.maxBondLength),
                    std::make_pair("dem_contact_exclusion_span", (double)d.contactExclusionSpan)})
      f.attribute("/", kv.first, kv.second);
    f.attribute("/", "complete", 1); // written last: a file without it was cut short
    f.close();
  } catch (const IoError &e) {
    if (rank == 0) std::remove(partial.c_str()); // give the space back; the previous checkpoint stays
    throw IoError(std::string(e.what()) + "; the previous checkpoint, if any, is unchanged");
  }
  // Only a complete, synced file replaces the previous checkpoint.
  long long bytes = 0;
  int ok = 1, err = 0;
  if (rank == 0) {
    const int fd = ::open(partial.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) ok = 0, err = errno;
    if (fd >= 0) ::close(fd);
    if (ok && std::rename(partial.c_str(), path.c_str()) != 0) ok = 0, err = errno;
    if (!ok) std::remove(partial.c_str());
    struct stat st;
    if (ok && ::stat(path.c_str(), &st) == 0) bytes = (long long)st.st_size;
    const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
    const int dfd = ::open(dir.c_str(), O_RDONLY);
    if (dfd >= 0) {
      ::fsync(dfd); // the rename itself survives a crash
      ::close(dfd);
    }
  }
  sys::petscCheck(MPI_Bcast(&ok, 1, MPI_INT, 0, comm), "MPI_Bcast");
  sys::petscCheck(MPI_Bcast(&err, 1, MPI_INT, 0, comm), "MPI_Bcast");
  sys::petscCheck(MPI_Bcast(&bytes, 1, MPI_LONG_LONG, 0, comm), "MPI_Bcast");
  if (!ok) throw IoError("cannot write " + path + " (moving " + partial + " over it): " + std::strerror(err));
  return bytes;
}

namespace {

herr_t collectName(hid_t, const char *name, const H5A_info_t *, void *out) {
  static_cast<std::vector<std::string> *>(out)->push_back(name);
  return 0;
}

} // namespace

Restored readCheckpoint(MPI_Comm comm, const std::string &path, const RunRecord &current, Vec fluid, Vec medium) {
  int rank, exists = 0;
  sys::petscCheck(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  if (rank == 0) exists = ::access(path.c_str(), R_OK) == 0;
  sys::petscCheck(MPI_Bcast(&exists, 1, MPI_INT, 0, comm), "MPI_Bcast");
  if (!exists) throw CheckpointError("-restart " + path + ": no such readable file");
  Restored out;
  QuietErrors quiet;
  PetscViewer v = nullptr;
  auto fail = [&](const std::string &what) {
    if (v) PetscViewerDestroy(&v);
    throw CheckpointError("-restart " + path + ": " + what);
  };
  if (H5Fis_hdf5(path.c_str()) <= 0) fail("not an HDF5 file (damaged or truncated)");
  if (PetscViewerHDF5Open(comm, path.c_str(), FILE_MODE_READ, &v)) fail("cannot be opened as HDF5 (damaged or truncated)");
  auto readString = [&](const std::string &name, std::string &value) {
    PetscBool has = PETSC_FALSE;
    if (PetscViewerHDF5HasAttribute(v, "/", name.c_str(), &has) || !has) return false;
    char *s = nullptr;
    if (PetscViewerHDF5ReadAttribute(v, "/", name.c_str(), PETSC_STRING, nullptr, &s) || !s) return false;
    value = s;
    return PetscFree(s) == 0;
  };
  auto readReal = [&](const std::string &name, double &value) {
    PetscBool has = PETSC_FALSE;
    if (PetscViewerHDF5HasAttribute(v, "/", name.c_str(), &has) || !has) return false;
    PetscReal r = 0;
    if (PetscViewerHDF5ReadAttribute(v, "/", name.c_str(), PETSC_REAL, nullptr, &r)) return false;
    value = r;
    return true;
  };
  std::string format;
  if (!readString("format", format))
    fail("not a fibreperm checkpoint (no '" + std::string(kFormat) + "' format attribute)");
  if (format != kFormat)
    fail("written by another fibreperm version (format '" + format + "'; this one reads '" + kFormat +
         "'): run again from the start");
  {
    PetscBool has = PETSC_FALSE;
    if (PetscViewerHDF5HasAttribute(v, "/", "complete", &has) || !has)
      fail("incomplete: the run stopped while writing it");
  }
  // Attribute names, then identity and clock.
  std::vector<std::string> names;
  {
    hid_t fid;
    if (PetscViewerHDF5GetFileId(v, &fid)) fail("cannot list attributes");
    hsize_t idx = 0;
    if (H5Aiterate_by_name(fid, "/", H5_INDEX_NAME, H5_ITER_INC, &idx, collectName, &names, H5P_DEFAULT) < 0)
      fail("cannot list attributes (damaged)");
  }
  for (const std::string &n : names) {
    if (n.rfind("identity_", 0) == 0) {
      std::string val;
      if (!readString(n, val)) fail("attribute " + n + " unreadable (damaged)");
      out.run.identity[n.substr(9)] = val;
    } else if (n.rfind("clock_", 0) == 0) {
      double val;
      if (!readReal(n, val)) fail("attribute " + n + " unreadable (damaged)");
      out.run.clock[n.substr(6)] = val;
    }
  }
  for (const auto &kv : current.identity) {
    auto it = out.run.identity.find(kv.first);
    if (it == out.run.identity.end()) fail("written by an incompatible run: it has no '" + kv.first + "'");
    if (it->second != kv.second)
      fail("written by an incompatible run: " + kv.first + " = " + it->second + " in the checkpoint, " + kv.second +
           " in this run (a restart needs the same scene, grid, particles and steps)");
  }
  // Fluid fields.
  if (PetscViewerHDF5PushGroup(v, "/fluid")) fail("no fluid group");
  for (auto fv : {std::make_pair("state", fluid), std::make_pair("medium", medium)}) {
    if (PetscObjectSetName((PetscObject)fv.second, fv.first) || VecLoad(fv.second, v))
      fail(std::string("fluid field '") + fv.first + "' unreadable (damaged or another grid)");
    std::string want;
    uint64_t sum = 0;
    if (!readString(std::string("checksum_fluid_") + fv.first, want) || vecSum(comm, fv.second, &sum) ||
        want != hex(sum))
      fail(std::string("fluid field '") + fv.first + "' fails its checksum (the file is damaged)");
  }
  if (PetscViewerHDF5PopGroup(v)) fail("cannot leave the fluid group");
  // DEM records: every rank reads all of them (DemSystem::restoreState keeps its own).
  if (PetscViewerHDF5PushGroup(v, "/dem")) fail("no dem group");
  const auto bufs = demBuffers(out.dem);
  for (int k = 0; k < 4; ++k) {
    double records = -1, rb = 0;
    if (!readReal(std::string("records_") + kDemSets[k], records) ||
        !readReal(std::string("record_bytes_") + kDemSets[k], rb) || records < 0 || rb < 8)
      fail(std::string("record count of '") + kDemSets[k] + "' missing (damaged)");
    if (k == 0) out.dem.particleRecordBytes = (size_t)rb;
    if (records > 0) {
      Vec w;
      if (VecCreate(comm, &w)) fail(std::string("cannot make a vector for '") + kDemSets[k] + "'");
      if (PetscObjectSetName((PetscObject)w, kDemSets[k]) || VecLoad(w, v)) {
        VecDestroy(&w);
        fail(std::string("'") + kDemSets[k] + "' records unreadable (damaged)");
      }
      PetscInt n;
      if (VecGetSize(w, &n) || (double)n != records * rb / 8) {
        VecDestroy(&w);
        fail(std::string("'") + kDemSets[k] + "' has the wrong length (damaged)");
      }
      const PetscErrorCode gathered = gatherAll(w, *bufs[k]);
      if (VecDestroy(&w) || gathered) fail(std::string("'") + kDemSets[k] + "' records cannot be gathered");
    }
    // Every rank holds the whole set: its checksum is the full sum (no reduction).
    std::string want;
    if (!readString(std::string("checksum_dem_") + kDemSets[k], want) ||
        want != hex(localSum(bufs[k]->data(), bufs[k]->size() / 8, (size_t)rb / 8)))
      fail(std::string("'") + kDemSets[k] + "' records fail their checksum (the file is damaged)");
  }
  double step = 0, span = 0;
  if (!readReal("dem_step", step) || !readReal("dem_time", out.dem.time) || !readReal("dem_dt", out.dem.dt) ||
      !readReal("dem_max_bond_length", out.dem.maxBondLength) || !readReal("dem_contact_exclusion_span", span))
    fail("DEM clock missing (damaged, or written by an older fibreperm)");
  out.dem.step = (long)step;
  out.dem.contactExclusionSpan = (long)span;
  if (PetscViewerHDF5PopGroup(v)) fail("cannot leave the dem group");
  PetscViewer closing = v;
  v = nullptr; // fail() must not destroy it a second time
  if (PetscViewerDestroy(&closing)) fail("cannot close the file");
  return out;
}

} // namespace io
