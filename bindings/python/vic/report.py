"""`vic report RESULT_OR_DATASET [--out report.html]`: one self-contained HTML file (plots embedded as
PNG data URIs; matplotlib's Agg backend, no display needed).

RESULT_OR_DATASET is a result JSON (`vic calibrate --out r.json`; add --dataset DIR for the data
plots) or a dataset folder, which is calibrated first (--backend, --imu-model, --no-timeshift) and
diagnosed when libvic can. The report holds the summary table (extrinsics, time shift, IMU
intrinsics, sigmas, residual figures), the angular rate and specific force with the excitation per
axis, the target observations over time and over the image, for a calibrated dataset folder
(batch-ml) the reprojection errors over time and over the image, the normalised residual histogram
against N(0, 1) (Hol 2010 Fig. 7) and the estimated trajectory in the target frame, and the diagnosis
when present.
"""
from __future__ import annotations

import base64
import html
import io
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from . import _api, _vic
from ._cli import parser
from ._files import give_default_mode
from ._error import Error, Status

AXES = ("x", "y", "z")


def _figure(width: float = 9.0, height: float = 3.2):
    try:
        from matplotlib.figure import Figure  # the Agg canvas: no display, no pyplot state
    except ImportError:
        raise Error(Status.NOT_IMPLEMENTED, "vic report needs matplotlib: pip install 'vic[report]'") from None
    return Figure(figsize=(width, height), dpi=100, layout="constrained")


def _png(figure) -> str:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _img(figure, alt: str) -> str:
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{_png(figure)}">'


def _number(value: Any, digits: int = 6) -> str:
    if value is None:
        return "&mdash;"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return html.escape(f"{value:.{digits}g}")
    return html.escape(str(value))


def _matrix(rows: List[List[float]]) -> str:
    body = "".join("<tr>" + "".join(f"<td>{_number(v)}</td>" for v in row) + "</tr>" for row in rows)
    return f'<table class="matrix">{body}</table>'


def _vector(values: List[float], scale: float = 1.0) -> str:
    return ", ".join(_number(v * scale, 4) for v in values)


def summary_html(result: Dict[str, Any]) -> str:
    """The summary table of a result object (the `vic calibrate --json` object)."""
    rows = [("backend", _number(result.get("backend"))), ("IMU model", _number(result.get("imu_model"))),
            ("converged", _number(result.get("converged"))), ("iterations", _number(result.get("iterations"))),
            ("runtime", _number(result.get("runtime_s"), 3) + " s")]
    for camera in result.get("cameras", []):
        T = np.asarray(camera["T_cam_imu"], dtype=float)
        p_imu_cam = -T[:3, :3].T @ T[:3, 3]  # conventions: p_imu_cam = -R_cam_imu^T t_cam_imu
        name = html.escape(camera.get("name", "cam"))
        rows += [
            (f"{name}: T_cam_imu", _matrix(T.tolist())),
            (f"{name}: p_imu_cam (mm)", _vector(p_imu_cam.tolist(), 1e3)),
            (f"{name}: &sigma; translation (mm)", _vector(camera["sigma_translation_m"], 1e3)),
            (f"{name}: &sigma; rotation (mrad)", _vector(camera["sigma_rotation_rad"], 1e3)),
            (f"{name}: timeshift_cam_imu (ms)",
             f'{_number(camera["timeshift_cam_imu"] * 1e3, 5)} &plusmn; {_number(camera["sigma_timeshift_s"] * 1e3, 3)}'),
            (f"{name}: line delay (s/row)", _number(camera.get("line_delay"))),
        ]
    imu = result.get("imu", {})
    for key, label in (("gyro_scale_misalignment", "S_g"), ("gyro_g_sensitivity", "T_g"),
                       ("accel_scale_misalignment", "S_a")):
        if key in imu:
            rows.append((f"{label} ({key})", _matrix(imu[key])))
    for key, label, unit in (("gyro_bias", "gyro bias", "rad/s"), ("accel_bias", "accel bias", "m/s&sup2;")):
        if key in imu:
            rows.append((f"{label} ({unit})", _vector(imu[key])))
    if "gravity_target" in result:
        rows.append(("gravity in the target frame (m/s&sup2;)", _vector(result["gravity_target"])))
    for key, value in result.get("residuals", {}).items():
        if isinstance(value, (int, float)) or value is None:
            rows.append((html.escape(key), _number(value)))
    for gate in result.get("gates", []):
        verdict = "passed" if gate.get("passed") else "FAILED"
        rows.append((f"gate {html.escape(gate['name'])}",
                     f"{_number(gate.get('actual'))} vs {_number(gate.get('limit'))}: {verdict}"))
    body = "".join(f"<tr><th>{label}</th><td>{value}</td></tr>" for label, value in rows)
    return f'<table class="summary">{body}</table>'


def imu_html(t_ns: np.ndarray, gyro: np.ndarray, accel: np.ndarray) -> str:
    """Angular rate and specific force over time, and the excitation of each axis."""
    if len(t_ns) == 0:
        return "<p>The dataset has no IMU samples.</p>"
    t = (t_ns - t_ns[0]) * 1e-9
    figure = _figure(9.0, 5.0)
    rate, force = figure.subplots(2, 1, sharex=True)
    for axis in range(3):
        rate.plot(t, gyro[:, axis], lw=0.7, label=f"w_{AXES[axis]}")
        force.plot(t, accel[:, axis], lw=0.7, label=f"a_{AXES[axis]}")
    rate.set_ylabel("angular rate (rad/s)")
    force.set_ylabel("specific force (m/s²)")
    force.set_xlabel("time (s)")
    rate.legend(loc="upper right", ncol=3)
    force.legend(loc="upper right", ncol=3)

    # Excitation: the spread of each axis' signal, which is what determines the parameters acting on it.
    rate_rms = np.sqrt(np.mean(gyro ** 2, axis=0))
    force_std = np.std(accel, axis=0)
    bars = _figure(9.0, 2.8)
    left, right = bars.subplots(1, 2)
    left.bar(AXES, rate_rms, color=["C0", "C1", "C2"])
    left.set_title("RMS angular rate per axis (rad/s)")
    right.bar(AXES, force_std, color=["C0", "C1", "C2"])
    right.set_title("std of specific force per axis (m/s²)")
    rows = "".join(f"<tr><th>{a}</th><td>{_number(r, 3)}</td><td>{_number(s, 3)}</td>"
                   f"<td>{_number(np.max(np.abs(gyro[:, i])), 3)}</td></tr>"
                   for i, (a, r, s) in enumerate(zip(AXES, rate_rms, force_std)))
    table = ('<table class="summary"><tr><th>axis</th><th>RMS rate (rad/s)</th><th>std force (m/s&sup2;)</th>'
             f"<th>max |rate| (rad/s)</th></tr>{rows}</table>")
    return _img(figure, "angular rate and specific force") + _img(bars, "excitation per axis") + table


def frames_html(dataset: Any, camera: int) -> str:
    """The target observations of one camera: corners per frame over time, corners over the image."""
    info = dataset.camera(camera)
    frames = dataset.frames(camera)
    if not frames:
        return f"<p>{html.escape(info['name'])}: no frames with target observations.</p>"
    t0 = frames[0][0]
    t = np.array([(frame[0] - t0) * 1e-9 for frame in frames])
    counts = np.array([len(frame[1]) for frame in frames])
    uv = np.concatenate([frame[2] for frame in frames])
    figure = _figure(9.0, 3.6)
    over_time, over_image = figure.subplots(1, 2, width_ratios=[1.3, 1.0])
    over_time.plot(t, counts, ".", ms=3)
    over_time.set_xlabel("time (s)")
    over_time.set_ylabel("target points per frame")
    over_image.hexbin(uv[:, 0], uv[:, 1], gridsize=30, extent=(0, info["width"], 0, info["height"]),
                      cmap="viridis", mincnt=1)
    over_image.set_xlim(0, info["width"])
    over_image.set_ylim(info["height"], 0)  # v down, as the image
    over_image.set_aspect("equal")
    over_image.set_title("observations over the image (px)")
    return (_img(figure, f"{info['name']} observations") +
            f"<p>{html.escape(info['name'])} ({html.escape(info['model'])}, {info['width']}x{info['height']}): "
            f"{len(frames)} frames, {len(uv)} corners.</p>")


def residuals_html(corners: Dict[str, np.ndarray], pixel_sigma_px: float, width: int, height: int) -> str:
    """The reprojection errors at the estimate: their norm over time and their vectors over the image."""
    t = (corners["stamp_ns"] - corners["stamp_ns"][0]) * 1e-9
    error_px = corners["residual"] * pixel_sigma_px
    norm_px = np.linalg.norm(error_px, axis=1)
    figure = _figure(9.0, 3.6)
    over_time, over_image = figure.subplots(1, 2, width_ratios=[1.3, 1.0])
    over_time.plot(t, norm_px, ".", ms=1, alpha=0.4)
    over_time.set_xlabel("time (s)")
    over_time.set_ylabel("reprojection error (px)")
    # Every corner's error vector, magnified so that the largest spans ~5 % of the image.
    scale = 0.05 * max(width, height) / max(float(norm_px.max()), 1e-12)
    over_image.quiver(corners["uv"][:, 0], corners["uv"][:, 1], error_px[:, 0], error_px[:, 1], norm_px,
                      angles="xy", scale_units="xy", scale=1.0 / scale, width=0.002, cmap="viridis")
    over_image.set_xlim(0, width)
    over_image.set_ylim(height, 0)  # v down, as the image
    over_image.set_aspect("equal")
    over_image.set_title(f"error vectors over the image (x{scale:.0f})")
    rms_px = float(np.sqrt(np.mean(error_px ** 2)))
    return (_img(figure, "reprojection errors") +
            f"<p>{len(norm_px)} corners: reprojection RMS {_number(rms_px, 4)} px per axis, mean error norm "
            f"{_number(float(norm_px.mean()), 4)} px, largest {_number(float(norm_px.max()), 4)} px.</p>")


def residual_histogram_html(corners: Dict[str, np.ndarray]) -> str:
    """The normalised residuals (both axes, in pixel sigmas) against the N(0, 1) density (Hol 2010
    Fig. 7): a correct noise model makes them standard normal."""
    r = corners["residual"].ravel()
    figure = _figure(6.0, 3.4)
    axes = figure.subplots()
    limit = max(4.0, float(np.ceil(np.abs(r).max())))
    axes.hist(r, bins=np.linspace(-limit, limit, 81), density=True, alpha=0.7, label="normalised residuals")
    x = np.linspace(-limit, limit, 400)
    axes.plot(x, np.exp(-0.5 * x * x) / np.sqrt(2.0 * np.pi), "k-", lw=1.2, label="N(0, 1)")
    axes.set_xlabel("residual / pixel sigma")
    axes.set_ylabel("density")
    axes.legend(loc="upper right")
    return (_img(figure, "normalised residual histogram") +
            f"<p>{r.size} normalised residuals: mean {_number(float(r.mean()), 3)}, variance "
            f"{_number(float(r.var()), 4)} (1 for a correct noise model).</p>")


def trajectory_html(frames: Dict[str, np.ndarray]) -> str:
    """The estimated IMU positions in the target frame, p_T_B = R_W_T^T p_W_B, in three views."""
    p_T_B = frames["p_W_B"] @ frames["R_W_T"]  # rows: (R_W_T^T p_W_B)^T
    figure = _figure(9.0, 3.2)
    for axes, (i, j) in zip(figure.subplots(1, 3), ((0, 1), (0, 2), (1, 2))):
        axes.plot(p_T_B[:, i], p_T_B[:, j], "-", lw=0.8)
        axes.plot(p_T_B[:1, i], p_T_B[:1, j], "o", ms=4, label="start")
        axes.set_xlabel(f"{AXES[i]}_T (m)")
        axes.set_ylabel(f"{AXES[j]}_T (m)")
        axes.set_aspect("equal", adjustable="datalim")
    span = p_T_B.max(axis=0) - p_T_B.min(axis=0)
    return (_img(figure, "estimated trajectory") +
            f"<p>{len(p_T_B)} frame states; extent {_vector(list(span))} m (x, y, z of the target frame).</p>")


def details_html(details: Dict[str, Any], pixel_sigma_px: float, width: int, height: int) -> List[str]:
    """The three sections of the residual details (calibrate(..., keep_residual_details=True))."""
    corners, frames = details["corners"], details["frames"]
    if len(corners["residual"]) == 0:
        return ["<h2>Reprojection errors</h2>", "<p>No corners in the solve.</p>"]
    return ["<h2>Reprojection errors</h2>", residuals_html(corners, pixel_sigma_px, width, height),
            "<h2>Normalised residuals</h2>", residual_histogram_html(corners),
            "<h2>Estimated trajectory</h2>", trajectory_html(frames)]


def diagnosis_html(diagnosis: Optional[Dict[str, Any]], note: str) -> str:
    if diagnosis is None:
        return f"<p>{html.escape(note)}</p>"
    rows = "".join(f"<tr><td>{html.escape(e['name'])}</td><td>{_number(e.get('statistic'))}</td>"
                   f"<td>{_number(e.get('dof'))}</td><td>{_number(e.get('p_value'))}</td>"
                   f"<td>{_number(e.get('estimate'))}</td></tr>" for e in diagnosis.get("effects", []))
    head = (f"<p>base model {html.escape(str(diagnosis.get('base_model')))}: "
            f"{'consistent' if diagnosis.get('consistent') else 'not consistent'}; cause "
            f"{html.escape(str(diagnosis.get('cause')))}; extended model "
            f"{html.escape(str(diagnosis.get('extended_model')))}.</p>")
    gain = diagnosis.get("gain") or {}
    gain_text = "".join(f"<tr><th>{html.escape(key)}</th><td>{_number(value)}</td></tr>"
                        for key, value in gain.items())
    return head + ('<table class="summary"><tr><th>effect</th><th>statistic</th><th>dof</th><th>p</th>'
                   f"<th>estimate</th></tr>{rows}</table>"
                   + (f'<p>Gain on the held-out data:</p><table class="summary">{gain_text}</table>'
                      if gain_text else ""))


STYLE = """body{font-family:sans-serif;margin:2em;max-width:60em;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:2em}
table.summary{border-collapse:collapse}table.summary th,table.summary td{border:1px solid #ddd;
padding:.25em .6em;text-align:left;vertical-align:top}table.matrix td{border:none;padding:0 .5em;
text-align:right;font-family:monospace}img{max-width:100%;display:block;margin:.5em 0}"""


def build_report(result: Dict[str, Any], dataset: Any = None, diagnosis: Optional[Dict[str, Any]] = None,
                 title: str = "vic calibration report", diagnosis_note: str = "No diagnosis was run.",
                 details: Optional[Dict[str, Any]] = None) -> str:
    """The report's HTML text: result is the `vic calibrate --json` object, dataset a vic.Dataset,
    details {"corners": Result.corner_residuals(), "frames": Result.frame_states()} of camera 0
    (with a dataset)."""
    parts = [f"<h1>{html.escape(title)}</h1>", "<h2>Summary</h2>", summary_html(result)]
    if dataset is not None:
        t_ns, gyro, accel = dataset.imu()
        parts += ["<h2>Angular rate, specific force and excitation</h2>", imu_html(t_ns, gyro, accel)]
        parts.append("<h2>Target observations</h2>")
        parts += [frames_html(dataset, camera) for camera in range(dataset.camera_count)]
        if details is not None:
            info = dataset.camera(0)
            parts += details_html(details, float(result["residuals"]["pixel_sigma_px"]), info["width"],
                                  info["height"])
        else:
            parts.append("<p>No residual details (the report was made from a result file): the reprojection "
                         "errors, the residual histogram and the trajectory are left out.</p>")
    else:
        parts.append("<p>No dataset given (--dataset DIR): the data plots are left out.</p>")
    parts += ["<h2>Diagnosis</h2>", diagnosis_html(diagnosis, diagnosis_note)]
    return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>\n"
            + "\n".join(parts) + "\n</body></html>\n")


def write_atomically(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as f:
            f.write(text)
        give_default_mode(temporary)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def main(argv: List[str]) -> int:
    p = parser("report", "Write a self-contained HTML report of a calibration.")
    p.add_argument("source", metavar="RESULT_OR_DATASET", help="result JSON file or dataset folder")
    p.add_argument("--out", default="report.html", help="HTML file to write (default report.html)")
    p.add_argument("--dataset", help="dataset folder of a result JSON, for the data plots")
    p.add_argument("--backend", default="batch-ml", help="when calibrating a dataset folder")
    p.add_argument("--imu-model", default="calibrated", help="when calibrating a dataset folder")
    p.add_argument("--no-timeshift", action="store_true", help="when calibrating a dataset folder")
    args = p.parse_args(argv)

    source = Path(args.source)
    diagnosis, note = None, "No diagnosis: the report was made from a result file."
    details = None
    if source.is_dir():
        print(f"loading {source}", file=sys.stderr)
        dataset = _api.load_dataset(source)
        print(f"calibrating with {args.backend} ({args.imu_model})", file=sys.stderr)
        calibration = _api.calibrate(dataset, args.backend, args.imu_model, not args.no_timeshift,
                                     keep_residual_details=args.backend == "batch-ml")
        result = calibration.to_dict()
        if args.backend == "batch-ml":
            details = {"corners": calibration.corner_residuals(), "frames": calibration.frame_states()}
        print("diagnosing", file=sys.stderr)
        try:
            diagnosis = _api.diagnose(dataset)
        except Error as e:  # the report still shows the calibration
            note = f"No diagnosis ({_vic.status_string(int(e.status))}): {e.message}"
    elif source.is_file():
        try:
            result = json.loads(source.read_text(encoding="utf-8"))
        except (OSError, ValueError) as e:
            raise Error(Status.BAD_INPUT, f"{source}: not a result JSON ({e})") from None
        dataset = _api.load_dataset(args.dataset) if args.dataset else None
    else:
        raise Error(Status.BAD_INPUT, f"{source}: no such result file or dataset folder")
    text = build_report(result, dataset, diagnosis, title=f"vic calibration report: {source.name}",
                        diagnosis_note=note, details=details)
    write_atomically(Path(args.out), text)
    print(f"wrote {args.out}", file=sys.stderr)
    return 0
