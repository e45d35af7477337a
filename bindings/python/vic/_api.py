"""The functions of the vic package (conventions "Python"): thin wrappers over vic._vic."""
from __future__ import annotations

import json
import os
from typing import Any, Dict, Mapping, Optional, Tuple, Union

from . import _vic
from ._error import Error, Status

PathLike = Union[str, "os.PathLike[str]"]
Config = Union[None, Mapping[str, Any], PathLike]

# The ground-truth keys of truth.yaml that the conventions list, read from the truth result.
_TRUTH_KEYS = ("T_cam_imu", "timeshift_cam_imu", "line_delay", "S_g", "T_g", "S_a",
               "gyro_bias", "accel_bias", "gravity_target")

_CALIBRATE_OPTIONS = ("max_iterations", "verbose", "keep_residual_details")


def load_dataset(path: PathLike, camchain: Optional[PathLike] = None, imu: Optional[PathLike] = None,
                 target: Optional[PathLike] = None) -> _vic.Dataset:
    """Loads a dataset folder (EuRoC/ASL layout). camchain, imu and target, when given, replace the
    folder's camchain.yaml, imu.yaml and target.yaml (Kalibr's --cam, --imu, --target)."""
    return _vic.Dataset.load(os.fspath(path), camchain, imu, target)


def _config_text(config: Config) -> Tuple[Optional[str], str]:
    """(YAML/JSON text or None, name for messages) of a simulator configuration."""
    if config is None:
        return None, ""
    if isinstance(config, Mapping):
        return json.dumps(dict(config)), "config"
    path = os.fspath(config)
    try:
        with open(path, encoding="utf-8") as f:
            return f.read(), path
    except OSError as e:
        raise Error(Status.IO, f"{path}: {e.strerror}") from None


def _truth_dict(truth: _vic.Result) -> Dict[str, Any]:
    values = {
        "T_cam_imu": truth.T_cam_imu(0),
        "timeshift_cam_imu": truth.timeshift_cam_imu(0),
        "line_delay": truth.line_delay(0) or 0.0,
        "S_g": truth.gyro_scale_misalignment,
        "T_g": truth.gyro_g_sensitivity,
        "S_a": truth.accel_scale_misalignment,
        "gyro_bias": truth.gyro_bias,
        "accel_bias": truth.accel_bias,
        "gravity_target": truth.gravity_target,
    }
    return {key: values[key] for key in _TRUTH_KEYS}


def simulate(out_dir: PathLike, config: Config = None) -> Dict[str, Any]:
    """Simulates a dataset into out_dir (with truth.yaml) and returns the truth: T_cam_imu (4x4),
    timeshift_cam_imu, line_delay, S_g, T_g, S_a (3x3), gyro_bias, accel_bias, gravity_target (3).
    config: None (the defaults), a dict of configuration keys, or the path of a YAML file."""
    text, name = _config_text(config)
    _, truth = _vic.simulate(text, name, os.fspath(out_dir))
    return _truth_dict(truth)


def simulate_dataset(config: Config = None) -> Tuple[_vic.Dataset, Dict[str, Any]]:
    """Simulates in memory: (the Dataset, the truth as simulate() returns it); no file is written."""
    text, name = _config_text(config)
    dataset, truth = _vic.simulate(text, name, None)
    return dataset, _truth_dict(truth)


def _as_dataset(dataset: Union[_vic.Dataset, PathLike]) -> _vic.Dataset:
    return dataset if isinstance(dataset, _vic.Dataset) else load_dataset(dataset)


def check_calibrate_options(options: Mapping[str, Any]) -> None:
    """Raises vic.Error(INVALID_ARGUMENT) for an option calibrate() does not know or a bad value."""
    unknown = sorted(set(options) - set(_CALIBRATE_OPTIONS) - {"backend", "imu_model", "timeshift"})
    if unknown:
        raise Error(Status.INVALID_ARGUMENT,
                    f"calibrate: unknown option {unknown[0]!r} (known: {', '.join(_CALIBRATE_OPTIONS)})")
    max_iterations = options.get("max_iterations")
    if max_iterations is not None and (isinstance(max_iterations, bool) or not isinstance(max_iterations, int)
                                       or max_iterations < 1):
        raise Error(Status.INVALID_ARGUMENT, "calibrate: max_iterations must be an integer >= 1")


def calibrate(dataset: Union[_vic.Dataset, PathLike], backend: str = "batch-ml",
              imu_model: str = "calibrated", timeshift: bool = True, **options: Any) -> _vic.Result:
    """Calibrates a Dataset (or a dataset folder) as `vic calibrate` does. Options: max_iterations
    (int, the library's default when absent), verbose (bool: progress on stderr),
    keep_residual_details (bool, batch-ml: Result.corner_residuals() and Result.frame_states())."""
    check_calibrate_options(options)
    return _vic.calibrate(_as_dataset(dataset), backend, imu_model, bool(timeshift),
                          options.get("max_iterations") or 0, bool(options.get("verbose", False)),
                          bool(options.get("keep_residual_details", False)))


def diagnose(dataset: Union[_vic.Dataset, PathLike], base_model: Optional[str] = None,
             family_alpha: float = 0.0) -> Dict[str, Any]:
    """The object `vic diagnose --json` prints: the base model (None: "calibrated-no-timeshift",
    Hol 2010's; else an IMU model name, optionally with "-no-timeshift") fitted, every effect tested
    against it, the cause named and the extended model's gain on held-out data. family_alpha: the
    family-wise error rate of each selection step (0: libvic's default, 0.01)."""
    return _vic.diagnose(_as_dataset(dataset), base_model, float(family_alpha))


def detect(dataset: _vic.Dataset, camera: int = 0, redetect: bool = False, threads: int = 0,
           corners_csv: Optional[PathLike] = None) -> Dict[str, int]:
    """Detects the target in the images of a dataset loaded from a folder (as `vic detect`) and
    replaces the camera's frames; returns the counts (images, frames, corners, ...)."""
    return _vic.detect(dataset, camera, redetect, threads,
                       None if corners_csv is None else os.fspath(corners_csv))


def identify_noise(source: Union[_vic.Dataset, PathLike]) -> Dict[str, Any]:
    """The object `vic noise --json` prints, from a static recording (Dataset, folder or IMU CSV)."""
    if isinstance(source, _vic.Dataset):
        return _vic.identify_noise(source)
    return _vic.identify_noise_path(os.fspath(source))
