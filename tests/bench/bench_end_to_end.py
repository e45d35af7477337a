#!/usr/bin/env python3
"""Images to result, against the bar Kalibr set on the same kind of data.

The brief's reference: Kalibr, on 20 s of simulated EuRoC-grade images (385 frames of a Kalibr
AprilGrid, 200 Hz IMU, 3 ms time shift), took 31 s and 434 MiB end to end and was off by 0.06 mrad,
0.27 mm and 5 us. This benchmark simulates such datasets with rendered images (`vic simulate
--images`), then times what a user runs: `vic detect` (every image) and `vic calibrate` (batch-ml,
`calibrated`, time shift estimated). It prints, per seed, the wall time and peak memory of the two
commands and the errors against the simulator's truth (norms over the axes) with the reported
1-sigma, then the RMS over the seeds. For reference it also calibrates the simulator's own corners
(no images; 0.3 px Gaussian noise per axis), which are noisier than corners detected in the images.

usage: bench_end_to_end.py VIC_BINARY [SEEDS]
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from compare_truth import errors_against_truth  # noqa: E402  (the tool's error definitions)

KALIBR_WALL_S = 31.0
KALIBR_PEAK_MIB = 434.0
KALIBR_ERRORS = (0.06, 0.27, 5.0)  # mrad, mm, us


def run_measured(cmd):
    """Runs cmd in a child Python that reports the command's own peak RSS."""
    probe = (
        "import resource,subprocess,sys,time;"
        "t=time.perf_counter();r=subprocess.run(sys.argv[1:],stdout=subprocess.PIPE,stderr=subprocess.PIPE);"
        "w=time.perf_counter()-t;"
        "sys.stderr.write(r.stderr.decode());"
        "sys.stdout.write(r.stdout.decode());"
        "print('\\n@@',r.returncode,w,resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
    )
    proc = subprocess.run([sys.executable, "-c", probe] + cmd, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True)
    out, _, tail = proc.stdout.rpartition("\n@@ ")
    rc, wall, maxrss_kib = tail.split()
    if int(rc) != 0:
        sys.exit(f"{' '.join(cmd)} exited {rc}: {proc.stderr.strip()}")
    return float(wall), int(maxrss_kib) / 1024.0, out


def errors(truth_path, result):
    with open(truth_path) as f:
        truth = yaml.safe_load(f)
    d, dp, dt = errors_against_truth(truth, result)
    return np.linalg.norm(d) * 1e3, np.linalg.norm(dp) * 1e3, abs(dt) * 1e6


def sigmas(result):
    """The reported 1-sigma of the same three quantities (norms of the per-axis sigmas)."""
    cam = result["cameras"][0]
    return (np.linalg.norm(cam["sigma_rotation_rad"]) * 1e3, np.linalg.norm(cam["sigma_translation_m"]) * 1e3,
            cam["sigma_timeshift_s"] * 1e6)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__.strip().splitlines()[-1])
    vic = os.path.abspath(sys.argv[1])
    seeds = int(sys.argv[2]) if len(sys.argv) == 3 else 5
    cpu = "unknown CPU"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    print(f"bench_end_to_end: {os.cpu_count()} cores of {cpu}")
    print(f"{'seed':>4} {'frames':>6} {'detect s':>9} {'calib s':>8} {'total s':>8} {'peak MiB':>9} "
          f"{'rot mrad':>9} {'trans mm':>9} {'shift us':>9} {'(1-sigma: mrad mm us)':>22} | "
          f"simulated corners: {'mrad':>6} {'mm':>6} {'us':>6}")
    rows = []
    work = tempfile.mkdtemp(prefix="vic_bench_e2e_")
    try:
        for seed in range(1, seeds + 1):
            data = os.path.join(work, f"seed{seed}")
            config = os.path.join(work, f"seed{seed}.yaml")
            with open(config, "w") as f:
                f.write(f"seed: {seed}\nduration_s: 20\nimu_rate_hz: 200\ncamera_rate_hz: 20\n"
                        f"timeshift_cam_imu: 0.003\nimages: true\n")
            subprocess.run([vic, "simulate", config, data], check=True, stdout=subprocess.DEVNULL)
            corners = os.path.join(data, "mav0", "cam0", "corners.csv")
            simulated = os.path.join(work, f"seed{seed}_simulated_corners")
            shutil.copytree(data, simulated, ignore=shutil.ignore_patterns("*.png"))
            with open(os.path.join(data, "mav0", "cam0", "data.csv")) as f:
                frames = sum(1 for line in f if line.strip() and not line.startswith("#"))
            os.remove(corners)

            calibrate = [vic, "calibrate", "--backend", "batch-ml", "--imu-model", "calibrated", "--json"]
            wall_detect, mem_detect, _ = run_measured([vic, "detect", data])
            wall_cal, mem_cal, out = run_measured(calibrate + [data])
            e = errors(os.path.join(data, "truth.yaml"), json.loads(out))
            sigma = sigmas(json.loads(out))
            _, _, out_simulated = run_measured(calibrate + [simulated])
            e_simulated = errors(os.path.join(data, "truth.yaml"), json.loads(out_simulated))
            total = wall_detect + wall_cal
            peak = max(mem_detect, mem_cal)
            rows.append((total, peak) + e + e_simulated)
            print(f"{seed:>4} {frames:>6} {wall_detect:>9.2f} {wall_cal:>8.2f} {total:>8.2f} {peak:>9.1f} "
                  f"{e[0]:>9.3f} {e[1]:>9.3f} {e[2]:>9.2f} {sigma[0]:>7.3f} {sigma[1]:>6.3f} {sigma[2]:>6.1f}  | "
                  f"{'':>19}{e_simulated[0]:>6.3f} {e_simulated[1]:>6.3f} "
                  f"{e_simulated[2]:>6.2f}", flush=True)
            shutil.rmtree(data)
            shutil.rmtree(simulated)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    a = np.array(rows)
    rms = np.sqrt(np.mean(a[:, 2:] ** 2, axis=0))
    mean_total = a[:, 0].mean()
    print(f"mean images-to-result wall {mean_total:.2f} s ({KALIBR_WALL_S / mean_total:.1f}x faster than "
          f"Kalibr's {KALIBR_WALL_S:.0f} s), peak memory {a[:, 1].max():.0f} MiB (Kalibr {KALIBR_PEAK_MIB:.0f} MiB)")
    print(f"RMS error over {seeds} seeds, detected corners: {rms[0]:.3f} mrad, {rms[1]:.3f} mm, {rms[2]:.2f} us "
          f"(Kalibr: {KALIBR_ERRORS[0]} mrad, {KALIBR_ERRORS[1]} mm, {KALIBR_ERRORS[2]:.0f} us); "
          f"the simulator's corners (0.3 px noise, no images): {rms[3]:.3f} mrad, {rms[4]:.3f} mm, {rms[5]:.2f} us")


if __name__ == "__main__":
    main()
