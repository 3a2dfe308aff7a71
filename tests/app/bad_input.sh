#!/usr/bin/env bash
# Every bad input is refused: non-zero exit, one line naming the option (no PETSc
# traceback), and no summary.json. A valid run is the control: it must succeed and write one.
set -u
exe=${FIBREPERM_EXE:?}
src=${FIBREPERM_SOURCE_DIR:?}
np=${1:-1}
run() { mpirun --oversubscribe -n "$np" "$exe" "$@"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0; pass=0
expect_refused() { # expect_refused "<text the error must contain>" args...
  local want=$1; shift
  local out="$work/o$RANDOM"
  run -options_file "$src/input/permeability.opts" -output_dir "$out" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  if [ $rc -ne 0 ] && grep -q -- "$want" "$work/stderr" && [ ! -e "$out/summary.json" ] && [ "$(grep -c 'fibreperm: error' "$work/stderr")" -eq 1 ] \
     && ! grep -q 'PETSC ERROR' "$work/stderr"; then
    pass=$((pass+1)); echo "PASS refused ($*): $(grep 'fibreperm: error' "$work/stderr")"
  else
    fail=$((fail+1)); echo "FAIL ($*): rc=$rc, wanted '$want'"; cat "$work/stderr" | head -5
  fi
}
expect_refused "-fluid_viscosty" -fluid_viscosty 2e-3
expect_refused "-scene" -scene permeabilty
expect_refused "-fluid_viscosity" -fluid_viscosity 0
expect_refused "-fluid_viscosity" -fluid_viscosity -1e-3
expect_refused "-fluid_density" -fluid_density 0
expect_refused "-fibre_porosity" -fibre_porosity 1.2
expect_refused "-fibre_porosity" -fibre_porosity 0
expect_refused "-da_grid_x" -da_grid_x 0
expect_refused "-da_grid_y" -da_grid_y -4
expect_refused "-pressure_pc_mg_levels" -pressure_pc_type mg -pressure_pc_mg_levels 4
expect_refused "-flow_ksp_diagonal_scale" -flow_ksp_diagonal_scale
expect_refused "-pressure_pc_type pfmg" -pressure_pc_type pfmg
expect_refused "-flow_schur_pfmg_contrast" -flow_schur_pfmg_contrast -1
expect_refused "-domain_size" -domain_size 0.015,-1,0.0008
expect_refused "-domain_size" -bundle_thickness 0.02
expect_refused "needs effect 'bonds'" -effects breakage
expect_refused "unknown effect" -effects dragg
expect_refused "-boundary_y" -boundary_y sticky
expect_refused "-pressure_ksp_rtoll" -pressure_ksp_rtoll 1e-3
expect_refused "-da_grid_y" -da_grid_y 40
expect_refused "-fibre_length" -fibre_length 0.01
expect_refused "-couple_voidfraction" -couple_voidfraction exactly
expect_refused "-fibre_arrangement" -fibre_arrangement triangular
# malformed values: a number, an integer, a flag, a triple
expect_refused "-fluid_viscosity: expected a number" -fluid_viscosity abc
expect_refused "-da_grid_x: expected an integer" -da_grid_x 1.5
expect_refused "-flow_schur_direct: expected true or false" -flow_schur_direct maybe
expect_refused "-domain_size: expected three" -domain_size a,b,c
# DEM scene: a step above the critical one, and an option of another scene
expect_refused_in() { # expect_refused_in <opts file> "<text>" args...
  local file=$1 want=$2; shift 2
  local out="$work/d$RANDOM"
  run -options_file "$src/input/$file" -output_dir "$out" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  if [ $rc -ne 0 ] && grep -q -- "$want" "$work/stderr" && [ ! -e "$out/summary.json" ]; then
    pass=$((pass+1)); echo "PASS refused ($file $*): $(grep 'fibreperm: error' "$work/stderr")"
  else
    fail=$((fail+1)); echo "FAIL ($file $*): rc=$rc, wanted '$want'"; head -5 "$work/stderr"
  fi
}
expect_refused_in tension.opts "-dem_dt" -dem_dt 1e-3
expect_refused_in tension.opts "-inlet_velocity" -inlet_velocity 0.01
expect_refused_in cantilever.opts "-bond_radius_ratio" -bond_radius_ratio 1.5
expect_refused_in cantilever.opts "needs effect 'motion'" -effects_off motion
# a PETSc error inside the linear solve (here the user's -flow_ksp_error_if_not_converged
# with too few iterations): PETSc's message, then one fibreperm error line naming it,
# non-zero exit, no summary.json
out="$work/kspfail"
run -options_file "$src/input/permeability.opts" -output_dir "$out" -flow_ksp_error_if_not_converged \
  -flow_linear_max_it 2 >"$work/stdout" 2>"$work/stderr"
rc=$?
if [ $rc -ne 0 ] && grep -q "the linear solve stopped with PETSc error" "$work/stderr" && grep -q "DIVERGED_ITS" "$work/stderr" \
   && [ ! -e "$out/summary.json" ] && [ "$(grep -c 'fibreperm: error' "$work/stderr")" -eq 1 ]; then
  pass=$((pass+1)); echo "PASS failed solve reported: $(grep 'fibreperm: error' "$work/stderr")"
else
  fail=$((fail+1)); echo "FAIL failed solve not reported (rc=$rc)"; grep -v 'PETSC ERROR: #' "$work/stderr" | head -5
fi
# missing options file
out="$work/missing"
mpirun --oversubscribe -n "$np" "$exe" -options_file "$work/nope.opts" -output_dir "$out" >"$work/stdout" 2>"$work/stderr"
if [ $? -ne 0 ] && grep -q -- "-options_file" "$work/stderr" && [ ! -e "$out/summary.json" ]; then
  pass=$((pass+1)); echo "PASS refused missing options file: $(head -1 "$work/stderr")"
else
  fail=$((fail+1)); echo "FAIL missing options file not refused"
fi
# control: the same file without a bad option succeeds and writes a converged summary
out="$work/good"
if run -options_file "$src/input/permeability.opts" -output_dir "$out" >"$work/stdout" 2>"$work/stderr" \
   && grep -q '"converged": true' "$out/summary.json"; then
  pass=$((pass+1)); echo "PASS control run succeeded"
else
  fail=$((fail+1)); echo "FAIL control run"; cat "$work/stderr"
fi
# PETSc's end-of-solve viewers on the solver prefixes are read only inside KSPSolve,
# after the unused-option check: accepted, and they print; a misspelt one is refused
out="$work/viewers"
if run -options_file "$src/input/permeability.opts" -output_dir "$out" -flow_ksp_converged_reason \
     -darcy_ksp_converged_reason >"$work/stdout" 2>"$work/stderr" \
   && grep -q 'Linear flow_ solve converged' "$work/stdout" && grep -q 'Linear darcy_ solve converged' "$work/stdout" \
   && grep -q '"converged": true' "$out/summary.json"; then
  pass=$((pass+1)); echo "PASS -flow_ksp_converged_reason and -darcy_ksp_converged_reason accepted and printed"
else
  fail=$((fail+1)); echo "FAIL end-of-solve viewers"; head -5 "$work/stderr"
fi
expect_refused "-flow_ksp_converged_reasn" -flow_ksp_converged_reasn
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
