"""Calibrating many units (a production line): one calibration per dataset folder, run on any
concurrent.futures.Executor, each checked against quality gates, one JSON line per unit.

    from vic.batch import calibrate_many
    records = calibrate_many(folders, gates={"max_sigma_translation_m": 0.002,
                                             "max_reprojection_rms_px": 0.5},
                             imu_model="scale-misalignment", out=open("line.jsonl", "w"))

The gates are libvic's (vic_result_check_gate, the same check as `vic calibrate --gate NAME=VALUE`);
gate_names() lists them.
"""
from __future__ import annotations

import concurrent.futures
import json
import os
import sys
from typing import IO, Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

from . import _api, _vic
from ._error import Error, Status

Gates = Union[None, Mapping[str, float], Sequence[str]]


def gate_names() -> List[str]:
    """The quality gates libvic knows, e.g. max_sigma_translation_m, max_reprojection_rms_px."""
    return list(_vic.gate_names())


def parse_gates(gates: Gates) -> Dict[str, float]:
    """{name: value} from a mapping or from "NAME=VALUE" strings (the CLI's --gate); names checked."""
    if gates is None:
        return {}
    if isinstance(gates, Mapping):
        pairs = [(str(name), value) for name, value in gates.items()]
    else:
        pairs = []
        for text in gates:
            name, sep, value = str(text).partition("=")
            if not sep:
                raise Error(Status.INVALID_ARGUMENT, f"gate {text!r}: expected NAME=VALUE")
            pairs.append((name.strip(), value.strip()))
    known = gate_names()
    parsed: Dict[str, float] = {}
    for name, value in pairs:
        if name not in known:
            raise Error(Status.INVALID_ARGUMENT, f"unknown gate {name!r} (known: {', '.join(known)})")
        try:
            parsed[name] = float(value)
        except (TypeError, ValueError):
            raise Error(Status.INVALID_ARGUMENT, f"gate {name}: {value!r} is not a number") from None
    return parsed


def calibrate_unit(path: str, gates: Mapping[str, float], options: Mapping[str, Any]) -> Dict[str, Any]:
    """One unit's record: {dataset, passed, status, message, failed_gates, result}. result is the
    object `vic calibrate --json` prints (with its "gates" array) or None when the calibration failed;
    passed is True when it succeeded and every gate passed."""
    record: Dict[str, Any] = {"dataset": path, "passed": False, "status": _vic.status_string(Status.OK),
                              "message": "", "failed_gates": [], "result": None}
    try:
        result = _api.calibrate(path, **options)
        for name, value in gates.items():
            passed, _ = result.check_gate(name, value)
            if not passed:
                record["failed_gates"].append(name)
        record["result"] = result.to_dict()
        record["passed"] = not record["failed_gates"]
    except Error as e:
        record["status"] = _vic.status_string(int(e.status))
        record["message"] = e.message
    return record


def calibrate_many(paths: Iterable[Union[str, "os.PathLike[str]"]],
                   executor: Optional[concurrent.futures.Executor] = None, gates: Gates = None,
                   out: Optional[IO[str]] = None, progress: bool = True,
                   **options: Any) -> List[Dict[str, Any]]:
    """Calibrates every dataset folder in paths and returns their records (calibrate_unit) in the
    order of paths. executor: any concurrent.futures.Executor (default: a process pool, one worker
    per core); options: those of vic.calibrate (backend, imu_model, timeshift, max_iterations, ...).
    out, when given, receives one JSON line per unit, in the order of paths, as soon as it is known;
    progress prints one line per finished unit on stderr. A unit whose calibration fails is a record
    with passed False and the status and message of the failure; nothing is raised for it."""
    folders = [os.fspath(path) for path in paths]
    parsed_gates = parse_gates(gates)
    _api.check_calibrate_options(options)
    own_executor = executor is None
    if own_executor:
        executor = concurrent.futures.ProcessPoolExecutor(max_workers=max(1, min(os.cpu_count() or 1, len(folders))))
    records: List[Optional[Dict[str, Any]]] = [None] * len(folders)
    written = 0
    try:
        futures = {executor.submit(calibrate_unit, folder, parsed_gates, options): index
                   for index, folder in enumerate(folders)}
        done = 0
        for future in concurrent.futures.as_completed(futures):
            index = futures[future]
            records[index] = future.result()
            done += 1
            if progress:
                record = records[index]
                verdict = "passed" if record["passed"] else (
                    "failed " + ", ".join(record["failed_gates"]) if record["failed_gates"] else record["status"])
                print(f"vic: unit {done}/{len(folders)} {verdict}: {folders[index]}", file=sys.stderr, flush=True)
            while out is not None and written < len(records) and records[written] is not None:
                out.write(json.dumps(records[written]) + "\n")
                out.flush()
                written += 1
    finally:
        if own_executor:
            executor.shutdown(wait=True, cancel_futures=True)
    return [record for record in records if record is not None]
