#!/usr/bin/env python3
"""Prints a calibration result (vic calibrate --json) against a simulator's truth.yaml.

Errors follow the conventions: rotation error d with R_true = R_est Exp(d) (mrad), translation error of
p_imu_cam (mm), time-shift error (us), each with the reported 1-sigma and the error in sigmas.
"""
import json
import sys

import numpy as np
import yaml


def log_so3(R):
    c = max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0))
    angle = np.arccos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-9:
        return 0.5 * w
    return angle / (2.0 * np.sin(angle)) * w


def p_imu_cam(T_cam_imu):
    return -T_cam_imu[:3, :3].T @ T_cam_imu[:3, 3]


def errors_against_truth(truth, result):
    """The first camera's errors (rotation d in rad, p_imu_cam in m, time shift in s) of a result
    object against a truth.yaml mapping."""
    cam = result["cameras"][0]
    T_true = np.array(truth["T_cam_imu"], dtype=float)
    T_est = np.array(cam["T_cam_imu"], dtype=float)
    d = log_so3(T_est[:3, :3].T @ T_true[:3, :3])
    dp = p_imu_cam(T_est) - p_imu_cam(T_true)
    dt = cam["timeshift_cam_imu"] - float(truth["timeshift_cam_imu"])
    return d, dp, dt


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: compare_truth.py TRUTH.yaml RESULT.json")
    with open(sys.argv[1]) as f:
        truth = yaml.safe_load(f)
    with open(sys.argv[2]) as f:
        result = json.load(f)
    cam = result["cameras"][0]
    T_est = np.array(cam["T_cam_imu"], dtype=float)
    d, dp, dt = errors_against_truth(truth, result)
    s_rot = np.array(cam["sigma_rotation_rad"])
    s_tr = np.array(cam["sigma_translation_m"])
    s_t = cam["sigma_timeshift_s"]

    print(f"vic {result['vic_version']}  backend {result['backend']}  imu model {result['imu_model']}  "
          f"converged {result['converged']}  iterations {result['iterations']}  "
          f"runtime {result['runtime_s']:.3f} s")
    print(f"reprojection RMS {result['residuals']['reprojection_rms_px']:.3f} px, "
          f"normalised cost {result['residuals']['normalized_cost']:.3f}")
    print(f"{'quantity':<22}{'estimate':>28}{'error':>28}{'1-sigma':>28}")
    print(f"{'rotation [mrad]':<22}{'':>28}{np.array2string(d * 1e3, precision=3):>28}"
          f"{np.array2string(s_rot * 1e3, precision=3):>28}")
    print(f"{'p_imu_cam [mm]':<22}{np.array2string(p_imu_cam(T_est) * 1e3, precision=2):>28}"
          f"{np.array2string(dp * 1e3, precision=3):>28}{np.array2string(s_tr * 1e3, precision=3):>28}")
    print(f"{'timeshift [us]':<22}{cam['timeshift_cam_imu'] * 1e6:>28.2f}{dt * 1e6:>28.2f}{s_t * 1e6:>28.2f}")


if __name__ == "__main__":
    main()
