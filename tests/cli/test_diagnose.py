"""`vic diagnose DATASET [--base-model NAME] [--json]` end to end: simulated datasets hiding a known
effect (the truth is the simulator's configuration), the JSON object of conventions.md "Diagnosis",
the summary, and the exit codes of bad input."""
import json

import pytest

from conftest import assert_one_error_line, run_vic

CONVENTION_KEYS = ("base_model", "consistent", "effects", "cause", "causes", "extended_model", "gain")
VOCABULARY = {"timeshift", "gyro_scale", "gyro_misalignment", "gyro_g_sensitivity", "accel_scale",
              "accel_misalignment", "rolling_shutter", "camera_intrinsics", "imu_noise_scale",
              "bias_instability", "outliers"}


def simulate(tmp_path, name, config):
    cfg = tmp_path / f"{name}.yaml"
    cfg.write_text(config)
    out = tmp_path / name
    run_vic("simulate", cfg, out, check_code=0)
    return out


@pytest.fixture(scope="module")
def shifted(tmp_path_factory):
    return simulate(tmp_path_factory.mktemp("diagnose"), "shifted", "seed: 3\ntimeshift_cam_imu: 0.003\n")


def test_names_a_hidden_timeshift(shifted):
    proc = run_vic("diagnose", shifted, "--json", check_code=0)
    d = json.loads(proc.stdout)
    for key in CONVENTION_KEYS:
        assert key in d, key
    assert d["base_model"] == "calibrated-no-timeshift"
    assert d["consistent"] is False
    assert d["cause"] == "timeshift"
    assert d["causes"] == ["timeshift"]
    assert d["extended_model"] == "calibrated+timeshift"
    top = d["effects"][0]
    assert top["name"] == "timeshift" and top["dof"] == 1 and top["significant"] is True
    assert abs(top["estimate"] - 0.003) < 3e-4
    assert {e["name"] for e in d["effects"]} <= VOCABULARY
    # Ranked by evidence: ln p does not decrease down the list.
    logs = [e["log_p_value"] for e in d["effects"]]
    assert logs == sorted(logs)
    gain = d["gain"]
    assert gain["validation_cost_extended"] < gain["validation_cost_base"]
    ts = d["extended_fit"]["cameras"][0]
    assert abs(ts["timeshift_cam_imu"] - 0.003) <= 3 * ts["sigma_timeshift_s"]


def test_summary_and_base_model(shifted):
    proc = run_vic("diagnose", shifted, "--base-model", "calibrated", check_code=0)
    # With the time shift in the base model, nothing of the vocabulary is left to find.
    assert "base model: calibrated (explains the data)" in proc.stdout
    assert "cause: none" in proc.stdout


def test_summary_shows_where_the_simulation_differs(shifted):
    # Step 2 in the text output: the base model (no time shift) against replicas simulated from it.
    out = run_vic("diagnose", shifted, check_code=0).stdout
    assert "simulated from the base fit (8 replicas): measured data differ in " in out
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("simulated from the base fit"))
    header = lines[start + 1].split()
    assert header[:3] == ["statistic", "measured", "simulated"]
    rows = [line.split() for line in lines[start + 2:]]
    assert rows, out
    names = {r[0] for r in rows}
    # The hidden 3 ms shift leaves the gyro intervals' residuals far above the replicas'.
    assert "imu_gyro_chi2" in names, out
    gyro = next(r for r in rows if r[0] == "imu_gyro_chi2")
    assert float(gyro[1]) > float(gyro[2])


def test_clean_data_names_nothing(tmp_path):
    clean = simulate(tmp_path, "clean", "seed: 4\n")
    d = json.loads(run_vic("diagnose", clean, "--json", check_code=0).stdout)
    assert d["consistent"] is True
    assert d["cause"] is None and d["causes"] == []
    assert d["extended_model"] == "calibrated-no-timeshift"


def test_bad_input_exit_codes(tmp_path, shifted):
    proc = run_vic("diagnose", tmp_path / "missing", check_code=2)
    assert_one_error_line(proc)
    proc = run_vic("diagnose", shifted, "--base-model", "no-such-model", check_code=2)
    assert "no-such-model" in assert_one_error_line(proc)
    proc = run_vic("diagnose", shifted, "--alpha", "2", check_code=2)
    assert_one_error_line(proc)
