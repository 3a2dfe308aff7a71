#!/usr/bin/env bash
# Every bad input is refused: non-zero exit, exactly one 'fibreperm: error' line that
# names the option (or file) and contains the expected text, no PETSc traceback, and no
# summary.json. Covered: misspelt options, every scene's out-of-range values, malformed
# values, NaN and inf, options given without their value, effects a scene does not run
# or that cannot give its result, options files with garbage bytes, duplicated keys or
# lines that are not options, values whose derived quantities overflow (cell counts,
# sphere counts, DEM step counts, the cantilever's small-deflection limit), and restart
# files of every wrong kind. Control runs must succeed and write a summary.
set -u
exe=${FIBREPERM_EXE:?}
src=${FIBREPERM_SOURCE_DIR:?}
np=${1:-1}
# A hang is a failure too: every run ends within 120 s.
run() { timeout 120 mpirun --oversubscribe -n "$np" "$exe" "$@"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0; pass=0; k=0

# refuse <options file in input/, or - for none> "<text the error line must contain>" args...
refuse() {
  local file=$1 want=$2; shift 2
  local out="$work/o$((k++))" opts=()
  [ "$file" != - ] && opts=(-options_file "$src/input/$file")
  run "${opts[@]}" -output_dir "$out" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$?
  local lines; lines=$(grep -c 'fibreperm: error' "$work/stderr")
  if [ $rc -ne 0 ] && [ "$lines" -eq 1 ] && grep 'fibreperm: error' "$work/stderr" | grep -q -F -- "$want" \
     && [ ! -e "$out/summary.json" ] && ! grep -q 'PETSC ERROR' "$work/stderr"; then
    pass=$((pass+1)); echo "PASS refused ($file $*): $(grep 'fibreperm: error' "$work/stderr")"
  else
    fail=$((fail+1)); echo "FAIL ($file $*): rc=$rc, $lines error lines, wanted '$want'"; head -5 "$work/stderr"
  fi
}

P=permeability.opts B=bending.opts T=tension.opts C=cantilever.opts S=porous_slab.opts

# --- names: misspelt options, scenes, effects, values not among the choices
refuse $P "-fluid_viscosty" -fluid_viscosty 2e-3
refuse $P "-pressure_ksp_rtoll" -pressure_ksp_rtoll 1e-3
refuse $P "-flow_ksp_converged_reasn" -flow_ksp_converged_reasn
refuse $P "-scene" -scene permeabilty
refuse $P "unknown effect" -effects dragg
refuse $P "-boundary_y" -boundary_y sticky
refuse $P "-couple_voidfraction" -couple_voidfraction exactly
refuse $P "-fibre_arrangement" -fibre_arrangement triangular
refuse $P "-drag_closure" -drag_closure ergun
refuse $P "-drag_closure_arrangement" -drag_closure_arrangement pentagonal
refuse $P "-fibre_volume" -fibre_volume ellipsoid
refuse $B "-output_series" -output_series particles,bond
refuse $P "-bundle_model" -bundle_model layered
refuse $P "-accuracy" -accuracy precise
refuse $P "-balance" -balance everything
refuse $P "-flow_convection_scheme" -flow_convection_scheme upwind
refuse $P "-pressure_pc_type pfmg" -pressure_pc_type pfmg
# --- out of range, every scene
refuse $P "-fluid_viscosity" -fluid_viscosity 0
refuse $P "-fluid_viscosity" -fluid_viscosity -1e-3
refuse $P "-fluid_density" -fluid_density 0
refuse $P "-fibre_porosity" -fibre_porosity 1.2
refuse $P "-fibre_porosity" -fibre_porosity 0
refuse $P "-da_grid_x" -da_grid_x 0
refuse $P "-da_grid_y" -da_grid_y -4
refuse $P "-pressure_pc_mg_levels" -pressure_pc_type mg -pressure_pc_mg_levels 4
refuse $P "-flow_ksp_diagonal_scale" -flow_ksp_diagonal_scale
refuse $P "-flow_schur_pfmg_contrast" -flow_schur_pfmg_contrast -1
refuse $P "-domain_size" -domain_size 0.015,-1,0.0008
refuse $P "-domain_size" -bundle_thickness 0.02
refuse $P "-da_grid_y" -da_grid_y 40
refuse $P "-fibre_length" -fibre_length 0.01
refuse $P "-couple_filter_width" -couple_filter_width 1
refuse $P "-couple_porosity_floor" -couple_porosity_floor 1.5
refuse $P "-fibre_sphere_spacing" -fibre_sphere_spacing 0.2
refuse $B "-couple_interval" -couple_interval -1
refuse $B "-output_interval" -output_interval -1
refuse $B "-checkpoint_interval" -checkpoint_interval -1
refuse $B "-dem_dt_safety" -dem_dt_safety 2
refuse $B "-dem_dt" -dem_dt 1e-3
refuse $T "-dem_dt" -dem_dt 1e-3
refuse $T "-tension_grip_spheres" -tension_grip_spheres 0
refuse $C "-bond_radius_ratio" -bond_radius_ratio 1.5
refuse $C "-cantilever_clamped_spheres" -cantilever_clamped_spheres 0
refuse $C "-damping_coefficient" -damping_coefficient 2
refuse $S "-zone_porosity" -zone_porosity 2
refuse $B "-contact_model" -contact_model coulomb
refuse $B "-contact_normal_stiffness" -contact_model linear_spring_dashpot
# --- an option of another scene
refuse $T "-inlet_velocity" -inlet_velocity 0.01
refuse $C "-restart" -restart "$work/none.h5"
# --- malformed values: a number, an integer, a flag, a triple; NaN and inf
refuse $P "-fluid_viscosity: expected a number" -fluid_viscosity abc
refuse $P "-da_grid_x: expected an integer" -da_grid_x 1.5
refuse $P "-flow_schur_direct: expected true or false" -flow_schur_direct maybe
refuse $P "-domain_size: expected three" -domain_size a,b,c
refuse $P "-fluid_viscosity: value must be finite" -fluid_viscosity nan
refuse $P "-inlet_velocity: value must be finite" -inlet_velocity inf
refuse $P "-fibre_porosity: value must be finite" -fibre_porosity -inf
refuse $P "-domain_size" -domain_size 0.015,nan,0.0008
# --- an option that needs a value, given without one
refuse $P "-fluid_density needs a value" -fluid_density
refuse $P "-domain_size needs a value" -domain_size
refuse $P "-drag_closure needs a value" -drag_closure
refuse $B "-end_time needs a value" -end_time
# --- effects: not run by the scene, missing for its result, missing their prerequisite
refuse $P "does not run effect 'motion'" -effects motion
refuse $P "needs effect 'drag'" -effects_off drag
refuse $P "needs effect 'bonds'" -effects breakage
refuse $B "needs effect 'gravity'" -effects buoyancy
refuse $C "needs effect 'motion'" -effects_off motion
# --- values whose derived quantities overflow or leave the model's range
refuse $P "-domain_size: Lx = 1e+300 m" -domain_size 1e300,0.0008,0.0008
refuse $P "-domain_size: Lz = 1e-300 m" -domain_size 0.015,0.0008,1e-300
refuse $P "-da_grid_x/y/z" -da_grid_x 100000 -da_grid_y 100000 -da_grid_z 100000
refuse $P "-fibre_diameter 1e-300 m" -fibre_diameter 1e-300
refuse $B "spheres per fibre: at most 1e7" -fibre_diameter 1e-300
refuse $T "spheres per fibre: at most 1e7" -fibre_length 1e300
refuse $B "-fibre_density" -fibre_density 1e300
refuse $B "-end_time 1e+10 s needs" -end_time 1e10
refuse $B "DEM steps of" -bond_normal_stiffness 1e300
refuse $B "is shorter than one DEM step" -end_time 1e-12
refuse $C "the linear beam reference holds for small deflections" -load_per_length 1e6
refuse $T "-tension_strain_rate 1e+300 1/s reaches" -tension_strain_rate 1e300
refuse $T "-tension_strain_rate 1e-300 1/s" -tension_strain_rate 1e-300
# --- options files: garbage bytes, non-ASCII text, duplicated keys, a line that is not an option
printf -- '-scene permeability\n-fluid_density 1000\x01\n' >"$work/ctrl.opts"
printf -- '-fluid_viscosity 1e-3 \xc2\xb5\n# a comment may hold \xc2\xb5\n' >"$work/utf8.opts"
printf -- '-da_grid_x 30\n-inlet_velocity 0.01\n-da_grid_x 60\n' >"$work/dup.opts"
printf -- '# the dash is missing\nfluid_viscosity 1e-3\n' >"$work/word.opts"
head -c 4096 "$exe" >"$work/binary.opts"
refuse $P "line 2: byte 0x01" -options_file "$work/ctrl.opts"
refuse $P "line 1: byte 0xc2" -options_file "$work/utf8.opts"
refuse $P "line 3: -da_grid_x is given again (first on line 1)" -options_file "$work/dup.opts"
refuse $P "line 2: 'fluid_viscosity' is not an option" -options_file "$work/word.opts"
refuse - "is not text" -options_file "$work/binary.opts"
refuse $P "-options_file needs a file name" -options_file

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
# missing options file: exit 2
out="$work/missing"
run -options_file "$work/nope.opts" -output_dir "$out" >"$work/stdout" 2>"$work/stderr"
rc=$?
if [ $rc -eq 2 ] && grep -q -- "-options_file: cannot read" "$work/stderr" && [ ! -e "$out/summary.json" ] \
   && [ "$(grep -c 'fibreperm: error' "$work/stderr")" -eq 1 ]; then
  pass=$((pass+1)); echo "PASS refused missing options file (exit 2): $(head -1 "$work/stderr")"
else
  fail=$((fail+1)); echo "FAIL missing options file not refused (rc=$rc)"
fi
# control: the same file without a bad option succeeds and writes a converged summary
good="$work/good"
if run -options_file "$src/input/permeability.opts" -output_dir "$good" >"$work/stdout" 2>"$work/stderr" \
   && grep -q '"converged": true' "$good/summary.json"; then
  pass=$((pass+1)); echo "PASS control run succeeded"
else
  fail=$((fail+1)); echo "FAIL control run"; cat "$work/stderr"
fi
# restart files of every wrong kind (the bending scene): none, a directory, an empty
# file, a text file, an HDF5 file that is not a checkpoint
: >"$work/empty.h5"
refuse $B "-restart $work/nothing.h5: no such readable file" -restart "$work/nothing.h5"
refuse $B "-restart $work: not an HDF5 file" -restart "$work"
refuse $B "-restart $work/empty.h5: not an HDF5 file" -restart "$work/empty.h5"
refuse $B "not an HDF5 file" -restart "$good/summary.json"
refuse $B "not a fibreperm checkpoint" -restart "$good/fields.h5"
# PETSc's end-of-solve viewers on the solver prefixes are read only inside KSPSolve,
# after the unused-option check: accepted, and they print
out="$work/viewers"
if run -options_file "$src/input/permeability.opts" -output_dir "$out" -flow_ksp_converged_reason \
     -darcy_ksp_converged_reason >"$work/stdout" 2>"$work/stderr" \
   && grep -q 'Linear flow_ solve converged' "$work/stdout" && grep -q 'Linear darcy_ solve converged' "$work/stdout" \
   && grep -q '"converged": true' "$out/summary.json"; then
  pass=$((pass+1)); echo "PASS -flow_ksp_converged_reason and -darcy_ksp_converged_reason accepted and printed"
else
  fail=$((fail+1)); echo "FAIL end-of-solve viewers"; head -5 "$work/stderr"
fi
# an option repeated on the command line is PETSc's override (the last wins), not an error
out="$work/override"
if run -options_file "$src/input/permeability.opts" -output_dir "$out" -fibre_porosity 0.5 -fibre_porosity 0.65 \
     >"$work/stdout" 2>"$work/stderr" && grep -q '"converged": true' "$out/summary.json" \
   && [ "$(grep -o '"dimensionless_permeability": [^,]*' "$out/summary.json")" = \
        "$(grep -o '"dimensionless_permeability": [^,]*' "$good/summary.json")" ]; then
  pass=$((pass+1)); echo "PASS a repeated command-line option: the last wins (K as the control's)"
else
  fail=$((fail+1)); echo "FAIL repeated command-line option"; head -5 "$work/stderr"
fi
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
