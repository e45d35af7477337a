"""`vic detect DATASET` and `vic calibrate --redetect` (conventions "Dataset folder": when both images
and corners.csv exist, corners.csv wins unless --redetect): what is kept, what is written, that
calibrate never writes into its input, and the roles of stdout (one summary line per camera) and
stderr (progress)."""
import csv
import hashlib

import pytest

from conftest import assert_one_error_line, run_vic


def corner_rows(path):
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    return [row for row in csv.reader(lines[1:]) if row]


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def imaged(tmp_path_factory):
    """A short simulated dataset with images; the simulator's corners.csv carries pixel noise."""
    root = tmp_path_factory.mktemp("imaged")
    config = root / "sim.yaml"
    config.write_text("seed: 5\nduration_s: 3\ncamera_rate_hz: 10\nimages: true\npixel_noise_px: 0.5\n")
    run_vic("simulate", config, root / "dataset", check_code=0)
    return root / "dataset"


def test_existing_corners_are_kept_without_redetect(imaged):
    corners = imaged / "mav0/cam0/corners.csv"
    before = digest(corners)
    proc = run_vic("detect", imaged, check_code=0)
    assert digest(corners) == before
    assert proc.stdout.splitlines() == [line for line in proc.stdout.splitlines() if line.startswith("cam0: kept")]
    assert len(proc.stdout.splitlines()) == 1


def test_redetect_replaces_corners_and_reports_progress(imaged, tmp_path):
    dataset = tmp_path / "copy"
    run_vic("simulate", imaged.parent / "sim.yaml", dataset, check_code=0)
    corners = dataset / "mav0/cam0/corners.csv"
    simulated = corner_rows(corners)
    proc = run_vic("detect", dataset, "--redetect", "--verbose", check_code=0)
    detected = corner_rows(corners)
    # Detected corners, not the simulator's noisy ones: same frames and ids, different pixels.
    assert len(detected) > 0.95 * len(simulated)
    assert {(r[0], r[1]) for r in detected} <= {(r[0], r[1]) for r in simulated}
    assert detected != simulated
    # stdout: one summary line; stderr: the progress, ending with every image done.
    assert len(proc.stdout.splitlines()) == 1 and proc.stdout.startswith("cam0: ")
    images = len(list((dataset / "mav0/cam0/data").iterdir()))
    assert f"cam0: {images}/{images} images" in proc.stderr.splitlines()
    # The same images detected again give the same file, byte for byte, whatever the threads.
    first = digest(corners)
    run_vic("detect", dataset, "--redetect", "--threads", "1", check_code=0)
    assert digest(corners) == first


def test_no_progress_lines_without_verbose_when_stderr_is_not_a_terminal(imaged, tmp_path):
    dataset = tmp_path / "copy"
    run_vic("simulate", imaged.parent / "sim.yaml", dataset, check_code=0)
    proc = run_vic("detect", dataset, "--redetect", check_code=0)
    assert " images" in proc.stdout
    assert not any(line.startswith("cam0: ") and line.endswith(" images") for line in proc.stderr.splitlines())


def test_calibrate_redetect_leaves_the_dataset_alone(imaged):
    files = {p: digest(p) for p in sorted(imaged.rglob("*")) if p.is_file()}
    proc = run_vic("calibrate", imaged, "--redetect", "--verbose", check_code=0)
    assert "detecting the target in cam0's images" in proc.stderr
    assert {p: digest(p) for p in sorted(imaged.rglob("*")) if p.is_file()} == files


def test_calibrate_detects_a_camera_without_corners(imaged, tmp_path):
    dataset = tmp_path / "copy"
    run_vic("simulate", imaged.parent / "sim.yaml", dataset, check_code=0)
    (dataset / "mav0/cam0/corners.csv").unlink()
    proc = run_vic("calibrate", dataset, check_code=0)
    assert "detecting the target in cam0's images" in proc.stderr
    assert not (dataset / "mav0/cam0/corners.csv").exists()


def test_missing_image_is_bad_input_naming_it(imaged, tmp_path):
    dataset = tmp_path / "copy"
    run_vic("simulate", imaged.parent / "sim.yaml", dataset, check_code=0)
    victim = sorted((dataset / "mav0/cam0/data").iterdir())[2]
    victim.unlink()
    proc = run_vic("detect", dataset, "--redetect", check_code=2)
    assert victim.name in assert_one_error_line(proc)
    proc = run_vic("calibrate", dataset, "--redetect", check_code=2)
    assert victim.name in assert_one_error_line(proc)
