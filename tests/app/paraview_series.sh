#!/usr/bin/env bash
# ParaView opens the series of a bending run: pvbatch (under xvfb-run without a
# display) loads particles_series.xmf, fields_series.xmf and bonds_series.xmf through
# jobs/paraview_bending.py, reports as many time steps for each as the HDF5 file holds
# (at least 10), and writes the picture. Skipped (exit 77) where ParaView is not
# installed: `apt-get install paraview python3-paraview xvfb` runs it.
set -euo pipefail
: "${FIBREPERM_EXE:?}" "${FIBREPERM_SOURCE_DIR:?}"
if ! command -v pvbatch >/dev/null; then
  echo "SKIP: pvbatch not found (Debian: apt-get install paraview python3-paraview xvfb)"
  exit 77
fi
run=(pvbatch)
if [ -z "${DISPLAY:-}" ]; then
  if ! command -v xvfb-run >/dev/null; then
    echo "SKIP: no display and no xvfb-run (Debian: apt-get install xvfb)"
    exit 77
  fi
  xvfb=1
fi
work=$(mktemp -d /tmp/fibreperm_paraview_XXXXXX)
trap 'rm -rf "$work"' EXIT
mpirun --oversubscribe -n 2 "$FIBREPERM_EXE" -options_file "$FIBREPERM_SOURCE_DIR/input/bending.opts" \
  -bond_normal_stiffness 1.85e12 -inlet_velocity 0.05 -couple_interval 10000 -end_time 0.001 \
  -output_interval 0.0001 -output_dir "$work/run" > "$work/run.log" 2>&1 || { cat "$work/run.log"; exit 1; }
# Xvfb sometimes cannot serve the display it was given ("bad X server connection"):
# that alone is retried, on another display number each time (xvfb-run -a alone can
# hand two runs started together the same one); any other failure fails the test.
for attempt in 1 2 3 4; do
  cmd=("${run[@]}")
  if [ "${xvfb:-0}" = 1 ]; then
    cmd=(xvfb-run -a -n $((100 + ($$ * 7 + attempt * 131) % 800)) -e "$work/xvfb.log" -s "-screen 0 1280x1024x24" pvbatch)
  fi
  if "${cmd[@]}" "$FIBREPERM_SOURCE_DIR/jobs/paraview_bending.py" "$work/run" --out "$work/fibres.png" \
    > "$work/pv.log" 2>&1; then
    break
  fi
  if [ "$attempt" -lt 4 ] && grep -q "bad X server connection" "$work/pv.log"; then
    echo "note: the X server could not be reached (attempt $attempt); again on another display"
    sleep 1
    continue
  fi
  cat "$work/pv.log"; [ -s "$work/xvfb.log" ] && { echo "--- Xvfb:"; cat "$work/xvfb.log"; }
  echo "FAIL: pvbatch failed"; exit 1
done
grep -E "time steps|wrote" "$work/pv.log"
fail=0
for kind in particles fields bonds; do
  reported=$(sed -n "s/^${kind}_series: \([0-9]*\) time steps$/\1/p" "$work/pv.log")
  inh5=$(python3 - "$work/run/${kind}_series.h5" <<'PY'
import sys, h5py
print(sum(1 for g in h5py.File(sys.argv[1], "r") if g.startswith("step_")))
PY
)
  if [ -n "$reported" ] && [ "$reported" -eq "$inh5" ] && [ "$reported" -ge 10 ]; then
    echo "PASS ParaView opens ${kind}_series.xmf: $reported time steps, as many as ${kind}_series.h5 holds"
  else
    echo "FAIL ${kind}_series: ParaView reports '${reported}' time steps, the file holds $inh5"; fail=1
  fi
done
if [ -s "$work/fibres.png" ] && [ "$(stat -c %s "$work/fibres.png")" -gt 10000 ]; then
  echo "PASS the picture of the fibres was written ($(stat -c %s "$work/fibres.png") bytes)"
else
  echo "FAIL no picture"; fail=1
fi
exit $fail
