"""Issue 5, acceptance 3, end to end through the command line: `vic simulate` with images -> detection
-> `vic calibrate` (batch-ml) recovers the truth (truth.yaml) as well as calibrating the same
dataset's exact corners does, within 1.5 times the error.

Each seed's dataset holds both: the simulator's corners.csv without pixel noise (the exact
corners, which `vic calibrate` uses since corners.csv wins) and the rendered images (blur, grey
noise), which `vic calibrate --redetect` detects in memory. The errors of T_cam_imu (rotation,
p_imu_cam) and of the time shift are taken in units of the exact calibration's own sigmas and their
squares summed over all seeds and components: over 3 seeds x 7 components the exact sum is a
chi-square of 21 degrees of freedom, so the ratio is not at the mercy of one lucky seed (both runs
share the IMU noise; detection only adds its own pixel error).

Rendering dominates the runtime (a few seconds per seed in Release); the sanitizer build skips this
test (label no-sanitizer in tests/cli/CMakeLists.txt).
"""
import hashlib
import json

import numpy as np

from conftest import load_yaml, run_vic

SEEDS = (1, 2, 3)
MAX_ERROR_RATIO = 1.5

CONFIG = """\
seed: {seed}
duration_s: 10
camera_rate_hz: 8
images: true
pixel_noise_px: 0
"""


def so3_log(R):
    """The rotation vector of R (|angle| < pi)."""
    angle = np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w if angle < 1e-12 else w * angle / np.sin(angle)


def folder_digest(root):
    """Every file's path and content hash below root."""
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.rglob("*")) if p.is_file()}


def calibrate(dataset, *flags):
    proc = run_vic("calibrate", dataset, "--json", *flags, check_code=0)
    result = json.loads(proc.stdout)
    assert result["converged"]
    return result["cameras"][0]


def errors(camera, truth):
    """Rotation error (rad, in R_cam_imu = R^ Exp(d)), p_imu_cam error (m), time shift error (s)."""
    T = np.array(camera["T_cam_imu"], dtype=float)
    T_true = np.array(truth["T_cam_imu"], dtype=float).reshape(4, 4)
    d_rotation = so3_log(T[:3, :3].T @ T_true[:3, :3])
    p_imu_cam = -T[:3, :3].T @ T[:3, 3]
    p_imu_cam_true = -T_true[:3, :3].T @ T_true[:3, 3]
    d_timeshift = camera["timeshift_cam_imu"] - truth["timeshift_cam_imu"]
    return np.concatenate([d_rotation, p_imu_cam - p_imu_cam_true, [d_timeshift]])


def test_calibration_from_detected_corners_is_as_good_as_from_exact_ones(tmp_path):
    sum_sq_exact = 0.0
    sum_sq_detected = 0.0
    for seed in SEEDS:
        config = tmp_path / f"seed{seed}.yaml"
        config.write_text(CONFIG.format(seed=seed))
        dataset = tmp_path / f"seed{seed}"
        run_vic("simulate", config, dataset, check_code=0)
        truth = load_yaml(dataset / "truth.yaml")
        before = folder_digest(dataset)

        exact = calibrate(dataset)
        detected = calibrate(dataset, "--redetect")
        # Detection ran in memory: the dataset, its corners.csv included, is as the simulator wrote it.
        assert folder_digest(dataset) == before

        sigma = np.concatenate([exact["sigma_rotation_rad"], exact["sigma_translation_m"],
                                [exact["sigma_timeshift_s"]]])
        z_exact = errors(exact, truth) / sigma
        z_detected = errors(detected, truth) / sigma
        # The runs differ by what detection adds; the same corners again would give the same numbers.
        assert not np.array_equal(z_exact, z_detected)
        sum_sq_exact += float(z_exact @ z_exact)
        sum_sq_detected += float(z_detected @ z_detected)

    ratio = np.sqrt(sum_sq_detected / sum_sq_exact)
    print(f"sum of squared normalised errors over {len(SEEDS)} seeds: exact corners {sum_sq_exact:.2f}, "
          f"detected {sum_sq_detected:.2f}, ratio of the RMS errors {ratio:.3f}")
    assert ratio <= MAX_ERROR_RATIO, (
        f"detected corners: RMS normalised error {np.sqrt(sum_sq_detected / (7 * len(SEEDS))):.3f}, "
        f"exact corners: {np.sqrt(sum_sq_exact / (7 * len(SEEDS))):.3f} (ratio {ratio:.3f})")
