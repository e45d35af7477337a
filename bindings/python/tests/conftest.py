"""Shared fixtures of the Python tests: simulated dataset folders and the `vic` command.

The tests run against an installed vic package (`pip install .`, the ctest python.pip_install test)
or a build tree's (PYTHONPATH=BUILD/python, VIC_CLI=BUILD/bin/vic; the ctest python.pytest test)."""
import sys
from pathlib import Path

import pytest

import vic

pytest.register_assert_rewrite("vic_test_helpers")
from vic_test_helpers import load_yaml, run_command  # noqa: E402,F401 (load_yaml: for the tests)

REPO = Path(__file__).resolve().parents[3]


def vic_command():
    """The `vic` command: the package's console entry (python -m vic), which runs the packaged C++
    binary, or $VIC_CLI when set (a build tree)."""
    return [sys.executable, "-m", "vic"]


def run_vic(*args, check_code=None, timeout=600):
    return run_command(vic_command(), args, check_code=check_code, timeout=timeout)


def without_runtime(result_dict):
    """The result object less runtime_s, the one key that differs between two runs."""
    return {key: value for key, value in result_dict.items() if key != "runtime_s"}


SMALL_CONFIG = {"seed": 11, "duration_s": 4, "camera_rate_hz": 10, "timeshift_cam_imu": 0.003}


@pytest.fixture(scope="session")
def small_dataset(tmp_path_factory):
    """(folder, truth) of a short simulated dataset with a 3 ms time shift, made once."""
    folder = tmp_path_factory.mktemp("small") / "dataset"
    truth = vic.simulate(folder, SMALL_CONFIG)
    return folder, truth


DIAGNOSE_CONFIG = {"seed": 12, "duration_s": 10, "timeshift_cam_imu": 0.004}


@pytest.fixture(scope="session")
def diagnose_dataset(tmp_path_factory):
    """(folder, truth) of a 10 s dataset with a 4 ms time shift: enough frames to diagnose."""
    folder = tmp_path_factory.mktemp("diagnose") / "dataset"
    truth = vic.simulate(folder, DIAGNOSE_CONFIG)
    return folder, truth
