"""`vic simulate [CONFIG.yaml] OUT_DIR`: the folder layout of conventions "Dataset folder", the
truth.yaml keys, stdout/stderr roles and determinism."""
import csv
import filecmp

import numpy as np
import yaml

from conftest import load_yaml, run_vic

IMU_HEADER = ("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
              "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]")
CORNERS_HEADER = "#timestamp [ns],point_id,u [px],v [px],x [m],y [m],z [m]"
TRUTH_KEYS = ("T_cam_imu", "timeshift_cam_imu", "line_delay", "S_g", "T_g", "S_a", "gyro_bias", "accel_bias",
              "gravity_target")


def read_rows(path):
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    return lines[0], [row for row in csv.reader(lines[1:]) if row]


def test_default_simulation_layout(tmp_path):
    out = tmp_path / "default"
    proc = run_vic("simulate", out, check_code=0)
    # Results on stdout (a short summary naming the folder), progress on stderr.
    assert str(out) in proc.stdout and "IMU samples" in proc.stdout
    assert len(proc.stdout.strip().splitlines()) == 1
    assert proc.stderr.strip() != ""

    for name in ("camchain.yaml", "imu.yaml", "target.yaml", "truth.yaml", "mav0/imu0/data.csv",
                 "mav0/cam0/corners.csv"):
        assert (out / name).is_file(), name

    # IMU: the EuRoC header, int64 ns stamps at the default 200 Hz over the default 20 s.
    header, rows = read_rows(out / "mav0/imu0/data.csv")
    assert header == IMU_HEADER
    stamps = np.array([int(row[0]) for row in rows], dtype=np.int64)
    assert all(len(row) == 7 for row in rows)
    assert np.all(np.diff(stamps) == 5_000_000)
    assert abs(len(stamps) - 4000) <= 1
    assert f"{len(stamps)} IMU samples" in proc.stdout

    # Corners: the header, frames at 20 Hz (camera clock), AprilGrid 6x6 ids, z = 0.
    header, rows = read_rows(out / "mav0/cam0/corners.csv")
    assert header == CORNERS_HEADER
    frame_stamps = np.unique(np.array([int(row[0]) for row in rows], dtype=np.int64))
    assert len(frame_stamps) > 100
    periods = np.diff(frame_stamps) / 50_000_000
    assert np.all(np.abs(periods - np.round(periods)) * 50_000_000 <= 1)
    ids = np.array([int(row[1]) for row in rows])
    assert ids.min() >= 0 and ids.max() < 144
    assert all(float(row[6]) == 0.0 for row in rows)

    camchain = load_yaml(out / "camchain.yaml")
    assert camchain["cam0"]["camera_model"] == "pinhole"
    assert camchain["cam0"]["distortion_model"] == "radtan"
    assert camchain["cam0"]["resolution"] == [752, 480]
    imu = load_yaml(out / "imu.yaml")
    for key in ("gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
                "accelerometer_random_walk", "update_rate"):
        assert key in imu
    assert imu["update_rate"] == 200.0
    target = load_yaml(out / "target.yaml")
    assert target["target_type"] == "aprilgrid" and target["tagRows"] == 6 and target["tagCols"] == 6

    truth = load_yaml(out / "truth.yaml")
    for key in TRUTH_KEYS:
        assert key in truth, key
    T = np.array(truth["T_cam_imu"], dtype=float).reshape(4, 4)
    assert np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    assert np.array_equal(T[3], [0, 0, 0, 1])
    for key in ("S_g", "T_g", "S_a"):
        assert np.array(truth[key], dtype=float).shape == (3, 3)
    assert abs(np.linalg.norm(truth["gravity_target"]) - 9.81) < 1e-9


def test_config_is_applied_and_deterministic(tmp_path):
    config = tmp_path / "config.yaml"
    config.write_text("seed: 5\nduration_s: 3\nimu_rate_hz: 400\ncamera_rate_hz: 10\n"
                      "timeshift_cam_imu: -0.004\nline_delay: 2.0e-5\n")
    a, b = tmp_path / "a", tmp_path / "b"
    run_vic("simulate", config, a, check_code=0)
    run_vic("simulate", config, b, check_code=0)
    _, rows = read_rows(a / "mav0/imu0/data.csv")
    stamps = np.array([int(row[0]) for row in rows], dtype=np.int64)
    assert np.all(np.diff(stamps) == 2_500_000) and abs(len(stamps) - 1200) <= 1
    truth = load_yaml(a / "truth.yaml")
    assert truth["timeshift_cam_imu"] == -0.004
    assert truth["line_delay"] == 2.0e-5
    # Same input, same output, bit for bit.
    for name in ("mav0/imu0/data.csv", "mav0/cam0/corners.csv", "camchain.yaml", "imu.yaml", "target.yaml",
                 "truth.yaml"):
        assert filecmp.cmp(a / name, b / name, shallow=False), name


def test_simulate_replaces_an_existing_dataset(tmp_path):
    config = tmp_path / "config.yaml"
    out = tmp_path / "out"
    config.write_text("seed: 5\nduration_s: 2\n")
    run_vic("simulate", config, out, check_code=0)
    config.write_text("seed: 6\nduration_s: 3\n")
    run_vic("simulate", config, out, check_code=0)
    _, rows = read_rows(out / "mav0/imu0/data.csv")
    assert abs(len(rows) - 600) <= 1
    assert not list(out.rglob("*.tmp*")), "a temporary file was left behind"


def numbers_that_yaml_1_1_misreads(strict, lenient, where=""):
    """Paths of the values a YAML 1.2 reader sees as numbers and a YAML 1.1 reader does not."""
    if isinstance(lenient, dict):
        return [p for k in lenient for p in numbers_that_yaml_1_1_misreads(strict[k], lenient[k], f"{where}.{k}")]
    if isinstance(lenient, list):
        return [p for i, (a, b) in enumerate(zip(strict, lenient))
                for p in numbers_that_yaml_1_1_misreads(a, b, f"{where}[{i}]")]
    if isinstance(lenient, float) and not isinstance(strict, float):
        return [f"{where} = {strict!r}"]
    return []


def test_yaml_numbers_read_as_numbers_by_kalibr(tmp_path):
    """Kalibr reads camchain.yaml, imu.yaml and target.yaml with PyYAML (YAML 1.1), where a float
    needs a '.': '3e-05' would reach it as a string. Every number vic writes must be a YAML 1.1 float."""
    config = tmp_path / "config.yaml"
    config.write_text("seed: 5\nduration_s: 2\nline_delay: 2.0e-5\ntimeshift_cam_imu: 1.0e-3\n"
                      "imu_noise:\n  gyroscope_random_walk: 1.0e-5\n  accelerometer_noise_density: 2.0e-3\n"
                      "T_g: [[1.0e-4, 0, 0], [0, 2.0e-4, 0], [0, 0, 3.0e-4]]\n")
    out = tmp_path / "out"
    run_vic("simulate", config, out, check_code=0)
    misread = []
    for name in ("camchain.yaml", "imu.yaml", "target.yaml", "truth.yaml"):
        strict = yaml.safe_load((out / name).read_text())
        misread += [name + path for path in numbers_that_yaml_1_1_misreads(strict, load_yaml(out / name))]
    assert not misread, "numbers a YAML 1.1 reader takes for strings: " + ", ".join(misread)
