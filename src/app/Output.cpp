#include "app/Output.h"
#include "app/Options.h"
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <petscviewerhdf5.h>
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

void writeFields(MPI_Comm comm, const std::string &dir, const std::string &stem, const std::vector<FieldSet> &fields,
                 const double L[3], const int N[3]) {
  const std::string h5 = dir + "/" + stem + ".h5";
  PetscViewer v;
  PetscViewerHDF5Open(comm, h5.c_str(), FILE_MODE_WRITE, &v);
  for (auto &f : fields) {
    PetscObjectSetName((PetscObject)f.v, f.name.c_str());
    VecView(f.v, v);
  }
  PetscViewerDestroy(&v);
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
    PetscInt dof;
    DMDAGetInfo(f.dm, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, &dof, nullptr, nullptr, nullptr,
                nullptr, nullptr);
    const bool vec = dof == 3;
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
