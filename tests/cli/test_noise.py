"""`vic noise DATASET [--out imu.yaml] [--json]` end to end: a static IMU recording in the EuRoC
format, generated here with known white noise and bias random walk (the truth), and the exit codes
of recordings it must reject (conventions "Command line")."""
import hashlib
import json
import math

import numpy as np

from conftest import assert_one_error_line, load_yaml, run_vic

RATE_HZ = 200.0
GYRO_DENSITY = 1.7e-4   # rad/s/sqrt(Hz)
GYRO_WALK = 2.0e-5      # rad/s^2/sqrt(Hz)
ACCEL_DENSITY = 2.0e-3  # m/s^2/sqrt(Hz)
ACCEL_WALK = 3.0e-4     # m/s^3/sqrt(Hz)
GRAVITY = 9.81
KALIBR_KEYS = ("gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
               "accelerometer_random_walk", "update_rate")
HEADER = ("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
          "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]")


def static_imu(duration_s, seed):
    """(t_ns, gyro, accel) of a unit at rest, z up: the conventions' IMU model, discrete white noise
    std = density sqrt(rate), bias steps of std = random walk / sqrt(rate)."""
    rng = np.random.default_rng(seed)
    n = int(round(duration_s * RATE_HZ))
    t_ns = 1_403_636_579_000_000_000 + np.arange(n, dtype=np.int64) * int(round(1e9 / RATE_HZ))
    sqrt_rate = math.sqrt(RATE_HZ)
    gyro_bias = np.array([3e-3, -2e-3, 1e-3]) + np.cumsum(
        rng.standard_normal((n, 3)) * (GYRO_WALK / sqrt_rate), axis=0)
    accel_bias = np.array([0.04, -0.02, 0.03]) + np.cumsum(
        rng.standard_normal((n, 3)) * (ACCEL_WALK / sqrt_rate), axis=0)
    gyro = gyro_bias + rng.standard_normal((n, 3)) * (GYRO_DENSITY * sqrt_rate)
    accel = np.array([0.0, 0.0, GRAVITY]) + accel_bias + rng.standard_normal((n, 3)) * (
        ACCEL_DENSITY * sqrt_rate)
    return t_ns, gyro, accel


def write_dataset(root, t_ns, gyro, accel):
    """A dataset folder holding only mav0/imu0/data.csv (EuRoC format); returns the CSV's path."""
    csv = root / "mav0" / "imu0" / "data.csv"
    csv.parent.mkdir(parents=True)
    with open(csv, "w") as f:
        f.write(HEADER + "\n")
        for k in range(len(t_ns)):
            g, a = gyro[k], accel[k]
            f.write(f"{t_ns[k]},{g[0]:.9g},{g[1]:.9g},{g[2]:.9g},{a[0]:.9g},{a[1]:.9g},{a[2]:.9g}\n")
    return csv


def sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


# --- a static recording: the truth comes back -----------------------------------------------------

def test_static_recording_identifies_the_generated_noise(tmp_path):
    csv = write_dataset(tmp_path / "static", *static_imu(30 * 60, seed=5))  # 30 min at 200 Hz
    before = sha256(csv)
    out = tmp_path / "result" / "imu.yaml"
    proc = run_vic("noise", tmp_path / "static", "--out", out, "--json", check_code=0)

    result = json.loads(proc.stdout)
    assert math.isclose(result["gyroscope_noise_density"], GYRO_DENSITY, rel_tol=0.10), result
    assert math.isclose(result["accelerometer_noise_density"], ACCEL_DENSITY, rel_tol=0.10), result
    assert math.isclose(result["update_rate"], RATE_HZ, rel_tol=1e-6), result

    imu = load_yaml(out)
    for key in KALIBR_KEYS:
        assert isinstance(imu[key], float), (key, imu.get(key))
        assert math.isfinite(imu[key]) and imu[key] > 0.0, (key, imu[key])
        assert math.isclose(imu[key], result[key], rel_tol=1e-6), (key, imu[key], result[key])
    assert math.isclose(imu["gyroscope_noise_density"], GYRO_DENSITY, rel_tol=0.10), imu

    assert sha256(csv) == before, "vic noise modified its input"
    assert sorted(p.name for p in csv.parent.iterdir()) == ["data.csv"]


def test_without_out_prints_imu_yaml(tmp_path):
    write_dataset(tmp_path / "static", *static_imu(60, seed=6))
    proc = run_vic("noise", tmp_path / "static", check_code=0)
    for key in KALIBR_KEYS:
        assert f"\n{key}:" in "\n" + proc.stdout, proc.stdout


def test_help():
    proc = run_vic("noise", "--help", check_code=0)
    for word in ("DATASET", "--out", "--json"):
        assert word in proc.stdout, proc.stdout


# --- rejected recordings ------------------------------------------------------------------------

def test_missing_folder_is_bad_input(tmp_path):
    message = assert_one_error_line(run_vic("noise", tmp_path / "nowhere", check_code=2))
    assert "nowhere" in message


def test_nan_row_is_bad_input_with_file_and_line(tmp_path):
    t_ns, gyro, accel = static_imu(60, seed=7)
    gyro[100, 1] = float("nan")
    csv = write_dataset(tmp_path / "nan", t_ns, gyro, accel)
    message = assert_one_error_line(run_vic("noise", tmp_path / "nan", check_code=2))
    assert message.startswith(f"{csv}:102:"), message  # the header is line 1, sample 0 line 2


def test_non_monotonic_time_is_bad_input(tmp_path):
    t_ns, gyro, accel = static_imu(60, seed=8)
    t_ns[[200, 201]] = t_ns[[201, 200]]
    csv = write_dataset(tmp_path / "backwards", t_ns, gyro, accel)
    message = assert_one_error_line(run_vic("noise", tmp_path / "backwards", check_code=2))
    assert message.startswith(f"{csv}:203:"), message


def test_too_short_is_bad_input(tmp_path):
    write_dataset(tmp_path / "short", *static_imu(5, seed=9))  # 5 s, 1000 samples
    message = assert_one_error_line(run_vic("noise", tmp_path / "short", check_code=2))
    assert "too short" in message, message


def test_moving_unit_is_not_static(tmp_path):
    t_ns, gyro, accel = static_imu(5 * 60, seed=10)
    middle = len(t_ns) // 2
    gyro[middle:middle + int(2 * RATE_HZ), 2] += 1.0  # a 2 s turn at 1 rad/s about z (vertical)
    write_dataset(tmp_path / "moving", t_ns, gyro, accel)
    message = assert_one_error_line(run_vic("noise", tmp_path / "moving", check_code=1))
    assert "not static" in message, message
