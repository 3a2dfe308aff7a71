#!/usr/bin/env python3
"""A full disk while writing the outputs or a checkpoint (issue 18), on 2 ranks: each
of the bending scene's files in turn is made a link to /dev/full (every write fails
with ENOSPC), and the run must
  - end on every rank within the timeout (no rank left waiting in a collective write),
  - exit 4 with one error line naming the file and the system's error,
  - print no PETSc traceback and leave no summary.json;
a failed checkpoint must leave the previous checkpoint.h5 as it was, and restartable.
Where this machine lets root mount a small tmpfs, the same run in an 80 KB, a 450 KB
and a 150 KB filesystem (the disk fills in the middle of a file: the final outputs, the
second checkpoint, the time series) is checked too.
The case is tests/app/restart.py's, to 1 ms."""
import hashlib, os, shutil, subprocess, sys, tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from apptest import EXE, Checks, fibreperm, input_file

check = Checks()
CASE = ["-options_file", input_file("bending.opts"), "-bond_normal_stiffness", "1.85e12", "-inlet_velocity", "0.05",
        "-couple_interval", "10000", "-output_interval", "0.0005", "-end_time", "0.001",
        "-checkpoint_interval", "0.0005"]
TIMEOUT = 120
work = tempfile.mkdtemp(prefix="fibreperm_iofail_")


def md5(path):
    return hashlib.md5(open(path, "rb").read()).hexdigest()


def failed_cleanly(p, out, name, reason="No space left on device"):
    errors = [l for l in p.stderr.splitlines() if l.startswith("fibreperm: error:")]
    one = len(errors) == 1 and name in errors[0] and reason in errors[0]
    check(p.returncode == 4 and one and "PETSC ERROR" not in p.stderr + p.stdout and
          not os.path.exists(os.path.join(out, "summary.json")),
          f"{name} on a full disk: exit {p.returncode}, one error line naming it and '{reason}' "
          f"({errors[0] if errors else 'no error line'}), no traceback, no summary.json")


def run_into(out, args=CASE):
    try:
        return fibreperm(2, *args, out=out, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return None, None, out


# A good run: its outputs and a checkpoint to protect.
good, _, good_out = fibreperm(2, *CASE, out=os.path.join(work, "good"))
check(good is not None and os.path.exists(os.path.join(good_out, "checkpoint.h5")), "the case runs on 2 ranks")
ck_md5 = md5(os.path.join(good_out, "checkpoint.h5"))

# Index files (.xmf) and summary.json are written to NAME.tmp and renamed: the .tmp is the file written.
for name in ("history.csv", "checkpoint.h5.partial", "particles.h5", "particles.xmf.tmp", "fields.h5", "bonds.h5",
             "particles_series.h5", "fields_series.xmf.tmp", "summary.json.tmp"):
    out = os.path.join(work, "full_" + name)
    shutil.copytree(good_out, out)
    os.remove(os.path.join(out, "summary.json"))
    if os.path.exists(os.path.join(out, name)):
        os.remove(os.path.join(out, name))
    os.symlink("/dev/full", os.path.join(out, name))
    s, p, _ = run_into(out)
    if not check(p is not None, f"{name} on a full disk: the run ends within {TIMEOUT} s on both ranks"):
        continue
    failed_cleanly(p, out, name.replace(".xmf.tmp", ".xmf"))
    if name == "checkpoint.h5.partial":
        ck = os.path.join(out, "checkpoint.h5")
        check(md5(ck) == ck_md5 and not os.path.lexists(ck + ".partial"),
              "the previous checkpoint.h5 is unchanged and the failed .partial is gone")
        r, rp, _ = fibreperm(2, *CASE[:-4], "-end_time", "0.0015", "-restart", ck, out=os.path.join(work, "resumed"))
        check(r is not None and abs(r["restart_time_s"] - good["simulated_time_s"]) < 1e-12,
              f"and it restarts (at t = {r and r['restart_time_s']:.6g} s)")

# A real small filesystem, where root may mount one.
mnt = os.path.join(work, "tmpfs")
os.makedirs(mnt)
# 80 KB: the outputs at the end (no checkpoint, no series) fill it; 450 KB: the second
# checkpoint (no series); 150 KB: the series.
NOSERIES = ["-output_series", "none"]
for size, name, args in (("80k", "bonds.h5", CASE[:-2] + NOSERIES), ("450k", "checkpoint.h5.partial", CASE + NOSERIES),
                         ("150k", "_series.h5", CASE[:-2])):
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", mnt], capture_output=True).returncode:
        print(f"NOTE: cannot mount a tmpfs here; the {size} filesystem case is not run")
        break
    try:
        out = os.path.join(mnt, "out")
        s, p, _ = run_into(out, args)
        if check(p is not None, f"{size} filesystem: the run ends within {TIMEOUT} s on both ranks"):
            failed_cleanly(p, out, name)
            if name == "checkpoint.h5.partial":
                r, _, _ = fibreperm(1, *CASE[:-4], "-end_time", "0.0015", "-restart", os.path.join(out, "checkpoint.h5"),
                                    out=os.path.join(work, "resumed_tmpfs"))
                check(r is not None, "the first checkpoint, written before the disk filled, restarts")
    finally:
        subprocess.run(["umount", mnt])

shutil.rmtree(work, ignore_errors=True)
check.finish()
