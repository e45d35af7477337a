"""vic: camera-IMU calibration (extrinsics, time shift, IMU intrinsics and their uncertainty).

The compiled module vic._vic binds libvic's C ABI (vic.h, through vic.hpp); this package re-exports it
with the API of the project's conventions ("Python"):

    import vic
    truth = vic.simulate("/tmp/sim", {"seed": 3, "timeshift_cam_imu": 0.004})
    result = vic.calibrate(vic.load_dataset("/tmp/sim"), imu_model="scale-misalignment")
    result.T_cam_imu()            # numpy (4, 4)
    result.to_dict()              # the object `vic calibrate --json` prints

Failures raise vic.Error, with .status (vic.Status) and .message.
"""
from ._error import Error, Status
from ._vic import Dataset, Result, camera_model_names
from ._vic import version as _library_version
from ._api import (calibrate, detect, diagnose, identify_noise, load_dataset, simulate,
                   simulate_dataset)

__version__ = _library_version()

__all__ = [
    "Dataset", "Error", "Result", "Status", "calibrate", "camera_model_names", "detect", "diagnose",
    "identify_noise", "load_dataset", "simulate", "simulate_dataset", "__version__",
]
