#!/usr/bin/env bash
# The main job on an embedded default: simulate a 20 s EuRoC-like dataset (AprilGrid, 200 Hz IMU,
# 20 Hz camera, 3 ms time shift), calibrate it with batch-ml and print the result against the truth,
# then diagnose it against Hol 2010's model (no time shift): vic must name the time shift.
# Installs what is missing and builds vic first.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export CCACHE_BASEDIR="$root"
bash tools/install-deps.sh

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build build -j "$(nproc)" --target vic_cli >&2

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/config.yaml" <<'YAML'
seed: 7
duration_s: 20
timeshift_cam_imu: 0.003
YAML
build/bin/vic simulate "$work/config.yaml" "$work/sim"
build/bin/vic calibrate "$work/sim" --backend batch-ml --imu-model calibrated --json > "$work/result.json"
/usr/bin/python3 tools/compare_truth.py "$work/sim/truth.yaml" "$work/result.json"
echo
echo "== vic diagnose (base model: calibrated, no time shift)"
build/bin/vic diagnose "$work/sim"
