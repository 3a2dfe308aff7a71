#include "app/Output.h"
#include "app/Options.h"
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <hdf5.h>
#include <petscdmda.h>
#include <petscviewerhdf5.h>
#include <stdexcept>
#include <sstream>
#include <sys/stat.h>

namespace app {

namespace {
std::string quote(const std::string &s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}
std::string num(double v) {
  if (!std::isfinite(v)) return "null"; // JSON has no NaN; a script sees null, never a fake number
  char b[64];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}
int rankOf(MPI_Comm c) {
  int r;
  MPI_Comm_rank(c, &r);
  return r;
}
void mkdirs(const std::string &p) {
  std::string cur;
  std::stringstream ss(p);
  std::string part;
  if (!p.empty() && p[0] == '/') cur = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    cur += part + "/";
    mkdir(cur.c_str(), 0755);
  }
}
} // namespace

Json &Json::raw(const std::string &k, const std::string &v) {
  items_.emplace_back(k, v);
  return *this;
}
Json &Json::set(const std::string &k, double v) { return raw(k, num(v)); }
Json &Json::set(const std::string &k, int v) { return raw(k, std::to_string(v)); }
Json &Json::set(const std::string &k, bool v) { return raw(k, v ? "true" : "false"); }
Json &Json::set(const std::string &k, const std::string &v) { return raw(k, quote(v)); }
Json &Json::set(const std::string &k, const std::vector<std::string> &v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote(v[i]);
  return raw(k, s + "]");
}
Json &Json::set(const std::string &k, const std::vector<int> &v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return raw(k, s + "]");
}
std::string Json::str() const {
  std::string s = "{\n";
  for (size_t i = 0; i < items_.size(); ++i)
    s += "  " + quote(items_[i].first) + ": " + items_[i].second + (i + 1 < items_.size() ? ",\n" : "\n");
  return s + "}\n";
}

OutputDir::OutputDir(MPI_Comm comm, const std::string &dir) : comm_(comm), dir_(dir) {
  int ok = 1;
  if (rankOf(comm) == 0) {
    mkdirs(dir);
    struct stat st;
    ok = stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    std::remove(file("summary.json").c_str()); // a failed run must not leave an old success behind
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
  if (!ok) throw InputError("-output_dir: cannot create directory '" + dir + "'");
}

void OutputDir::writeSummary(const Json &j) const {
  if (rankOf(comm_) != 0) return;
  const std::string tmp = file("summary.json.tmp");
  FILE *f = std::fopen(tmp.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + tmp);
  std::fputs(j.str().c_str(), f);
  std::fclose(f);
  std::rename(tmp.c_str(), file("summary.json").c_str());
}

History::History(MPI_Comm comm, const std::string &path, const std::vector<std::string> &cols, double keepUntil)
    : ncol_(cols.size()) {
  std::string header;
  for (size_t i = 0; i < cols.size(); ++i) header += (i ? "," : "") + cols[i];
  int kept = 0;
  if (rankOf(comm) == 0) {
    std::vector<std::string> rows;
    if (keepUntil >= 0) {
      // Rows up to the restart time; rows a crashed run wrote after it are dropped.
      if (FILE *old = std::fopen(path.c_str(), "r")) {
        char line[4096];
        bool same = std::fgets(line, sizeof line, old) && std::string(line) == header + "\n";
        while (same && std::fgets(line, sizeof line, old))
          if (std::strtod(line, nullptr) <= keepUntil * (1 + 1e-9) + 1e-300) rows.push_back(line); // rows carry 10 digits
        std::fclose(old);
        kept = same ? 1 : 0;
      }
    }
    f_ = std::fopen(path.c_str(), "w");
    if (!f_) throw std::runtime_error("cannot write " + path);
    std::fprintf(f_, "%s\n", header.c_str());
    for (const auto &r : rows) std::fputs(r.c_str(), f_);
    std::fflush(f_);
  }
  MPI_Bcast(&kept, 1, MPI_INT, 0, comm);
  continued_ = kept != 0;
}
History::~History() {
  if (f_) std::fclose(f_);
}
void History::row(const std::vector<double> &v) {
  if (!f_) return;
  for (size_t i = 0; i < v.size() && i < ncol_; ++i) std::fprintf(f_, "%s%.10g", i ? "," : "", v[i]);
  std::fprintf(f_, "\n");
  std::fflush(f_); // a crash later keeps every row already written
}

namespace {
PetscInt dofOf(DM dm) {
  PetscInt dof;
  DMDAGetInfo(dm, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof, nullptr, nullptr, nullptr,
              nullptr, nullptr);
  return dof;
}

// Every rank's box of each field sent to rank 0, which writes it into its hyperslab
// with HDF5's serial driver: the datasets PETSc's DMDA viewer writes ([z][y][x], a last
// dimension for dof > 1, doubles), with no MPI-IO. (DMDA's natural ordering would
// gather in one piece, but building its scatter cost more than the open it saves.)
void writeFieldsGathered(MPI_Comm comm, const std::string &h5, const std::vector<FieldSet> &fields, const int N[3]) {
  int rank, size;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // A failure is reported once, below, not as HDF5's error stack; the caller's
  // handler is back when this returns or throws.
  struct QuietHdf5 {
    H5E_auto2_t handler = nullptr;
    void *data = nullptr;
    QuietHdf5() {
      H5Eget_auto2(H5E_DEFAULT, &handler, &data);
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, handler, data); }
  } quiet;
  const hid_t file = rank == 0 ? H5Fcreate(h5.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT) : 0;
  int ok = file >= 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
  if (!ok) throw std::runtime_error("cannot create " + h5);
  std::vector<PetscScalar> box;
  for (auto &f : fields) {
    const PetscInt dof = dofOf(f.dm);
    PetscInt c[6]; // corner and extent of this rank's box: x y z, then xm ym zm
    DMDAGetCorners(f.dm, &c[0], &c[1], &c[2], &c[3], &c[4], &c[5]);
    const PetscScalar *a;
    VecGetArrayRead(f.v, &a); // the owned box, x fastest, dof innermost: the dataset's order
    if (rank != 0) {
      MPI_Send(c, 6, MPIU_INT, 0, 0, comm);
      MPI_Send(a, (int)(c[3] * c[4] * c[5] * dof), MPI_DOUBLE, 0, 1, comm);
    } else {
      const hsize_t dims[4] = {(hsize_t)N[2], (hsize_t)N[1], (hsize_t)N[0], (hsize_t)dof};
      const int nd = dof > 1 ? 4 : 3;
      const hid_t space = H5Screate_simple(nd, dims, nullptr);
      const hid_t set = H5Dcreate2(file, f.name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      ok = set >= 0;
      for (int r = 0; r < size; ++r) {
        PetscInt b[6];
        const PetscScalar *data = a;
        if (r != 0) {
          MPI_Recv(b, 6, MPIU_INT, r, 0, comm, MPI_STATUS_IGNORE);
          box.resize((size_t)(b[3] * b[4] * b[5] * dof));
          MPI_Recv(box.data(), (int)box.size(), MPI_DOUBLE, r, 1, comm, MPI_STATUS_IGNORE);
          data = box.data();
        } else
          std::copy(c, c + 6, b);
        const hsize_t start[4] = {(hsize_t)b[2], (hsize_t)b[1], (hsize_t)b[0], 0},
                      count[4] = {(hsize_t)b[5], (hsize_t)b[4], (hsize_t)b[3], (hsize_t)dof};
        if (!ok || !count[0] || !count[1] || !count[2]) continue;
        const hid_t mem = H5Screate_simple(nd, count, nullptr);
        ok = H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr) >= 0 &&
             H5Dwrite(set, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, data) >= 0;
        H5Sclose(mem);
      }
      if (set >= 0) H5Dclose(set);
      H5Sclose(space);
    }
    VecRestoreArrayRead(f.v, &a);
    MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
    if (!ok) {
      if (rank == 0) H5Fclose(file);
      throw std::runtime_error("cannot write " + f.name + " to " + h5);
    }
  }
  ok = rank != 0 || H5Fclose(file) >= 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
  if (!ok) throw std::runtime_error("cannot close " + h5);
}
} // namespace

// Fields up to kGatheredFieldBytes are gathered and written by rank 0: on the benchmark
// VM MPI-IO's first file open alone takes 12 ms (bench C's fields, cell values
// included: 24-29 -> 15-19 ms on 2 ranks); larger ones go through PETSc's parallel HDF5
// viewer, each rank its own part.
void writeFields(MPI_Comm comm, const std::string &dir, const std::string &stem, const std::vector<FieldSet> &fields,
                 const double L[3], const int N[3], FieldsWrite how) {
  const std::string h5 = dir + "/" + stem + ".h5";
  double bytes = 0;
  for (auto &f : fields) bytes += 8.0 * N[0] * N[1] * N[2] * dofOf(f.dm);
  if (how == FieldsWrite::Gathered || (how == FieldsWrite::Auto && bytes <= kGatheredFieldBytes)) {
    writeFieldsGathered(comm, h5, fields, N);
  } else {
    PetscViewer v;
    PetscViewerHDF5Open(comm, h5.c_str(), FILE_MODE_WRITE, &v);
    for (auto &f : fields) {
      PetscObjectSetName((PetscObject)f.v, f.name.c_str());
      VecView(f.v, v);
    }
    PetscViewerDestroy(&v);
  }
  if (rankOf(comm) != 0) return;
  FILE *x = std::fopen((dir + "/" + stem + ".xmf").c_str(), "w");
  if (!x) return;
  std::fprintf(x, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"fluid\" GridType=\"Uniform\">\n");
  std::fprintf(x, "   <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"%d %d %d\"/>\n", N[2] + 1, N[1] + 1, N[0] + 1);
  std::fprintf(x, "   <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
                  "    <DataItem Dimensions=\"3\" Format=\"XML\">0 0 0</DataItem>\n"
                  "    <DataItem Dimensions=\"3\" Format=\"XML\">%.12g %.12g %.12g</DataItem>\n   </Geometry>\n",
               L[2] / N[2], L[1] / N[1], L[0] / N[0]);
  for (auto &f : fields) {
    const bool vec = dofOf(f.dm) == 3;
    std::fprintf(x, "   <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Cell\">\n", f.name.c_str(),
                 vec ? "Vector" : "Scalar");
    if (vec)
      std::fprintf(x, "    <DataItem Dimensions=\"%d %d %d 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s.h5:/%s</DataItem>\n",
                   N[2], N[1], N[0], stem.c_str(), f.name.c_str());
    else
      std::fprintf(x, "    <DataItem Dimensions=\"%d %d %d\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s.h5:/%s</DataItem>\n",
                   N[2], N[1], N[0], stem.c_str(), f.name.c_str());
    std::fprintf(x, "   </Attribute>\n");
  }
  std::fprintf(x, "  </Grid>\n </Domain>\n</Xdmf>\n");
  std::fclose(x);
}

void writeParticles(MPI_Comm comm, const std::string &dir, const std::string &stem, int n, const double *x,
                    const double *r, const double *v, const int64_t *id) {
  const std::string h5 = dir + "/" + stem + ".h5";
  long long total = 0, mine = n;
  MPI_Allreduce(&mine, &total, 1, MPI_LONG_LONG, MPI_SUM, comm);
  PetscViewer vw;
  PetscViewerHDF5Open(comm, h5.c_str(), FILE_MODE_WRITE, &vw);
  auto put = [&](const char *name, int bs, auto value) {
    Vec V;
    VecCreateMPI(comm, (PetscInt)n * bs, PETSC_DETERMINE, &V);
    VecSetBlockSize(V, bs);
    PetscScalar *a;
    VecGetArray(V, &a);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < bs; ++c) a[i * bs + c] = value(i, c);
    VecRestoreArray(V, &a);
    PetscObjectSetName((PetscObject)V, name);
    VecView(V, vw);
    VecDestroy(&V);
  };
  put("position", 3, [&](int i, int c) { return x[3 * i + c]; });
  put("radius", 1, [&](int i, int) { return r[i]; });
  put("velocity", 3, [&](int i, int c) { return v ? v[3 * i + c] : 0.0; });
  put("id", 1, [&](int i, int) { return id ? (double)id[i] : 0.0; });
  PetscViewerDestroy(&vw);
  if (rankOf(comm) != 0) return;
  FILE *f = std::fopen((dir + "/" + stem + ".xmf").c_str(), "w");
  if (!f) return;
  std::fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"particles\" GridType=\"Uniform\">\n");
  std::fprintf(f, "   <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%lld\"/>\n", total);
  std::fprintf(f, "   <Geometry GeometryType=\"XYZ\">\n    <DataItem Dimensions=\"%lld 3\" NumberType=\"Float\" "
                  "Precision=\"8\" Format=\"HDF\">%s.h5:/position</DataItem>\n   </Geometry>\n",
               total, stem.c_str());
  const char *attrs[][2] = {{"radius", "Scalar"}, {"velocity", "Vector"}, {"id", "Scalar"}};
  for (auto &a : attrs) {
    const bool vec = std::string(a[1]) == "Vector";
    std::fprintf(f, "   <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n    <DataItem Dimensions=\"%lld%s\" "
                    "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s.h5:/%s</DataItem>\n   </Attribute>\n",
                 a[0], a[1], total, vec ? " 3" : "", stem.c_str(), a[0]);
  }
  std::fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
  std::fclose(f);
}

} // namespace app
