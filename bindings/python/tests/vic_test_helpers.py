"""Helpers that the package's tests share with the CLI tests: running a command with an expected exit
code, and reading YAML with YAML 1.2's floats. They live here, beside the package's tests, so that
those need nothing outside this folder when tests/python/pip_install_test.sh runs them from a fresh
venv; tests/cli/conftest.py imports this file from here (the CLI tests always run in the source
tree). No vic import: the CLI tests run without the package."""
import re
import subprocess

import yaml


def run_command(command, args, check_code=None, timeout=600):
    """Runs command + args (text mode, stdin closed); returns the CompletedProcess. check_code asserts
    the exit code, showing both outputs when it differs."""
    proc = subprocess.run([*command, *map(str, args)], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=timeout)
    if check_code is not None:
        assert proc.returncode == check_code, (
            f"vic {' '.join(map(str, args))} exited {proc.returncode}, expected {check_code}\n"
            f"stdout: {proc.stdout}\nstderr: {proc.stderr}")
    return proc


class Yaml12Loader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2's floats: PyYAML follows YAML 1.1, where a float needs a
    '.', so it reads '3e-05' as a string. The values' meaning is checked with this loader; whether
    YAML 1.1 readers (Kalibr) see numbers is a test of its own (tests/cli/test_simulate.py)."""


Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


def load_yaml(path):
    with open(path) as f:
        return yaml.load(f, Loader=Yaml12Loader)
