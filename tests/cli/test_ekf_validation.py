"""`vic calibrate --backend ekf-pem`: the validation part's normalised innovations (Hol 2010 Sec. 5)
in the text summary (one line) and in the --json object ("validation"); batch-ml has neither."""
import json

from conftest import run_vic


def test_ekf_pem_reports_validation(small_dataset):
    proc = run_vic("calibrate", small_dataset, "--backend", "ekf-pem", check_code=0)
    lines = [line for line in proc.stdout.splitlines() if line.startswith("validation (")]
    assert len(lines) == 1, proc.stdout
    assert "normalised innovations" in lines[0] and "Ljung-Box" in lines[0] and "initial guess" in lines[0]

    result = json.loads(run_vic("calibrate", small_dataset, "--backend", "ekf-pem", "--json", check_code=0).stdout)
    v = result["validation"]
    for key in ("frames", "count", "mean", "variance", "log_likelihood", "ljung_box", "histogram", "initial_guess"):
        assert key in v, key
    assert v["frames"] > 0 and v["count"] >= 2 * v["frames"]
    assert set(v["ljung_box"]) == {"statistic", "dof", "p_value", "critical_95"}
    assert 0.0 <= v["ljung_box"]["p_value"] <= 1.0
    h = v["histogram"]
    assert len(h["edges"]) == len(h["counts"]) + 1 == len(h["expected_normal"]) + 1
    assert sum(h["counts"]) <= v["count"]
    assert abs(sum(h["expected_normal"]) - v["count"]) < 1e-3 * v["count"]
    assert v["initial_guess"]["count"] == v["count"]
    assert "initial_guess" not in v["initial_guess"]


def test_batch_ml_has_no_validation(small_dataset):
    proc = run_vic("calibrate", small_dataset, "--backend", "batch-ml", "--json", check_code=0)
    assert "validation" not in json.loads(proc.stdout)
    text = run_vic("calibrate", small_dataset, "--backend", "batch-ml", check_code=0).stdout
    assert not any(line.startswith("validation (") for line in text.splitlines())
