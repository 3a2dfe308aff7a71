"""What the application tests share (tests/app/*.py): the executable and source
tree from the environment ctest sets, PASS/FAIL bookkeeping, and one way to run
fibreperm under mpirun."""
import json, os, subprocess, sys, tempfile

EXE, SRC = os.environ["FIBREPERM_EXE"], os.environ["FIBREPERM_SOURCE_DIR"]


def input_file(name):
    return os.path.join(SRC, "input", name)


class Checks:
    """check(ok, what) prints PASS/FAIL and counts; finish() prints the tally and exits."""

    def __init__(self):
        self.passed = self.failed = 0

    def __call__(self, ok, what):
        print(("PASS " if ok else "FAIL ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        return bool(ok)

    def finish(self):
        print(f"{self.passed} passed, {self.failed} failed")
        sys.exit(1 if self.failed else 0)


def fibreperm(ranks, *args, out=None, timeout=None):
    """mpirun -n RANKS fibreperm ARGS -output_dir OUT (a new temporary directory unless
    given). Returns (summary.json as a dict, or None if the run failed; the completed
    process; OUT)."""
    out = out or tempfile.mkdtemp(prefix="fibreperm_test_")
    p = subprocess.run(["mpirun", "--oversubscribe", "-n", str(ranks), EXE, *args, "-output_dir", out],
                       capture_output=True, text=True, timeout=timeout)
    path = os.path.join(out, "summary.json")
    s = json.load(open(path)) if p.returncode == 0 and os.path.exists(path) else None
    return s, p, out
