#!/usr/bin/env bash
# One set of bits on every x86-64, so that a run restarts on any node of a mixed cluster
# (docs/performance.md, "The same bits on every CPU"): granfv built for x86-64-v2 (SSE4.2: no
# FMA, no AVX) against this build (-march=native: AVX2 or AVX-512, batches of 4 or 8 doubles),
# every shipped scene's final checkpoint byte for byte (tools/same_bits).
# Usage: same_bits_across_isas.sh SOURCE_DIR BUILD_DIR GRANFV
set -euo pipefail
src=$1
build=$2
granfv=$3
dir=$build/isa-x86-64-v2
cmake -S "$src" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DGRANFV_NATIVE=OFF -DGRANFV_TESTS=OFF \
  -DCMAKE_CXX_FLAGS=-march=x86-64-v2 > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
cmake --build "$dir" -j "$(nproc)" --target granfv >> "$dir.log" 2>&1 || { tail -40 "$dir.log"; exit 1; }
"$src/tools/same_bits" "$dir/granfv" "$granfv"
