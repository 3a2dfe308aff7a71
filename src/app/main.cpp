// fibreperm: CFD-DEM for water flow through fibrous geomaterials.
//   mpirun -n 2 fibreperm -options_file input/<scene>.opts [-option value ...]
// Reads the PETSc options database, builds the scene and only its active
// effects, refuses any option it did not read, runs, writes DIR/summary.json.
#include "app/AccuracyPreset.h"
#include "app/Scene.h"
#include "io/RankZeroH5.h"
#include "sys/LargePages.h"
#include "sys/PetscError.h"
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <petscsys.h>

using namespace app;

static const char help[] = "fibreperm: CFD-DEM flow through fibre bundles. Options (with -help):\n";

// An option name: '-' then a letter (a value such as -1e-3 starts with a digit).
static bool isOptionName(const std::string &t) {
  return t.size() > 1 && t[0] == '-' && (std::isalpha((unsigned char)t[1]) || t[1] == '_');
}

// One options file: text only (ASCII outside comments), every line empty, a comment,
// an option or an alias, no key twice. Returns an error message or "".
static std::string checkOptionsFile(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) return "-options_file: cannot read '" + path + "'";
  std::map<std::string, int> seen;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    const std::string where = "-options_file " + path + " line " + std::to_string(no) + ": ";
    const size_t comment = line.find('#');
    for (size_t i = 0; i < line.size(); ++i) {
      const unsigned char c = line[i];
      // Control bytes nowhere; non-ASCII only in a comment.
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f || (c >= 0x80 && i < comment)) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", c);
        return where + "byte " + hex + " at column " + std::to_string(i + 1) + " is not text";
      }
    }
    const std::string text = line.substr(0, comment);
    std::istringstream tok(text);
    std::string key;
    if (!(tok >> key)) continue; // empty or comment
    if (key == "alias") continue;
    if (!isOptionName(key)) return where + "'" + key + "' is not an option (an option starts with '-')";
    if (key == "-options_file") continue;
    auto it = seen.find(key);
    if (it != seen.end()) return where + key + " is given again (first on line " + std::to_string(it->second) + ")";
    seen[key] = no;
  }
  return "";
}

// The options files the command line names; 0, or the exit code (message in bad).
// (An option repeated on the command line is PETSc's usual override: the last wins.)
static int checkCommandLine(int argc, char **argv, std::string &bad) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-options_file")) continue;
    if (i + 1 >= argc) {
      bad = "-options_file needs a file name";
      return 1;
    }
    bad = checkOptionsFile(argv[i + 1]);
    if (!bad.empty()) return std::ifstream(argv[i + 1]).good() ? 1 : 2;
    ++i;
  }
  return 0;
}

// Everything -help lists: common options, then every scene's.
static void printAllOptions() {
  OptionReader opt(true);
  opt.group("Run");
  opt.text("-scene", "permeability", "experiment template");
  readAccuracyOption(opt);
  opt.list("-effects", "effects to add to the scene's defaults (comma separated)");
  opt.list("-effects_off", "effects to remove (comma separated)");
  opt.text("-output_dir", "output/<scene>", "where summary.json, history.csv and fields go");
  for (auto &e : sceneCatalog()) makeScene(e.name)->readOptions(opt);
  std::printf("\nScenes:\n");
  for (auto &e : sceneCatalog()) std::printf("  %-14s %s\n", e.name.c_str(), e.what.c_str());
  std::printf("\nEffects:\n");
  for (auto &e : effectCatalog()) {
    std::string req;
    for (auto &r : e.requires) req += (req.empty() ? " (needs " : ", ") + r;
    std::printf("  %-24s %s%s\n", e.name.c_str(), e.what.c_str(), req.empty() ? "" : (req + ")").c_str());
  }
  opt.printHelp(stdout);
}

int main(int argc, char **argv) {
  // MPI first, so a refusal below ends every rank through MPI_Finalize (a rank that
  // left before MPI_Init could take the other's message with it when mpirun kills the
  // job). PETSc then uses this MPI and leaves finalizing it to us.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  // Options files are checked before PetscInitialize reads them (it would print a
  // stack for a missing file or a line that is not an option, and silently take
  // garbage or the last of a repeated key).
  {
    std::string bad;
    const int rc0 = checkCommandLine(argc, argv, bad);
    if (rc0) {
      int rank0 = 0;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank0);
      if (rank0 == 0) std::fprintf(stderr, "fibreperm: error: %s\n", bad.c_str());
      MPI_Finalize();
      return rc0;
    }
  }
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, nullptr, help);
  if (ierr) {
    MPI_Finalize();
    return ierr;
  }
  sys::useLargePagesForPetsc(); // vectors and Krylov bases on huge pages (sys/LargePages.h)
  sys::useLargePagesForHeap(PETSC_COMM_WORLD); // and the rest of the heap
  int rc = 0;
  {
    MPI_Comm comm = PETSC_COMM_WORLD;
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    PetscBool wantHelp = PETSC_FALSE;
    PetscOptionsHasName(nullptr, nullptr, "-help", &wantHelp);
    if (wantHelp) {
      if (!rank) printAllOptions();
      PetscFinalize();
      MPI_Finalize();
      return 0;
    }
    const double t0 = MPI_Wtime();
    try {
      OptionReader opt;
      opt.group("Run");
      std::vector<std::string> names;
      for (auto &e : sceneCatalog()) names.push_back(e.name);
      const std::string sceneName = opt.text("-scene", "permeability", "experiment template", names);
      // The preset writes its values before anything reads them; given options are kept.
      const PresetOutcome preset = applyAccuracyPreset(sceneName, readAccuracyOption(opt));
      if (preset.preset != "none" && !rank) {
        std::string a, k;
        for (auto &[n, v] : preset.applied) a += (a.empty() ? "" : " ") + n + " " + v;
        for (auto &n : preset.kept) k += (k.empty() ? "" : " ") + n;
        std::printf("fibreperm: -accuracy %s applied: %s%s%s\n", preset.preset.c_str(), a.empty() ? "(nothing)" : a.c_str(),
                    k.empty() ? "" : "; kept as given: ", k.c_str());
      }
      auto scene = makeScene(sceneName);
      EffectSet effects(scene->defaultEffects(), opt.list("-effects", "effects to add"),
                        opt.list("-effects_off", "effects to remove"));
      effects.checkScene(sceneName, scene->supportedEffects(), scene->requiredEffects());
      const std::string dir = opt.text("-output_dir", "output/" + sceneName, "output directory");
      scene->readOptions(opt);
      OutputDir out(comm, dir);
      RunContext ctx{comm, effects, out, size};
      std::string eff;
      for (auto &e : effects.list()) eff += (eff.empty() ? "" : ",") + e;
      ctx.say("fibreperm: scene %s on %d rank%s, effects: %s\n", sceneName.c_str(), size, size > 1 ? "s" : "",
              eff.c_str());
      auto g = scene->grid();
      if (!g.empty())
        ctx.say("  fluid grid %d x %d x %d cells, %s\n", g[0], g[1], g[2], scene->fluidMode().c_str());
      scene->setup(ctx);
      rejectUnusedOptions();
      Json summary;
      summary.set("scene", sceneName).set("effects", effects.list()).set("ranks", size).set("grid", g);
      {
        std::vector<std::string> applied;
        for (auto &[n, v] : preset.applied) applied.push_back(n + " " + v);
        summary.set("accuracy", preset.preset).set("accuracy_applied", applied);
      }
      std::string failure;
      const bool ok = scene->run(ctx, summary, failure);
      if (!ok) {
        if (!rank) std::fprintf(stderr, "fibreperm: error: %s\n", failure.c_str());
        rc = 3;
      } else {
        summary.set("wall_time_s", MPI_Wtime() - t0).set("converged", true);
        out.writeSummary(summary);
        ctx.say("fibreperm: done in %.2f s; results in %s/summary.json\n", MPI_Wtime() - t0, dir.c_str());
      }
    } catch (const InputError &e) {
      if (!rank) std::fprintf(stderr, "fibreperm: error: %s\n", e.what());
      rc = 1;
    } catch (const io::IoError &e) { // every rank throws it at the same call
      if (!rank) std::fprintf(stderr, "fibreperm: error: %s\n", e.what());
      rc = 4;
    } catch (const sys::PetscFailure &e) {
      // Possibly this rank's alone while the others wait in a collective call: end the job.
      std::fprintf(stderr, "fibreperm: error: %s\n", e.what());
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, 3);
    } catch (const std::exception &e) {
      if (!rank) std::fprintf(stderr, "fibreperm: error: %s\n", e.what());
      rc = 1;
    }
  }
  PetscFinalize();
  MPI_Finalize();
  return rc;
}
