"""Shared helpers of the CLI tests: the `vic` binary (env var VIC_CLI) and running it."""
import os
import sys
from pathlib import Path

import pytest

# The runner and the YAML 1.2 reader are the Python package tests' (kept in their folder, which the
# pip test runs on its own).
sys.path.append(str(Path(__file__).resolve().parents[2] / "bindings" / "python" / "tests"))
pytest.register_assert_rewrite("vic_test_helpers")
from vic_test_helpers import load_yaml, run_command  # noqa: E402,F401 (load_yaml: for the tests)


def vic_binary():
    path = os.environ.get("VIC_CLI")
    if not path:
        raise RuntimeError("set VIC_CLI to the path of the vic binary (ctest does)")
    return path


def run_vic(*args, check_code=None):
    """Runs vic with args; returns the CompletedProcess (text mode). check_code asserts the exit."""
    return run_command([vic_binary()], args, check_code=check_code)


def assert_one_error_line(proc):
    """The conventions' error output: exactly one stderr line 'vic: <message>'; returns the message."""
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("vic: ")]
    assert len(errors) == 1, f"expected one 'vic: ' line on stderr, got: {proc.stderr!r}"
    assert lines[-1] == errors[0], f"the error line is not the last stderr line: {proc.stderr!r}"
    return errors[0][len("vic: "):]


@pytest.fixture(scope="session")
def small_dataset(tmp_path_factory):
    """A short simulated dataset folder (default camera and target), made once per session."""
    root = tmp_path_factory.mktemp("small")
    config = root / "small.yaml"
    config.write_text("seed: 11\nduration_s: 4\ncamera_rate_hz: 10\n")
    out = root / "dataset"
    run_vic("simulate", config, out, check_code=0)
    return out
