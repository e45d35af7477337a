"""vic.batch.calibrate_many: many units on an executor, gates from libvic, one JSON line per unit."""
import concurrent.futures
import io
import json

import pytest

import vic
from vic import batch
from conftest import without_runtime

UNITS = 20


@pytest.fixture(scope="module")
def line(tmp_path_factory):
    """20 simulated units (different seeds and time shifts) and one folder that is not a dataset."""
    root = tmp_path_factory.mktemp("line")
    folders = []
    for unit in range(UNITS):
        folder = root / f"unit{unit:02d}"
        vic.simulate(folder, {"seed": 100 + unit, "duration_s": 3, "camera_rate_hz": 10,
                              "timeshift_cam_imu": 0.001 * (unit % 5), "pixel_noise_px": 0.2 + 0.02 * unit})
        folders.append(folder)
    return folders, root / "not-a-dataset"


def comparable(records):
    return [dict(r, result=without_runtime(r["result"]) if r["result"] else None) for r in records]


def test_gate_names_come_from_libvic():
    names = batch.gate_names()
    assert "max_reprojection_rms_px" in names and "max_sigma_translation_m" in names
    with pytest.raises(vic.Error) as caught:
        batch.parse_gates({"max_happiness": 1})
    assert caught.value.status is vic.Status.INVALID_ARGUMENT and "max_reprojection_rms_px" in caught.value.message
    assert batch.parse_gates(["max_reprojection_rms_px=0.5"]) == {"max_reprojection_rms_px": 0.5}


def test_pool_of_two_gives_the_results_of_one_by_one(line):
    folders, _ = line
    # A limit between the units' reprojection RMS (their pixel noise grows with the unit number),
    # so that some pass and some fail.
    gates = {"max_reprojection_rms_px": 0.4, "require_converged": 1}
    one_by_one = [batch.calibrate_unit(str(f), batch.parse_gates(gates), {}) for f in folders]
    out = io.StringIO()
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        pooled = batch.calibrate_many(folders, executor=pool, gates=gates, out=out, progress=False)
    assert comparable(pooled) == comparable(one_by_one)
    lines = out.getvalue().splitlines()
    assert len(lines) == UNITS and [json.loads(text)["dataset"] for text in lines] == [str(f) for f in folders]
    passed = [r["passed"] for r in pooled]
    assert any(passed) and not all(passed)
    for record in pooled:
        rms = record["result"]["residuals"]["reprojection_rms_px"]
        assert record["passed"] == (rms <= 0.4 and record["result"]["converged"])
        assert record["failed_gates"] == ([] if rms <= 0.4 else ["max_reprojection_rms_px"])
        gate = {g["name"]: g for g in record["result"]["gates"]}["max_reprojection_rms_px"]
        assert gate["actual"] == rms and gate["limit"] == 0.4


def test_a_failing_unit_is_a_record_not_an_exception(line):
    folders, missing = line
    records = batch.calibrate_many([folders[0], missing], executor=concurrent.futures.ThreadPoolExecutor(2),
                                   progress=False)
    assert records[0]["passed"] and records[0]["status"] == "ok"
    assert not records[1]["passed"] and records[1]["result"] is None
    assert records[1]["status"] in ("bad input", "i/o error") and str(missing) in records[1]["message"]


def test_default_executor_and_options(line):
    folders, _ = line
    records = batch.calibrate_many(folders[:2], imu_model="scale-misalignment", progress=False)
    assert [r["result"]["imu_model"] for r in records] == ["scale-misalignment"] * 2
    with pytest.raises(vic.Error):
        batch.calibrate_many(folders[:1], colour="red")
