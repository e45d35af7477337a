"""Exit codes and error messages of the `vic` command line (conventions "Command line"):
0 ok; 1 the estimate failed / not available; 2 bad input or usage, with one line 'vic: <reason>'."""
import json
import re

from conftest import assert_one_error_line, run_vic


# --- help, version, usage ---------------------------------------------------------------------

def test_help_exits_0_and_lists_commands_sorted():
    proc = run_vic("--help", check_code=0)
    assert "simulate" in proc.stdout and "calibrate" in proc.stdout
    commands = re.findall(r"^\s{2}([a-z][a-z-]+)\s{2,}", proc.stdout.split("SUBCOMMANDS:")[-1], re.M)
    assert commands == sorted(commands) and len(commands) >= 2, proc.stdout


def test_subcommand_help_exits_0():
    for command in ("simulate", "calibrate"):
        proc = run_vic(command, "--help", check_code=0)
        assert command in proc.stdout
    assert "OUT_DIR" in run_vic("simulate", "--help").stdout
    calibrate_help = run_vic("calibrate", "--help").stdout
    for flag in ("--backend", "--imu-model", "--no-timeshift", "--json", "--out", "--camchain", "--imu",
                 "--target"):
        assert flag in calibrate_help


def test_version():
    proc = run_vic("--version", check_code=0)
    assert re.fullmatch(r"vic \d+\.\d+\.\d+\s*", proc.stdout), proc.stdout


def test_no_subcommand_is_usage_error():
    assert_one_error_line(run_vic(check_code=2))


def test_unknown_subcommand_is_usage_error():
    message = assert_one_error_line(run_vic("frobnicate", check_code=2))
    assert "frobnicate" in message


def test_unknown_flag_is_usage_error(tmp_path):
    message = assert_one_error_line(run_vic("simulate", "--no-such-flag", tmp_path / "out", check_code=2))
    assert "--no-such-flag" in message


def test_missing_positional_is_usage_error():
    assert_one_error_line(run_vic("simulate", check_code=2))
    assert_one_error_line(run_vic("calibrate", check_code=2))


def test_too_many_positionals_is_usage_error(tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("seed: 1\n")
    assert_one_error_line(run_vic("simulate", config, tmp_path / "a", tmp_path / "b", check_code=2))


# --- bad input ----------------------------------------------------------------------------------

def test_bad_config_value_names_file_and_line(tmp_path):
    config = tmp_path / "bad.yaml"
    config.write_text("seed: 1\nduration_s: -3\n")
    out = tmp_path / "out"
    message = assert_one_error_line(run_vic("simulate", config, out, check_code=2))
    assert message.startswith(f"{config}:2:"), message
    assert "duration_s" in message
    assert not out.exists(), "a failed simulation must not leave an output folder"


def test_unknown_config_key_names_file_and_line(tmp_path):
    config = tmp_path / "unknown.yaml"
    config.write_text("seed: 1\nimu_rate_hz: 200\nno_such_key: 3\n")
    message = assert_one_error_line(run_vic("simulate", config, tmp_path / "out", check_code=2))
    assert message.startswith(f"{config}:3:"), message
    assert "no_such_key" in message


def test_malformed_yaml_names_file_and_line(tmp_path):
    config = tmp_path / "broken.yaml"
    config.write_text("seed: 1\nduration_s: [1, 2\n")
    message = assert_one_error_line(run_vic("simulate", config, tmp_path / "out", check_code=2))
    assert re.match(re.escape(str(config)) + r":\d+:", message), message


def test_missing_config_file_is_bad_input(tmp_path):
    missing = tmp_path / "missing.yaml"
    message = assert_one_error_line(run_vic("simulate", missing, tmp_path / "out", check_code=2))
    assert "missing.yaml" in message


def test_missing_dataset_is_bad_input(tmp_path):
    missing = tmp_path / "no_such_dataset"
    message = assert_one_error_line(run_vic("calibrate", missing, check_code=2))
    assert str(missing) in message


def test_dataset_without_imu_names_the_file(small_dataset, tmp_path):
    broken = tmp_path / "broken"
    (broken / "mav0" / "imu0").mkdir(parents=True)
    (broken / "mav0" / "imu0" / "data.csv").write_text("#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n1,2,3\n")
    (broken / "camchain.yaml").write_text((small_dataset / "camchain.yaml").read_text())
    message = assert_one_error_line(run_vic("calibrate", broken, check_code=2))
    assert "data.csv:2:" in message, message


def test_missing_override_file_is_bad_input(small_dataset, tmp_path):
    for flag in ("--camchain", "--imu", "--target"):
        missing = tmp_path / f"missing{flag}.yaml"
        message = assert_one_error_line(run_vic("calibrate", small_dataset, flag, missing, check_code=2))
        assert str(missing) in message, message


def test_unknown_backend_and_imu_model_are_usage_errors(small_dataset):
    assert "--backend" in assert_one_error_line(
        run_vic("calibrate", small_dataset, "--backend", "kalibr", check_code=2))
    assert "--imu-model" in assert_one_error_line(
        run_vic("calibrate", small_dataset, "--imu-model", "perfect", check_code=2))


# --- calibrate ----------------------------------------------------------------------------------

def test_calibrate_succeeds_or_reports_not_implemented(small_dataset, tmp_path):
    """Until an estimator lands, calibrate exits 1 with the library's not-implemented message;
    afterwards it exits 0 and --json / --out give the conventions' result object."""
    out = tmp_path / "result.json"
    for backend in ("batch-ml", "ekf-pem"):
        proc = run_vic("calibrate", small_dataset, "--backend", backend, "--json", "--out", out)
        if proc.returncode == 1:
            message = assert_one_error_line(proc)
            assert "not implemented" in message and backend in message, message
            assert proc.stdout == ""
            continue
        assert proc.returncode == 0, proc.stderr
        result = json.loads(proc.stdout)
        for key in ("vic_version", "backend", "imu_model", "converged", "iterations", "runtime_s", "cameras",
                    "imu", "gravity_target", "residuals"):
            assert key in result
        assert result["backend"] == backend
        assert json.loads(out.read_text()) == result
