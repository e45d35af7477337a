"""Shared helpers of the CLI tests: the `vic` binary (env var VIC_CLI) and running it."""
import os
import re
import subprocess

import pytest
import yaml


def vic_binary():
    path = os.environ.get("VIC_CLI")
    if not path:
        raise RuntimeError("set VIC_CLI to the path of the vic binary (ctest does)")
    return path


def run_vic(*args, check_code=None):
    """Runs vic with args; returns the CompletedProcess (text mode). check_code asserts the exit."""
    proc = subprocess.run([vic_binary(), *map(str, args)], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=600)
    if check_code is not None:
        assert proc.returncode == check_code, (
            f"vic {' '.join(map(str, args))} exited {proc.returncode}, expected {check_code}\n"
            f"stdout: {proc.stdout}\nstderr: {proc.stderr}")
    return proc


class Yaml12Loader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2's floats: PyYAML follows YAML 1.1, where a float needs a
    '.', so it reads '3e-05' as a string. The values' meaning is checked with this loader; whether
    YAML 1.1 readers (Kalibr) see numbers is a test of its own (test_simulate)."""


Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


def load_yaml(path):
    with open(path) as f:
        return yaml.load(f, Loader=Yaml12Loader)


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
