#!/usr/bin/env bash
# Builds jamsweep (installing what is missing, LAMMPS included for the cross-check) and runs the
# whole test suite with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh --with-lammps
ctest --test-dir build --output-on-failure -j"$(nproc)"
