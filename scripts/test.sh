#!/usr/bin/env bash
# Builds jamsweep (installing what is missing, LAMMPS included for the cross-check) and runs the
# whole test suite with CTest: the MPI backend's tests under mpirun, and the command-line tests a
# second time against build/cli/nompi/jamsweep, the front end built without the MPI backend (as
# -DJAMSWEEP_MPI=OFF builds it: only cli/RunCommand.cpp and the MPI library differ, so the build
# compiles that one file twice instead of building everything again).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --with-lammps
ctest --test-dir build --output-on-failure -j"$(nproc)"
