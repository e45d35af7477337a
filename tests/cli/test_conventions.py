"""An independent check of the conventions (conventions.md: frames, time-shift sign, rolling shutter,
IMU model, gravity) on a `vic simulate` dataset. Written from conventions.md alone, with numpy and
PyYAML and none of vic's code: every corner must be the projection of its target point at the time
the conventions say, and every IMU sample the model of the conventions applied to the ground-truth
motion.

The dataset is noise free, with a nonzero time shift and line delay, non-identity S_g and S_a and a
nonzero T_g, and a 1000 Hz IMU (so numerical differentiation of the ground truth is accurate).
"""
import csv

import numpy as np
import pytest
import yaml

from conftest import load_yaml, run_vic

G = 9.81
G_W = np.array([0.0, 0.0, -G])  # conventions "Frames": W is z up, g_W = (0, 0, -g)
TIMESHIFT = 0.01                # s, t_imu = t_cam + timeshift_cam_imu
LINE_DELAY = 30e-6              # s/row
IMU_RATE = 1000.0               # Hz

CONFIG = f"""\
seed: 3
duration_s: 6
imu_rate_hz: {IMU_RATE}
camera_rate_hz: 20
timeshift_cam_imu: {TIMESHIFT}
line_delay: {LINE_DELAY}
noise_free: true
S_g: [[1.01, 0.0, 0.0], [0.002, 0.99, 0.0], [-0.003, 0.001, 1.02]]
T_g: [[0.001, -0.0005, 0.0002], [0.0003, 0.0008, -0.0004], [-0.0002, 0.0001, 0.0006]]
S_a: [[0.98, 0.004, -0.002], [0.003, 1.015, 0.001], [-0.001, 0.002, 1.005]]
"""

# Tolerances from the size of what this test itself neglects (the simulator is noise free):
# slerp / cubic interpolation of a 1 kHz trajectory moves a corner by < 1e-3 px, and central
# differences at h = 1 ms err by ~1e-5 rad/s and ~1e-4 m/s^2.
CORNER_TOL_PX = 0.01
GYRO_TOL = 1e-4    # rad/s
ACCEL_TOL = 1e-3   # m/s^2


# --- independent maths ----------------------------------------------------------------------------

def quat_to_rot(q):
    """Hamilton quaternions [w, x, y, z] (..., 4) -> rotation matrices (..., 3, 3)."""
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def quat_mul(a, b):
    """Hamilton product a * b of [w, x, y, z] arrays (..., 4)."""
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def quat_conj(q):
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def slerp(q0, q1, s):
    """Spherical interpolation between unit quaternions q0, q1 (n, 4) at fractions s (n,)."""
    dot = np.sum(q0 * q1, axis=-1)
    q1 = np.where(dot[:, None] < 0, -q1, q1)
    dot = np.abs(dot).clip(-1.0, 1.0)
    theta = np.arccos(dot)
    small = theta < 1e-12
    sin_theta = np.where(small, 1.0, np.sin(theta))
    w0 = np.where(small, 1.0 - s, np.sin((1.0 - s) * theta) / sin_theta)
    w1 = np.where(small, s, np.sin(s * theta) / sin_theta)
    q = w0[:, None] * q0 + w1[:, None] * q1
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def project_pinhole_radtan(p_C, intrinsics, distortion):
    """Pinhole + radial-tangential (Kalibr 'pinhole' / 'radtan'; OpenCV's model and pixel centre
    convention: the top-left pixel's centre at (0, 0))."""
    fu, fv, cu, cv = intrinsics
    k1, k2, p1, p2 = distortion
    x = p_C[:, 0] / p_C[:, 2]
    y = p_C[:, 1] / p_C[:, 2]
    r2 = x * x + y * y
    radial = 1 + k1 * r2 + k2 * r2 * r2
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return np.stack([fu * xd + cu, fv * yd + cv], axis=1)


def matrix(value, shape):
    return np.array(value, dtype=float).reshape(shape)


# --- the dataset ------------------------------------------------------------------------------

class GroundTruth:
    """mav0/state_groundtruth_estimate0/data.csv (EuRoC: R = world W, S = body B; IMU clock)."""

    def __init__(self, path):
        with open(path, newline="") as f:
            rows = [row for row in csv.reader(f) if row and not row[0].startswith("#")]
        self.t_ns = np.array([int(row[0]) for row in rows], dtype=np.int64)
        values = np.array([[float(v) for v in row[1:]] for row in rows])
        assert values.shape[1] == 16, "expected p(3), q(4), v(3), b_w(3), b_a(3)"
        self.p_W_B = values[:, 0:3]
        q = values[:, 3:7]
        # One hemisphere, so differences and interpolation see a continuous curve.
        for k in range(1, len(q)):
            if np.dot(q[k], q[k - 1]) < 0:
                q[k] = -q[k]
        self.q_W_B = q
        self.v_W_B = values[:, 7:10]
        self.b_g = values[:, 10:13]
        self.b_a = values[:, 13:16]
        self.t0 = int(self.t_ns[0])
        self.t_s = (self.t_ns - self.t0) * 1e-9

    def pose(self, t_s):
        """(R_W_B, p_W_B) at times t_s (s since the first stamp): slerp for the attitude, a cubic
        through the four surrounding samples for the position."""
        k = np.searchsorted(self.t_s, t_s, side="right") - 1
        assert np.all(k >= 1) and np.all(k + 2 < len(self.t_s)), "time outside the ground truth"
        s = (t_s - self.t_s[k]) / (self.t_s[k + 1] - self.t_s[k])
        R = quat_to_rot(slerp(self.q_W_B[k], self.q_W_B[k + 1], s))
        # Lagrange cubic through samples k-1, k, k+1, k+2 (nodes at -1, 0, 1, 2 in units of s).
        nodes = np.array([-1.0, 0.0, 1.0, 2.0])
        p = np.zeros((len(t_s), 3))
        for j in range(4):
            weight = np.ones_like(s)
            for m in range(4):
                if m != j:
                    weight *= (s - nodes[m]) / (nodes[j] - nodes[m])
            p += weight[:, None] * self.p_W_B[k - 1 + j]
        return R, p


def load_simulation(out):
    """truth.yaml, corners, IMU samples and ground truth of a `vic simulate` folder."""
    truth = load_yaml(out / "truth.yaml")
    with open(out / "mav0/cam0/corners.csv", newline="") as f:
        rows = [row for row in csv.reader(f) if row and not row[0].startswith("#")]
    corners = {
        "t_ns": np.array([int(row[0]) for row in rows], dtype=np.int64),
        "id": np.array([int(row[1]) for row in rows]),
        "uv": np.array([[float(row[2]), float(row[3])] for row in rows]),
        "p_T": np.array([[float(row[4]), float(row[5]), float(row[6])] for row in rows]),
    }
    with open(out / "mav0/imu0/data.csv", newline="") as f:
        rows = [row for row in csv.reader(f) if row and not row[0].startswith("#")]
    imu = {
        "t_ns": np.array([int(row[0]) for row in rows], dtype=np.int64),
        "gyro": np.array([[float(v) for v in row[1:4]] for row in rows]),
        "accel": np.array([[float(v) for v in row[4:7]] for row in rows]),
    }
    gt = GroundTruth(out / "mav0/state_groundtruth_estimate0/data.csv")
    return {"truth": truth, "corners": corners, "imu": imu, "gt": gt}


@pytest.fixture(scope="module")
def sim(tmp_path_factory):
    root = tmp_path_factory.mktemp("conventions")
    config = root / "conventions.yaml"
    config.write_text(CONFIG)
    out = root / "dataset"
    run_vic("simulate", config, out, check_code=0)
    return load_simulation(out)


def test_truth_holds_the_configuration(sim):
    truth = sim["truth"]
    assert truth["timeshift_cam_imu"] == TIMESHIFT
    assert truth["line_delay"] == LINE_DELAY
    config = yaml.safe_load(CONFIG)
    for key in ("S_g", "T_g", "S_a"):
        assert np.array_equal(matrix(truth[key], (3, 3)), matrix(config[key], (3, 3))), key
    camera = truth["camera"]
    assert camera["camera_model"] == "pinhole" and camera["distortion_model"] == "radtan"
    # Noise free: the biases are constant, and truth.yaml's means (summed in floating point) equal
    # the ground truth's.
    gt = sim["gt"]
    assert np.allclose(gt.b_g, np.array(truth["gyro_bias"], dtype=float), atol=1e-12, rtol=0)
    assert np.allclose(gt.b_a, np.array(truth["accel_bias"], dtype=float), atol=1e-12, rtol=0)
    # The ground truth is on the IMU clock: one state per IMU sample.
    assert np.array_equal(gt.t_ns, sim["imu"]["t_ns"])


def corner_residuals(sim, timeshift, line_delay):
    """Observed minus predicted pixel for every corner, with the exposure time of row v
    t_imu = t_cam + timeshift + (v - H/2) line_delay (conventions "Time")."""
    truth, corners, gt = sim["truth"], sim["corners"], sim["gt"]
    camera = truth["camera"]
    height = camera["resolution"][1]
    T_cam_imu = matrix(truth["T_cam_imu"], (4, 4))
    T_W_T = matrix(truth["T_world_target"], (4, 4))

    v = corners["uv"][:, 1]
    t_cam = (corners["t_ns"] - gt.t0) * 1e-9
    t_imu = t_cam + timeshift + (v - height / 2.0) * line_delay
    R_W_B, p_W_B = gt.pose(t_imu)

    p_W = corners["p_T"] @ T_W_T[:3, :3].T + T_W_T[:3, 3]                   # p_W = T_W_T p_T
    p_B = np.einsum("nji,nj->ni", R_W_B, p_W - p_W_B)                        # p_B = inv(T_W_B) p_W
    p_C = p_B @ T_cam_imu[:3, :3].T + T_cam_imu[:3, 3]                       # p_C = T_cam_imu p_B
    assert np.all(p_C[:, 2] > 0), "a corner behind the camera"
    uv = project_pinhole_radtan(p_C, camera["intrinsics"], camera["distortion_coeffs"])
    return np.linalg.norm(corners["uv"] - uv, axis=1)


def test_corners_are_projections_at_the_conventions_time(sim):
    corners = sim["corners"]
    assert len(corners["t_ns"]) > 1000
    # Each corner's target position is Kalibr's AprilGrid layout point (z = 0 plane of T).
    assert np.all(corners["p_T"][:, 2] == 0.0)

    error = corner_residuals(sim, TIMESHIFT, LINE_DELAY)
    assert error.max() < CORNER_TOL_PX, f"max corner error {error.max():.3g} px"

    rms = np.sqrt(np.mean(error ** 2))
    # The opposite time-shift sign fits clearly worse ...
    wrong_sign = corner_residuals(sim, -TIMESHIFT, LINE_DELAY)
    rms_wrong_sign = np.sqrt(np.mean(wrong_sign ** 2))
    assert rms_wrong_sign > 0.1 and rms_wrong_sign > 50 * rms, (rms, rms_wrong_sign)
    # ... and so do a global shutter and the opposite row order.
    for line_delay in (0.0, -LINE_DELAY):
        other = corner_residuals(sim, TIMESHIFT, line_delay)
        rms_other = np.sqrt(np.mean(other ** 2))
        assert rms_other > 10 * rms and rms_other > 0.05, (line_delay, rms, rms_other)


def test_imu_samples_follow_the_imu_model(sim):
    truth, imu, gt = sim["truth"], sim["imu"], sim["gt"]
    h = 1.0 / IMU_RATE
    assert np.all(np.diff(imu["t_ns"]) == int(round(h * 1e9)))
    S_g, T_g, S_a = (matrix(truth[key], (3, 3)) for key in ("S_g", "T_g", "S_a"))
    b_g = np.array(truth["gyro_bias"], dtype=float)
    b_a = np.array(truth["accel_bias"], dtype=float)

    # Interior samples k, with central differences of the ground truth.
    q = gt.q_W_B
    q_dot = (q[2:] - q[:-2]) / (2 * h)
    q_mid = q[1:-1] / np.linalg.norm(q[1:-1], axis=1, keepdims=True)
    w_B = 2.0 * quat_mul(quat_conj(q_mid), q_dot)[:, 1:]     # q_dot = 1/2 q * (0, w_B)
    a_W = (gt.p_W_B[2:] - 2 * gt.p_W_B[1:-1] + gt.p_W_B[:-2]) / h ** 2
    R_W_B = quat_to_rot(q_mid)
    a_B = np.einsum("nji,nj->ni", R_W_B, a_W - G_W)          # a_B = R_B_W (a_W - g_W)

    gyro_model = w_B @ S_g.T + a_B @ T_g.T + b_g             # S_g w_B + T_g a_B + b_g
    accel_model = a_B @ S_a.T + b_a                          # S_a a_B + b_a
    gyro_error = np.abs(imu["gyro"][1:-1] - gyro_model).max()
    accel_error = np.abs(imu["accel"][1:-1] - accel_model).max()
    assert gyro_error < GYRO_TOL, gyro_error
    assert accel_error < ACCEL_TOL, accel_error

    # The data excite what is checked: rotation and acceleration well above the tolerances, and
    # T_g's and the off-diagonal terms' contributions larger than them too.
    assert np.abs(w_B).max() > 0.2 and np.abs(a_W).max() > 0.2
    assert np.abs(a_B @ T_g.T).max() > 10 * GYRO_TOL
    assert np.abs(gyro_model - (w_B + b_g)).max() > 10 * GYRO_TOL
    assert np.abs(accel_model - (a_B + b_a)).max() > 10 * ACCEL_TOL


def test_gravity_in_the_target_frame(sim):
    truth = sim["truth"]
    T_W_T = matrix(truth["T_world_target"], (4, 4))
    g_T = T_W_T[:3, :3].T @ G_W                               # g_T = R_T_W g_W
    assert np.allclose(np.array(truth["gravity_target"], dtype=float), g_T, atol=1e-12, rtol=0)
