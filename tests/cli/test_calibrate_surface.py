"""`vic calibrate`'s surface for scripts: --fix, --pixel-sigma, --verbose, --gate (exit 3), --kalibr-out
(Kalibr's files, read back here with PyYAML as Kalibr reads them), and the JSON keys added to the
conventions' result object (residual statistics, observability, gates)."""
import json
import re

import numpy as np
import pytest
import yaml

from conftest import assert_one_error_line, load_yaml, run_vic

CONVENTION_KEYS = {"vic_version", "backend", "imu_model", "converged", "iterations", "runtime_s", "cameras",
                   "imu", "gravity_target", "residuals"}
CAMERA_KEYS = {"name", "T_cam_imu", "timeshift_cam_imu", "line_delay", "sigma_rotation_rad",
               "sigma_translation_m", "sigma_timeshift_s"}
RESIDUAL_KEYS = {"reprojection_rms_px", "normalized_cost", "visual_normalized_cost", "gyro_rms_rad_s",
                 "accel_rms_m_s2", "imu_normalized_cost", "pixel_sigma_px", "outliers_removed", "frames_used",
                 "frames_dropped"}
# The groups every version has, first in the report; the IMU intrinsics' groups follow (their names
# come from the library: vic_parameter_group_name).
CORE_GROUPS = ["extrinsic_rotation", "extrinsic_translation", "gravity_direction", "timeshift"]


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("surface")
    config = root / "sim.yaml"
    config.write_text("seed: 21\nduration_s: 10\ntimeshift_cam_imu: 0.004\n")
    run_vic("simulate", config, root / "data", check_code=0)
    return root / "data"


@pytest.fixture(scope="module")
def still_dataset(tmp_path_factory):
    """A camera that only translates: neither the time shift nor the rotation can be determined."""
    root = tmp_path_factory.mktemp("still")
    config = root / "sim.yaml"
    config.write_text("seed: 3\nduration_s: 8\ntrajectory:\n  rotation_amplitude_rad: [0.0, 0.0, 0.0]\n")
    run_vic("simulate", config, root / "data", check_code=0)
    return root / "data"


@pytest.fixture(scope="module")
def calibrated(dataset, tmp_path_factory):
    """One run with --json, --out and --kalibr-out, shared by the tests that read its outputs."""
    out = tmp_path_factory.mktemp("calibrated")
    proc = run_vic("calibrate", dataset, "--json", "--out", out / "result.json", "--kalibr-out", out / "kalibr",
                   check_code=0)
    return json.loads(proc.stdout), out


def test_help_lists_the_flags():
    text = run_vic("calibrate", "--help", check_code=0).stdout
    for flag in ("--fix", "--pixel-sigma", "--gate", "--kalibr-out", "--verbose"):
        assert flag in text
    for name in CORE_GROUPS + ["max_sigma_translation_m", "require_converged"]:
        assert name in text


def test_json_keeps_the_conventions_keys_and_adds_diagnostics(calibrated, dataset):
    result, out = calibrated
    assert CONVENTION_KEYS <= set(result)
    assert set(result) - CONVENTION_KEYS == {"observability"}  # no "gates" without --gate
    for camera in result["cameras"]:
        assert set(camera) == CAMERA_KEYS
    assert set(result["residuals"]) == RESIDUAL_KEYS
    r = result["residuals"]
    frames = {line.split(",")[0] for line in (dataset / "mav0" / "cam0" / "corners.csv").read_text().splitlines()
              if line and not line.startswith("#")}
    assert r["frames_used"] > 0 and r["frames_used"] + r["frames_dropped"] == len(frames)
    assert r["pixel_sigma_px"] > 0 and r["gyro_rms_rad_s"] > 0 and r["accel_rms_m_s2"] > 0
    assert isinstance(r["outliers_removed"], int)
    names = [g["name"] for g in result["observability"]]
    assert names[:4] == CORE_GROUPS and len(set(names)) == len(names) and len(names) >= 7
    for g in result["observability"]:
        assert set(g) == {"name", "dimension", "estimated", "observable", "sigma", "worst_sigma", "threshold",
                          "missing_motion"}
        assert len(g["sigma"]) == g["dimension"]
        if g["estimated"]:
            assert g["observable"] and g["missing_motion"] is None and g["worst_sigma"] <= g["threshold"]
    estimated = {g["name"] for g in result["observability"] if g["estimated"]}
    assert estimated == {"extrinsic_rotation", "extrinsic_translation", "gravity_direction", "timeshift"}
    # The time-shift group's sigma is the camera's.
    shift = next(g for g in result["observability"] if g["name"] == "timeshift")
    assert shift["sigma"][0] == pytest.approx(result["cameras"][0]["sigma_timeshift_s"], rel=1e-9)
    assert json.loads((out / "result.json").read_text()) == result


def kalibr_load(path):
    """PyYAML's default safe loader, as Kalibr reads its files (YAML 1.1 floats need a '.')."""
    with open(path) as f:
        return yaml.safe_load(f)


def test_kalibr_out_files_hold_the_result_and_the_given_intrinsics(calibrated, dataset):
    result, out = calibrated
    kalibr = out / "kalibr"
    assert sorted(p.name for p in kalibr.iterdir()) == ["camchain-imucam.yaml", "imu.yaml", "results-imucam.txt"]
    chain = kalibr_load(kalibr / "camchain-imucam.yaml")
    given = load_yaml(dataset / "camchain.yaml")
    cam0 = chain["cam0"]
    # The calibrated IMU model: Kalibr's IMU frame is vic's, the numbers are the JSON's exactly.
    assert cam0["T_cam_imu"] == result["cameras"][0]["T_cam_imu"]
    assert cam0["timeshift_cam_imu"] == result["cameras"][0]["timeshift_cam_imu"]
    for key in ("camera_model", "distortion_model", "intrinsics", "distortion_coeffs", "resolution"):
        assert cam0[key] == given["cam0"][key], key
    assert all(isinstance(x, float) for row in cam0["T_cam_imu"] for x in row)
    assert cam0["rostopic"] == "/cam0/image_raw"

    imu = kalibr_load(kalibr / "imu.yaml")["imu0"]
    noise = load_yaml(dataset / "imu.yaml")
    for key in ("gyroscope_noise_density", "gyroscope_random_walk", "accelerometer_noise_density",
                "accelerometer_random_walk", "update_rate"):
        assert imu[key] == noise[key], key
    assert imu["model"] == "calibrated" and "gyroscopes" not in imu

    text = (kalibr / "results-imucam.txt").read_text()
    assert "timeshift cam0 to imu0: [s] (t_imu = t_cam + shift)\n" in text
    assert repr(result["cameras"][0]["timeshift_cam_imu"]) in text
    assert "Gravity vector in target coords: [m/s^2]" in text
    assert "Reprojection error (cam0) [px]:" in text


def test_kalibr_out_scale_misalignment_maps_back_to_the_json(dataset, tmp_path):
    proc = run_vic("calibrate", dataset, "--imu-model", "scale-misalignment", "--json", "--kalibr-out",
                   tmp_path / "k", check_code=0)
    result = json.loads(proc.stdout)
    # results-imucam.txt: Kalibr's mean, median and std of the corners' error norms (px and
    # normalised); the mean norm is at most sqrt(2) x the per-axis RMS (Jensen), and the normalised
    # mean is the px mean over the pixel sigma.
    text = (tmp_path / "k" / "results-imucam.txt").read_text()
    stats = [tuple(map(float, m)) for m in
             re.findall(r"Reprojection error \(cam0\)(?: \[px\])?:     mean (\S+), median (\S+), std: (\S+)\n", text)]
    assert len(stats) == 2, text
    (normalized_mean, _, _), (px_mean, px_median, px_std) = stats
    r = result["residuals"]
    assert 0 < px_mean <= np.sqrt(2) * r["reprojection_rms_px"] and px_median > 0 and px_std > 0
    assert abs(normalized_mean * r["pixel_sigma_px"] - px_mean) <= 1e-6 * px_mean
    # The IMU samples' lines (per sample, README "What the IMU error lines mean"): the normalised
    # figures are the rad/s and m/s^2 ones over Kalibr's sigma_d = density x sqrt(update_rate).
    noise = load_yaml(dataset / "imu.yaml")
    for sensor, key in (("Gyroscope", "gyroscope_noise_density"), ("Accelerometer", "accelerometer_noise_density")):
        found = re.findall(sensor + r" error \(imu0\)(?: \[\S+\])?: +mean (\S+), median (\S+), std: (\S+)\n", text)
        assert len(found) == 2, text
        normalized, absolute = (tuple(map(float, m)) for m in found)
        sigma_d = noise[key] * np.sqrt(noise["update_rate"])
        assert all(abs(n * sigma_d - a) <= 1e-9 * a for n, a in zip(normalized, absolute)), (sensor, found)
        assert absolute[0] > 0 and absolute[2] > 0
    imu = kalibr_load(tmp_path / "k" / "imu.yaml")["imu0"]
    assert imu["model"] == "scale-misalignment"
    M_accel = np.array(imu["accelerometers"]["M"])
    M_gyro = np.array(imu["gyroscopes"]["M"])
    A = np.array(imu["gyroscopes"]["A"])
    C_gyro_i = np.array(imu["gyroscopes"]["C_gyro_i"])
    assert np.allclose(np.triu(M_accel, 1), 0.0, atol=0.0) and np.allclose(np.triu(M_gyro, 1), 0.0, atol=0.0)
    assert np.allclose(C_gyro_i.T @ C_gyro_i, np.eye(3), atol=1e-12) and np.linalg.det(C_gyro_i) > 0
    # Back to vic's terms (README "Kalibr outputs"): S_g = M_gyro, T_g = A, S_a = M_accel C_gyro_i^T,
    # R_cam_B = R_cam_i C_gyro_i^T.
    vic_imu = result["imu"]
    assert np.array_equal(M_gyro, np.array(vic_imu["gyro_scale_misalignment"]))
    assert np.array_equal(A, np.array(vic_imu["gyro_g_sensitivity"]))
    assert np.allclose(M_accel @ C_gyro_i.T, np.array(vic_imu["accel_scale_misalignment"]), atol=1e-14, rtol=0)
    T_cam_i = np.array(kalibr_load(tmp_path / "k" / "camchain-imucam.yaml")["cam0"]["T_cam_imu"])
    T_cam_B = np.array(result["cameras"][0]["T_cam_imu"])
    assert np.allclose(T_cam_i[:3, :3] @ C_gyro_i.T, T_cam_B[:3, :3], atol=1e-14, rtol=0)
    assert np.array_equal(T_cam_i[:3, 3], T_cam_B[:3, 3])


def test_passing_gates_exit_0_and_are_in_the_json(dataset, tmp_path):
    proc = run_vic("calibrate", dataset, "--json", "--gate", "max_sigma_translation_m=0.5",
                   "--gate", "require_converged=1", "--gate", "min_timeshift_s=-0.1", check_code=0)
    gates = json.loads(proc.stdout)["gates"]
    assert [g["name"] for g in gates] == ["max_sigma_translation_m", "require_converged", "min_timeshift_s"]
    assert all(g["passed"] for g in gates)
    assert set(gates[0]) == {"name", "limit", "actual", "passed"}
    assert gates[0]["limit"] == 0.5
    result = json.loads(proc.stdout)
    assert gates[0]["actual"] == max(result["cameras"][0]["sigma_translation_m"])
    assert gates[2]["actual"] == result["cameras"][0]["timeshift_cam_imu"]


def test_failing_gates_exit_3_after_writing_the_result(dataset, tmp_path):
    out = tmp_path / "gated.json"
    proc = run_vic("calibrate", dataset, "--json", "--out", out, "--kalibr-out", tmp_path / "k",
                   "--gate", "max_reprojection_rms_px=1e-9", "--gate", "max_sigma_rotation_rad=1",
                   "--gate", "max_timeshift_s=-1", check_code=3)
    result = json.loads(proc.stdout)
    assert json.loads(out.read_text()) == result
    assert (tmp_path / "k" / "imu.yaml").exists()
    assert [g["passed"] for g in result["gates"]] == [False, True, False]
    lines = [line for line in proc.stderr.splitlines() if line.startswith("vic: ")]
    assert len(lines) == 2, proc.stderr
    assert "max_reprojection_rms_px" in lines[0] and "failed" in lines[0]
    assert "max_timeshift_s" in lines[1]
    # The YAML output carries the gates too.
    yaml_out = tmp_path / "gated.yaml"
    run_vic("calibrate", dataset, "--out", yaml_out, "--gate", "max_normalized_cost=0", check_code=3)
    assert load_yaml(yaml_out)["gates"][0]["name"] == "max_normalized_cost"


@pytest.mark.parametrize("gate, phrase", [
    ("max_sigma_transl=0.1", "unknown gate"),
    ("max_sigma_translation_m", "NAME=VALUE"),
    ("max_sigma_translation_m=", "NAME=VALUE"),
    ("max_sigma_translation_m=abc", "not a number"),
    ("max_sigma_translation_m=-0.1", ">= 0"),
    ("require_converged=2", "0 or 1"),
    ("max_timeshift_s=nan", "not finite"),
])
def test_bad_gates_exit_2_before_calibrating(dataset, gate, phrase):
    proc = run_vic("calibrate", dataset, "--json", "--gate", gate, check_code=2)
    message = assert_one_error_line(proc)
    assert phrase in message and "--gate" in message, message
    assert proc.stdout == ""
    assert "calibrating" not in proc.stderr


def test_fix_holds_a_group_and_the_report_says_so(dataset):
    result = json.loads(run_vic("calibrate", dataset, "--json", "--fix", "timeshift", check_code=0).stdout)
    camera = result["cameras"][0]
    assert camera["timeshift_cam_imu"] == 0.0 and camera["sigma_timeshift_s"] == 0.0
    shift = next(g for g in result["observability"] if g["name"] == "timeshift")
    assert shift["estimated"] is False
    # Two groups at once; the fixed gravity direction is reported fixed too.
    result = json.loads(run_vic("calibrate", dataset, "--json", "--fix", "timeshift", "--fix", "gravity_direction",
                                check_code=0).stdout)
    fixed = {g["name"] for g in result["observability"] if not g["estimated"]}
    assert {"timeshift", "gravity_direction"} <= fixed


def test_fix_unknown_group_exits_2_naming_the_groups(dataset):
    message = assert_one_error_line(run_vic("calibrate", dataset, "--fix", "time_shift", check_code=2))
    assert "time_shift" in message and "extrinsic_rotation" in message


def test_pixel_sigma_is_the_one_used(dataset):
    result = json.loads(run_vic("calibrate", dataset, "--json", "--pixel-sigma", "0.8", check_code=0).stdout)
    assert result["residuals"]["pixel_sigma_px"] == 0.8
    assert "PIXEL_SIGMA" in assert_one_error_line(run_vic("calibrate", dataset, "--pixel-sigma", "-1",
                                                          check_code=2))
    assert_one_error_line(run_vic("calibrate", dataset, "--pixel-sigma", "wide", check_code=2))


def test_verbose_prints_the_observability_report(dataset):
    proc = run_vic("calibrate", dataset, "--verbose", check_code=0)
    for name in CORE_GROUPS + ["gyro_g_sensitivity"]:
        assert name in proc.stderr
    assert "observable" in proc.stderr
    assert "frames used" in proc.stdout


def test_unobservable_group_exits_1_naming_group_and_motion(still_dataset):
    # Gates given do not turn a failed estimate into a gate failure.
    proc = run_vic("calibrate", still_dataset, "--json", "--gate", "require_converged=1", check_code=1)
    message = assert_one_error_line(proc)
    assert message.startswith("timeshift"), message
    assert "rotate" in message, message
    assert proc.stdout == ""
    # With the time shift held, the next group the motion cannot give is named.
    message = assert_one_error_line(run_vic("calibrate", still_dataset, "--fix", "timeshift", check_code=1))
    assert message.startswith("extrinsic_rotation") and "rotate" in message, message


# Model extensions (--estimate, --robust-loss): truth is the simulator's truth.yaml.
def simulate(root, text):
    (root / "sim.yaml").write_text(text)
    run_vic("simulate", root / "sim.yaml", root / "data", check_code=0)
    return root / "data", load_yaml(root / "data" / "truth.yaml")


def test_estimate_line_delay_recovers_it_within_3_sigma(tmp_path):
    data, truth = simulate(tmp_path, "seed: 21\nduration_s: 10\nline_delay: 3.0e-5\n")
    assert truth["line_delay"] == 3.0e-5
    camera = json.loads(run_vic("calibrate", data, "--json", "--estimate", "line_delay", check_code=0).stdout)
    camera = camera["cameras"][0]
    assert set(camera) == CAMERA_KEYS | {"sigma_line_delay"}
    assert 0.0 < camera["sigma_line_delay"] < 3.0e-6
    assert abs(camera["line_delay"] - truth["line_delay"]) < 3.0 * camera["sigma_line_delay"]


def test_estimate_unknown_group_exits_2_naming_the_groups(dataset):
    message = assert_one_error_line(run_vic("calibrate", dataset, "--estimate", "linedelay", check_code=2))
    assert "linedelay" in message and "line_delay" in message and "camera_intrinsics" in message


@pytest.mark.parametrize("args", [("--robust-loss", "tukey"), ("--robust-threshold", "0"),
                                  ("--imu-noise-scale", "-1"), ("--bias-walk-scale", "wide")])
def test_bad_extension_values_exit_2(dataset, args):
    proc = run_vic("calibrate", dataset, *args, check_code=2)
    assert_one_error_line(proc)
    assert "calibrating" not in proc.stderr


def test_huber_loss_on_outliers_gives_the_extrinsics_within_3_sigma(tmp_path):
    data, truth = simulate(tmp_path, "seed: 21\nduration_s: 10\noutlier_fraction: 0.03\n")
    result = json.loads(run_vic("calibrate", data, "--json", "--robust-loss", "huber", "--robust-threshold", "3",
                                check_code=0).stdout)
    camera = result["cameras"][0]
    T_true = np.array(truth["T_cam_imu"])
    T = np.array(camera["T_cam_imu"])
    # p_imu_cam = -R^T t; d in R = R^ Exp(d): d = Log(R^T R_true) (small: the vee of its skew part).
    p_true = -T_true[:3, :3].T @ T_true[:3, 3]
    p = -T[:3, :3].T @ T[:3, 3]
    assert np.all(np.abs(p - p_true) < 3.0 * np.array(camera["sigma_translation_m"]))
    E = T[:3, :3].T @ T_true[:3, :3]
    d = 0.5 * np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
    assert np.all(np.abs(d) < 3.0 * np.array(camera["sigma_rotation_rad"]))


def test_estimate_camera_intrinsics_writes_them_with_sigmas(tmp_path):
    data, truth = simulate(tmp_path, "seed: 21\nduration_s: 10\n")
    camera = json.loads(run_vic("calibrate", data, "--json", "--estimate", "camera_intrinsics",
                                check_code=0).stdout)["cameras"][0]
    added = {"camera_model", "distortion_model", "intrinsics", "distortion_coeffs", "sigma_intrinsics",
             "sigma_distortion_coeffs"}
    assert set(camera) == CAMERA_KEYS | added
    assert camera["line_delay"] is None
    for key in ("camera_model", "distortion_model"):
        assert camera[key] == truth["camera"][key]
    for key in ("intrinsics", "distortion_coeffs"):
        value, sigma = np.array(camera[key]), np.array(camera["sigma_" + key])
        assert value.shape == sigma.shape == (len(truth["camera"][key]),) and np.all(sigma > 0)
        assert np.all(np.abs(value - np.array(truth["camera"][key])) < 4.0 * sigma), key
