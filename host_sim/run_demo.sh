#!/usr/bin/env bash
# The main job. Today: builds the host tools, turns the CAN-matrix conformance vectors into a candump log
# (one frame per 10 ms on can0) and decodes it through the generated codec and the E2E check, printing
# one line per frame. Installs missing Debian packages first.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MU_JOBS:-$(nproc)}
out=${MU_DEMO_OUT:-build/demo}

bash toolchain/install-deps.sh host
echo "=== building host tools (preset host) ==="
cmake --preset host >/dev/null
cmake --build --preset host -j "$jobs" --target mu_decode

mkdir -p "$out"
log="$out/conformance_vectors.log"
# TSV columns: message, can_id, counter, signals, payload hex. Header line skipped.
awk -F'\t' 'NR > 1 && $1 != "" {
  printf "(%010d.%06d) can0 %s#%s\n", 1700000000, (NR - 2) * 10000, toupper(substr($2, 3)), $5
}' tests/contract/data/can_matrix_vectors.tsv > "$log"
echo "=== $log: $(wc -l < "$log") frames; decoded: ==="
build/host/can_dbc/mu_decode "$log"
