#!/usr/bin/env bash
# Builds jamsweep (installing what is missing, LAMMPS included for the cross-check) and runs the
# whole test suite with CTest: the MPI backend's tests under mpirun, and (when MPI is found, as
# here) the command-line tests a second time against build/cli/nompi/jamsweep, the front end built
# without the MPI backend (as -DJAMSWEEP_MPI=OFF builds it: only cli/RunCommand.cpp and the MPI
# library differ, so the build compiles that one file twice instead of building everything again).
# -DJAMSWEEP_MPI=OFF itself is only configured, which checks its CMake branches in seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --with-lammps
ctest --test-dir build --output-on-failure -j"$(nproc)"
cmake -S . -B build-nompi -DCMAKE_BUILD_TYPE=Release -DJAMSWEEP_WERROR=ON -DJAMSWEEP_MPI=OFF >/dev/null
