#!/usr/bin/env bash
# The device check for the CUDA detector, in one short run on a machine with a GPU: build (CUDA on),
# run the CPU/CUDA parity test and bench/detect, print the GPU. Used with the `device` tool:
#   bash scripts/gpu-check.sh [DATA_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${1:-../shared/data}
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader || true
command -v cmake >/dev/null || { echo "cmake missing: run scripts/install-deps.sh first"; exit 1; }
cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release -DLANEMAP_CUDA=ON -DCMAKE_CUDA_ARCHITECTURES=90 -DLANEMAP_DATA_DIR="$(realpath "$DATA")" >/dev/null
cmake --build build-gpu -j"$(nproc)" --target test_device_parity bench_detect lanemap
./build-gpu/tests/test_device_parity
bench/detect build-gpu "$DATA"
