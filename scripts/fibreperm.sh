#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (as root, Debian's packages only):
#   scripts/fibreperm.sh run    install what is missing, build, run the permeability scene on 2 ranks
#   scripts/fibreperm.sh test   install what is missing, build, run the whole test suite (ctest)
#   scripts/fibreperm.sh build  install what is missing and build
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-run}

packages=(build-essential cmake pkg-config git petsc-dev libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
          libeigen3-dev libmetis-dev python3 python3-numpy python3-h5py python3-matplotlib)
# The test suite only: a one-node Slurm cluster for the job scripts (tests/jobs/slurm_cluster.sh).
# The packages' services are not used (nor started by this script): the test starts its own daemons.
if [ "$what" = test ]; then packages+=(slurmctld slurmd slurm-client munge); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# One node: skip Open MPI's probing of network layers it will not use (0.2 s per launch).
export OMPI_MCA_pml=${OMPI_MCA_pml:-ob1}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"

case "$what" in
  build) ;;
  run) mpirun --oversubscribe -n 2 build/fibreperm -options_file input/permeability.opts ;;
  test) cd build && ctest --output-on-failure --timeout 600 ;;
  *) echo "usage: $0 run|test|build" >&2; exit 2 ;;
esac
