"""The `vic` console entry point: the C++ command line shipped in the package (vic/bin/vic), plus the
Python subcommands `report` and `import-bag`. Exit codes and error lines follow the conventions:
0 ok, 1 the estimate failed, 2 bad input, 3 a quality gate failed; errors as one line "vic: <message>"."""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path
from typing import Callable, List, NoReturn, Optional, Sequence

from ._error import Error, Status

EXIT_OK, EXIT_ESTIMATE_FAILED, EXIT_BAD_INPUT, EXIT_QUALITY_GATE = 0, 1, 2, 3

_PYTHON_COMMANDS = {
    "report": "Write a self-contained HTML report of a calibration (Python, matplotlib)",
    "import-bag": "Convert a ROS 1 or ROS 2 bag into a dataset folder (Python, rosbags)",
}


def exit_code(status: int) -> int:
    """The CLI's exit code of a failed call (as tools/vic/command.cpp maps vic_status)."""
    if status in (Status.BAD_INPUT, Status.IO, Status.INVALID_ARGUMENT):
        return EXIT_BAD_INPUT
    return EXIT_ESTIMATE_FAILED


def cli_binary() -> Path:
    """The C++ `vic` binary: $VIC_CLI when set, else the one installed in the package."""
    override = os.environ.get("VIC_CLI")
    return Path(override) if override else Path(__file__).resolve().parent / "bin" / "vic"


class _Parser(argparse.ArgumentParser):
    """argparse with the CLI's usage errors: one line "vic: ...", exit code 2."""

    def error(self, message: str) -> NoReturn:
        raise Error(Status.INVALID_ARGUMENT, f"{self.prog}: {message} (see {self.prog} --help)")


def parser(command: str, description: str) -> argparse.ArgumentParser:
    return _Parser(prog=f"vic {command}", description=description)


def run_command(run: Callable[[List[str]], int], args: List[str]) -> int:
    """Runs a Python subcommand, turning vic.Error into the CLI's error line and exit code."""
    try:
        return run(args)
    except Error as e:
        print(f"vic: {' '.join(e.message.splitlines())}", file=sys.stderr)
        return exit_code(e.status)
    except KeyboardInterrupt:
        return 130


def _python_command(name: str) -> Callable[[List[str]], int]:
    if name == "report":
        from .report import main as report_main
        return report_main
    from .bag import main as bag_main
    return bag_main


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args[0] in _PYTHON_COMMANDS:
        return run_command(_python_command(args[0]), args[1:])
    binary = cli_binary()
    if not binary.is_file():
        print(f"vic: the vic command line is not installed at {binary} (set VIC_CLI to it)", file=sys.stderr)
        return EXIT_ESTIMATE_FAILED
    if args in ([], ["-h"], ["--help"]):
        code = subprocess.run([str(binary), *args]).returncode
        stream = sys.stdout if code == 0 else sys.stderr
        print("Python subcommands (vic COMMAND --help):", file=stream)
        for name, description in _PYTHON_COMMANDS.items():
            print(f"  {name:<12} {description}", file=stream)
        return code
    sys.stdout.flush()
    sys.stderr.flush()
    os.execv(str(binary), [str(binary), *args])
    return EXIT_ESTIMATE_FAILED  # not reached: execv replaces the process


if __name__ == "__main__":
    sys.exit(main())
