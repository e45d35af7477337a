"""Shared fixtures of the Python tests: simulated dataset folders and the `vic` command.

The tests run against an installed vic package (`pip install .`, the ctest python.pip_install test)
or a build tree's (PYTHONPATH=BUILD/python, VIC_CLI=BUILD/bin/vic; the ctest python.pytest test)."""
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

import vic

REPO = Path(__file__).resolve().parents[3]


def vic_command():
    """The `vic` command: the package's console entry (python -m vic), which runs the packaged C++
    binary, or $VIC_CLI when set (a build tree)."""
    return [sys.executable, "-m", "vic"]


def run_vic(*args, check_code=None, timeout=600):
    proc = subprocess.run([*vic_command(), *map(str, args)], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=timeout)
    if check_code is not None:
        assert proc.returncode == check_code, (
            f"vic {' '.join(map(str, args))} exited {proc.returncode}, expected {check_code}\n"
            f"stdout: {proc.stdout}\nstderr: {proc.stderr}")
    return proc


class Yaml12Loader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2 floats ('3e-05' is a number)."""


Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


def load_yaml(path):
    with open(path) as f:
        return yaml.load(f, Loader=Yaml12Loader)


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
