"""The Python API of the conventions: load_dataset, simulate, calibrate, Result, Dataset from arrays,
vic.Error, the GIL released during long calls."""
import json
import pickle
import re
import threading
import time

import numpy as np
import pytest

import vic
from vic import _vic
from conftest import DIAGNOSE_CONFIG, REPO, SMALL_CONFIG, load_yaml, run_vic, without_runtime


def test_version_is_the_headers():
    text = (REPO / "include" / "vic" / "vic_version.h").read_text()
    parts = [re.search(rf"#define VIC_VERSION_{p} (\d+)", text).group(1) for p in ("MAJOR", "MINOR", "PATCH")]
    assert vic.__version__ == ".".join(parts)


def test_status_enum_matches_libvic():
    for status in vic.Status:
        assert _vic.status_string(int(status)) != "unknown status", status
    assert _vic.status_string(len(vic.Status)) == "unknown status"
    assert _vic.status_string(int(vic.Status.BAD_INPUT)) == "bad input"


def test_error_carries_status_and_message_and_pickles():
    error = vic.Error(vic.Status.NOT_OBSERVABLE, "timeshift: not observable")
    assert error.status is vic.Status.NOT_OBSERVABLE and error.message == "timeshift: not observable"
    assert str(error) == "timeshift: not observable"
    copy = pickle.loads(pickle.dumps(error))
    assert copy.status is vic.Status.NOT_OBSERVABLE and copy.message == error.message


def test_simulate_returns_the_truth_of_truth_yaml(small_dataset):
    folder, truth = small_dataset
    written = load_yaml(folder / "truth.yaml")
    for key in ("T_cam_imu", "S_g", "T_g", "S_a", "gyro_bias", "accel_bias", "gravity_target"):
        assert isinstance(truth[key], np.ndarray), key
        np.testing.assert_allclose(truth[key], np.asarray(written[key], dtype=float), rtol=1e-12, atol=1e-15,
                                   err_msg=key)
    assert truth["T_cam_imu"].shape == (4, 4)
    assert truth["timeshift_cam_imu"] == pytest.approx(SMALL_CONFIG["timeshift_cam_imu"])
    assert truth["timeshift_cam_imu"] == pytest.approx(written["timeshift_cam_imu"], abs=1e-15)


def test_load_dataset_gives_the_files_values(small_dataset):
    folder, _ = small_dataset
    dataset = vic.load_dataset(folder)
    table = np.loadtxt(folder / "mav0" / "imu0" / "data.csv", delimiter=",", comments="#", dtype=float)
    stamps = np.loadtxt(folder / "mav0" / "imu0" / "data.csv", delimiter=",", comments="#", dtype=np.int64,
                        usecols=0)
    t_ns, gyro, accel = dataset.imu()
    assert dataset.imu_count == len(table) and t_ns.dtype == np.int64
    np.testing.assert_array_equal(t_ns, stamps)
    np.testing.assert_array_equal(gyro, table[:, 1:4])
    np.testing.assert_array_equal(accel, table[:, 4:7])
    corners = np.loadtxt(folder / "mav0" / "cam0" / "corners.csv", delimiter=",", comments="#")
    assert dataset.corner_count(0) == len(corners)
    t0, ids, uv, p_target = dataset.frame(0, 0)
    first = corners[corners[:, 0] == corners[0, 0]]
    first_row = next(line for line in (folder / "mav0" / "cam0" / "corners.csv").read_text().splitlines()
                     if line and not line.startswith("#"))
    assert t0 == int(first_row.split(",")[0])
    np.testing.assert_array_equal(np.sort(ids), np.sort(first[:, 1].astype(np.int32)))
    assert uv.shape == (len(ids), 2) and p_target.shape == (len(ids), 3)
    camchain = load_yaml(folder / "camchain.yaml")["cam0"]
    camera = dataset.camera(0)
    assert camera["model"] == "pinhole-radtan" and [camera["width"], camera["height"]] == camchain["resolution"]
    np.testing.assert_array_equal(camera["params"], camchain["intrinsics"] + camchain["distortion_coeffs"])
    assert dataset.target["tagRows"] == load_yaml(folder / "target.yaml")["tagRows"]
    assert dataset.imu_noise["update_rate"] == load_yaml(folder / "imu.yaml")["update_rate"]


def copy_from_arrays(source):
    """A new Dataset filled through the array API with every value of source."""
    copy = vic.Dataset()
    for camera in range(source.camera_count):
        info = source.camera(camera)
        copy.set_camera(camera, info["model"], info["params"], info["width"], info["height"], name=info["name"])
        for t_ns, ids, uv, p_target in source.frames(camera):
            copy.add_frame(camera, t_ns, ids, uv, p_target)
    target = source.target
    copy.set_target_aprilgrid(target["tagRows"], target["tagCols"], target["tagSize"], target["tagSpacing"],
                              target["tagBorderBits"])
    copy.set_imu_noise(**source.imu_noise)
    t_ns, gyro, accel = source.imu()
    half = len(t_ns) // 2  # two calls: appending continues the series
    copy.add_imu(t_ns[:half], gyro[:half], accel[:half])
    copy.add_imu(t_ns[half:], gyro[half:].tolist(), accel[half:])  # lists are arrays too
    return copy


def test_dataset_built_from_arrays_calibrates_as_the_folder(small_dataset):
    folder, _ = small_dataset
    loaded = vic.load_dataset(folder)
    built = copy_from_arrays(loaded)
    assert built.imu_count == loaded.imu_count and built.corner_count(0) == loaded.corner_count(0)
    a = vic.calibrate(loaded).to_dict()
    b = vic.calibrate(built).to_dict()
    assert without_runtime(a) == without_runtime(b)


def test_calibration_finds_the_truth(small_dataset):
    folder, truth = small_dataset
    result = vic.calibrate(folder, imu_model="calibrated")
    assert isinstance(result, vic.Result) and result.converged and result.backend == "batch-ml"
    T = result.T_cam_imu()
    assert T.shape == (4, 4) and T.dtype == np.float64
    sigmas = result.sigmas()
    R_error = T[:3, :3] @ truth["T_cam_imu"][:3, :3].T
    angle = np.arccos(np.clip((np.trace(R_error) - 1) / 2, -1, 1))
    p = -T[:3, :3].T @ T[:3, 3]
    p_true = -truth["T_cam_imu"][:3, :3].T @ truth["T_cam_imu"][:3, 3]
    assert angle < 5 * np.linalg.norm(sigmas["sigma_rotation_rad"]) + 1e-4
    assert np.all(np.abs(p - p_true) < 5 * sigmas["sigma_translation_m"] + 1e-4)
    assert abs(result.timeshift_cam_imu() - truth["timeshift_cam_imu"]) < 5 * sigmas["sigma_timeshift_s"] + 1e-5
    assert result.extrinsic_covariance().shape == (6, 6)
    np.testing.assert_allclose(np.sqrt(np.diag(result.extrinsic_covariance())[3:]), sigmas["sigma_translation_m"],
                               rtol=1e-9)


def test_to_dict_equals_the_cli_json(small_dataset, tmp_path):
    folder, _ = small_dataset
    result = vic.calibrate(folder, imu_model="scale-misalignment")
    assert result.to_dict() == json.loads(result.to_json())
    proc = run_vic("calibrate", folder, "--imu-model", "scale-misalignment", "--json", check_code=0)
    cli = json.loads(proc.stdout)
    assert set(cli) == set(result.to_dict())
    assert without_runtime(cli) == without_runtime(result.to_dict())
    result.write_json(tmp_path / "r.json")
    assert without_runtime(json.loads((tmp_path / "r.json").read_text())) == without_runtime(cli)


def test_result_getters_match_to_dict(small_dataset):
    folder, _ = small_dataset
    result = vic.calibrate(folder, imu_model="scale-misalignment")
    d = result.to_dict()
    camera = d["cameras"][0]
    np.testing.assert_array_equal(result.T_cam_imu(0), np.array(camera["T_cam_imu"]))
    assert result.timeshift_cam_imu(0) == camera["timeshift_cam_imu"]
    assert result.line_delay(0) == camera["line_delay"]
    np.testing.assert_array_equal(result.gyro_scale_misalignment, np.array(d["imu"]["gyro_scale_misalignment"]))
    np.testing.assert_array_equal(result.accel_scale_misalignment, np.array(d["imu"]["accel_scale_misalignment"]))
    np.testing.assert_array_equal(result.gyro_bias, np.array(d["imu"]["gyro_bias"]))
    np.testing.assert_array_equal(result.gravity_target, np.array(d["gravity_target"]))
    assert result.reprojection_rms_px == d["residuals"]["reprojection_rms_px"]
    assert result.imu_model == d["imu_model"] == "scale-misalignment"


def test_bad_input_raises_vic_error_with_file_and_line(small_dataset, tmp_path):
    folder, _ = small_dataset
    broken = tmp_path / "broken"
    broken.mkdir()
    for name in ("camchain.yaml", "imu.yaml", "target.yaml"):
        (broken / name).write_text((folder / name).read_text())
    (broken / "mav0" / "imu0").mkdir(parents=True)
    (broken / "mav0" / "cam0").mkdir(parents=True)
    (broken / "mav0" / "cam0" / "corners.csv").write_text((folder / "mav0" / "cam0" / "corners.csv").read_text())
    lines = (folder / "mav0" / "imu0" / "data.csv").read_text().splitlines()
    lines[5] = "12,not-a-number,0,0,0,0,0"
    (broken / "mav0" / "imu0" / "data.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(vic.Error) as caught:
        vic.load_dataset(broken)
    assert caught.value.status is vic.Status.BAD_INPUT
    assert "data.csv:6" in caught.value.message
    with pytest.raises(vic.Error) as caught:
        vic.load_dataset(tmp_path / "missing")
    assert caught.value.status in (vic.Status.BAD_INPUT, vic.Status.IO)


def test_array_shapes_and_values_are_checked():
    dataset = vic.Dataset()
    t = np.array([1, 2, 3], dtype=np.int64)
    with pytest.raises(vic.Error) as caught:
        dataset.add_imu(t, np.zeros((3, 2)), np.zeros((3, 3)))
    assert caught.value.status is vic.Status.INVALID_ARGUMENT and "(3, 3)" in caught.value.message
    with pytest.raises(vic.Error) as caught:
        dataset.add_imu(t, np.zeros((2, 3)), np.zeros((3, 3)))
    assert caught.value.status is vic.Status.INVALID_ARGUMENT
    with pytest.raises(vic.Error) as caught:
        dataset.add_imu(np.array([3, 2, 1]), np.zeros((3, 3)), np.zeros((3, 3)))
    assert caught.value.status is vic.Status.BAD_INPUT
    assert dataset.imu_count == 0  # nothing appended by a failed call
    with pytest.raises(vic.Error) as caught:
        dataset.set_camera(0, "fisheye-magic", [1, 2, 3, 4], 640, 480)
    assert caught.value.status is vic.Status.INVALID_ARGUMENT and "pinhole-radtan" in caught.value.message
    assert "scaramuzza" in vic.camera_model_names()


def test_residual_details_match_the_json_figures(small_dataset):
    folder, _ = small_dataset
    dataset = vic.load_dataset(folder)
    result = vic.calibrate(dataset, keep_residual_details=True)
    d = result.to_dict()["residuals"]
    corners, frames = result.corner_residuals(), result.frame_states()
    n = len(corners["point_id"])
    assert corners["uv"].shape == corners["residual"].shape == (n, 2)
    assert corners["stamp_ns"].dtype == np.int64 and corners["point_id"].dtype == np.int32
    # One state per frame in the solve, stamped as the dataset's frames; the corners are those
    # frames' points less the outliers, each stamped as its frame.
    assert len(frames["stamp_ns"]) == d["frames_used"] and frames["R_W_B"].shape == (d["frames_used"], 3, 3)
    points_of = {frame[0]: len(frame[1]) for frame in dataset.frames(0)}
    assert all(int(t) in points_of for t in frames["stamp_ns"])
    assert n == sum(points_of[int(t)] for t in frames["stamp_ns"]) - d["outliers_removed"]
    np.testing.assert_array_equal(corners["stamp_ns"], frames["stamp_ns"][corners["frame_index"]])
    # The per-axis RMS times the pixel sigma is the reprojection RMS (to the converged estimator's
    # last sub-sigma step, which vic.h says the RMS does not re-evaluate); the mean bias over the
    # frames is the result's.
    rms_px = np.sqrt(np.mean(corners["residual"] ** 2)) * d["pixel_sigma_px"]
    assert abs(rms_px - d["reprojection_rms_px"]) <= 1e-5 * d["reprojection_rms_px"]
    np.testing.assert_allclose(frames["gyro_bias"].mean(axis=0), result.gyro_bias, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(frames["R_W_T"] @ frames["R_W_T"].T, np.eye(3), atol=1e-12)
    without = vic.calibrate(dataset)
    with pytest.raises(vic.Error) as caught:
        without.corner_residuals()
    assert caught.value.status is vic.Status.INVALID_ARGUMENT
    assert "VIC_OPT_KEEP_RESIDUAL_DETAILS" in caught.value.message


def test_calibrate_rejects_unknown_names_and_options(small_dataset):
    folder, _ = small_dataset
    dataset = vic.load_dataset(folder)
    for kwargs in ({"backend": "magic"}, {"imu_model": "perfect"}, {"max_iterations": 0}, {"colour": "red"}):
        with pytest.raises(vic.Error) as caught:
            vic.calibrate(dataset, **kwargs)
        assert caught.value.status is vic.Status.INVALID_ARGUMENT, kwargs


def test_diagnose_names_an_unmodelled_time_shift(diagnose_dataset):
    folder, _ = diagnose_dataset  # simulated with a 4 ms shift; the default base model has none
    diagnosis = vic.diagnose(folder)
    assert diagnosis["base_model"] == "calibrated-no-timeshift"
    assert diagnosis["consistent"] is False and diagnosis["cause"] == "timeshift"
    effect = {e["name"]: e for e in diagnosis["effects"]}["timeshift"]
    assert effect["estimate"] == pytest.approx(DIAGNOSE_CONFIG["timeshift_cam_imu"], abs=5e-4)
    with pytest.raises(vic.Error) as caught:
        vic.diagnose(folder, base_model="perfect")
    assert caught.value.status is vic.Status.INVALID_ARGUMENT


def test_simulate_dataset_in_memory_equals_the_folder(small_dataset):
    folder, truth = small_dataset
    dataset, truth_in_memory = vic.simulate_dataset(SMALL_CONFIG)
    np.testing.assert_array_equal(dataset.imu()[1], vic.load_dataset(folder).imu()[1])
    np.testing.assert_array_equal(truth_in_memory["T_cam_imu"], truth["T_cam_imu"])


def test_the_gil_is_released_during_calibrate(tmp_path):
    # A long recording (30 s, 400 Hz IMU: a calibration of ~0.1-0.3 s), so that the call lasts far
    # longer than the thread's start-up on any machine.
    folder = tmp_path / "long"
    vic.simulate(folder, {"seed": 13, "duration_s": 30, "imu_rate_hz": 400})
    dataset = vic.load_dataset(folder)
    done = threading.Event()
    spans = []

    def work():
        start = time.perf_counter()
        vic.calibrate(dataset)
        spans.append(time.perf_counter() - start)
        done.set()

    thread = threading.Thread(target=work)
    ticks = 0
    thread.start()
    while not done.is_set():
        ticks += 1  # runs only while the calibrating thread does not hold the GIL
    thread.join()
    # With the GIL held for the call, this loop would get no time slices during it (a handful of
    # iterations at most); released, it spins all along the call's length.
    assert spans[0] > 0.02 and ticks > 100_000 * spans[0], (ticks, spans)


def test_console_entry_runs_the_cli_and_the_python_commands():
    proc = run_vic("--version", check_code=0)
    assert vic.__version__ in proc.stdout
    proc = run_vic("--help", check_code=0)
    assert "calibrate" in proc.stdout and "report" in proc.stdout and "import-bag" in proc.stdout
    proc = run_vic("calibrate", "/nonexistent/dataset", check_code=2)
    assert proc.stderr.strip().splitlines()[-1].startswith("vic: ")
    proc = run_vic("report", check_code=2)
    assert proc.stderr.strip().startswith("vic: ")
