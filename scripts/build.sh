#!/usr/bin/env bash
# Installs missing Debian packages, then configures and builds jamsweep in Release under build/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh "$@"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DJAMSWEEP_WERROR=ON >/dev/null
cmake --build build -j"$(nproc)"
