"""vic report: one self-contained HTML file, rendered headless by Chromium and checked on a screenshot."""
import os
import re
import stat
import shutil
import subprocess

import numpy as np
import pytest

import vic
from conftest import run_vic

pytest.importorskip("matplotlib")
PIL_Image = pytest.importorskip("PIL.Image")

WIDTH, HEIGHT = 1100, 2600


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    if os.environ.get("CI"):
        pytest.fail("chromium is not installed (tools/install-deps.sh installs it)")
    pytest.skip("chromium is not installed")


def screenshot(html_path, png_path, profile):
    """Renders the file headless (no network, no sandbox: the CI runs as root) into a PNG."""
    command = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--hide-scrollbars", f"--user-data-dir={profile}", f"--window-size={WIDTH},{HEIGHT}",
               f"--screenshot={png_path}", html_path.resolve().as_uri()]
    subprocess.run(command, capture_output=True, stdin=subprocess.DEVNULL, timeout=180, check=True)
    return np.asarray(PIL_Image.open(png_path).convert("RGB")).astype(int)


def coloured_pixels(pixels):
    """Pixels of a clear hue (plot lines, bars, the hexbin map), not grey text or white paper."""
    return int(np.count_nonzero(pixels.max(axis=2) - pixels.min(axis=2) > 60))


@pytest.fixture(scope="module")
def report(diagnose_dataset, tmp_path_factory):
    folder, _ = diagnose_dataset
    out = tmp_path_factory.mktemp("report") / "report.html"
    proc = run_vic("report", folder, "--out", out, check_code=0)
    assert proc.stdout == ""  # progress on stderr only
    return out


def test_report_is_self_contained_with_the_summary(report, diagnose_dataset):
    text = report.read_text()
    assert not re.search(r"https?://", text)
    sources = re.findall(r'src="([^"]*)"', text)
    # the data plots (3), the reprojection errors, the residual histogram, the trajectory
    assert len(sources) == 6 and all(s.startswith("data:image/png;base64,") for s in sources)
    result = vic.calibrate(diagnose_dataset[0]).to_dict()
    camera = result["cameras"][0]
    assert f"{camera['timeshift_cam_imu'] * 1e3:.5g}" in text
    assert f"{camera['T_cam_imu'][0][3]:.6g}" in text
    for label in ("T_cam_imu", "p_imu_cam", "sigma", "S_g", "S_a", "gyro bias", "Diagnosis",
                  "excitation", "Target observations", "cause timeshift", "validation_cost_base",
                  "Reprojection errors", "Normalised residuals", "Estimated trajectory"):
        assert label in text, label
    # The details' figures are the calibration's: the per-axis RMS the result reports.
    rms = re.search(r"reprojection RMS ([0-9.e-]+) px per axis", text)
    assert rms and abs(float(rms.group(1)) - result["residuals"]["reprojection_rms_px"]) <= 1e-3 * float(rms.group(1))
    frames = re.search(r"(\d+) frame states", text)
    assert frames and int(frames.group(1)) == result["residuals"]["frames_used"]


def test_report_from_a_result_file(small_dataset, tmp_path):
    folder, _ = small_dataset
    vic.calibrate(folder).write_json(tmp_path / "r.json")
    old_umask = os.umask(0o027)
    try:
        run_vic("report", tmp_path / "r.json", "--out", tmp_path / "only.html", check_code=0)
    finally:
        os.umask(old_umask)
    assert "No dataset given" in (tmp_path / "only.html").read_text()
    assert stat.S_IMODE((tmp_path / "only.html").stat().st_mode) == 0o640  # 0666 less the umask, as open()
    run_vic("report", tmp_path / "r.json", "--dataset", folder, "--out", tmp_path / "both.html", check_code=0)
    assert (tmp_path / "both.html").read_text().count("data:image/png;base64,") == 3
    assert "No residual details" in (tmp_path / "both.html").read_text()
    (tmp_path / "bad.json").write_text("{not json")
    proc = run_vic("report", tmp_path / "bad.json", "--out", tmp_path / "x.html", check_code=2)
    assert "bad.json" in proc.stderr and not (tmp_path / "x.html").exists()


def test_report_renders_headless(report, tmp_path):
    pixels = screenshot(report, tmp_path / "report.png", tmp_path / "profile1")
    assert pixels.shape == (HEIGHT, WIDTH, 3)
    ink = np.count_nonzero(pixels.min(axis=2) < 200) / (WIDTH * HEIGHT)
    assert ink > 0.02, ink
    # The same page without its images: what colour remains is not the plots', so the embedded
    # PNGs are what the browser drew.
    stripped = tmp_path / "stripped.html"
    stripped.write_text(re.sub(r'<img [^>]*>', "", report.read_text()))
    bare = screenshot(stripped, tmp_path / "stripped.png", tmp_path / "profile2")
    assert coloured_pixels(pixels) > 20_000 and coloured_pixels(bare) < 100, (
        coloured_pixels(pixels), coloured_pixels(bare))
