"""`vic import-bag BAG OUT_DIR --imu-topic T --image-topic T [...]`: a ROS 1 (.bag) or ROS 2 (folder)
bag of sensor_msgs/Imu and sensor_msgs/Image or CompressedImage into a dataset folder (EuRoC layout),
with the rosbags package: no ROS installation.

Stamps are the messages' header stamps (--bag-time: the bag's receive times). Raw images are written
as PNG (mono8, mono16, rgb8, bgr8, rgba8, bgra8; colour converted to grey), compressed images as the
bytes they carry (PNG or JPEG). The yaml files (--camchain, --imu, --target) are copied when given.
"""
from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from ._cli import parser
from ._files import give_default_mode
from ._error import Error, Status

IMU_HEADER = ("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
              "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]")
CAMERA_HEADER = "#timestamp [ns],filename"
IMU_TYPE = "sensor_msgs/msg/Imu"
IMAGE_TYPES = ("sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage")
PROGRESS_EVERY = 500


def _rosbags():
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise Error(Status.NOT_IMPLEMENTED,
                    "import-bag needs the rosbags package: pip install 'vic[bag]'") from None
    return AnyReader, get_typestore(Stores.ROS2_HUMBLE)


def _stamp_ns(msg: Any) -> int:
    stamp = msg.header.stamp
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _grey_image(msg: Any, where: str) -> np.ndarray:
    """The grey image of a sensor_msgs/Image (uint8, or uint16 for 16-bit encodings)."""
    encoding = msg.encoding.lower()
    channels = {"mono8": 1, "8uc1": 1, "mono16": 1, "16uc1": 1,
                "rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4}.get(encoding)
    if channels is None:
        raise Error(Status.BAD_INPUT, f"{where}: image encoding '{msg.encoding}' is not supported "
                                      "(mono8, mono16, rgb8, bgr8, rgba8, bgra8)")
    depth = 2 if encoding in ("mono16", "16uc1") else 1
    height, width, step = int(msg.height), int(msg.width), int(msg.step)
    data = np.asarray(msg.data, dtype=np.uint8)
    if step < width * channels * depth or data.size < step * height:
        raise Error(Status.BAD_INPUT, f"{where}: image data ({data.size} bytes, step {step}) too small "
                                      f"for {width}x{height} {msg.encoding}")
    rows = data[:step * height].reshape(height, step)[:, :width * channels * depth]
    if depth == 2:
        dtype = ">u2" if msg.is_bigendian else "<u2"
        return rows.copy().view(dtype).reshape(height, width).astype(np.uint16)
    pixels = rows.reshape(height, width, channels)
    if channels == 1:
        return pixels[:, :, 0].copy()
    rgb = pixels[:, :, :3] if encoding.startswith("rgb") else pixels[:, :, 2::-1]
    # ITU-R BT.601 luma, as OpenCV's cvtColor and Pillow's convert("L") weigh it.
    grey = rgb.astype(np.float64) @ np.array([0.299, 0.587, 0.114])
    return np.clip(np.rint(grey), 0, 255).astype(np.uint8)


def _write_png(path: Path, image: np.ndarray) -> None:
    try:
        from PIL import Image
    except ImportError:
        raise Error(Status.NOT_IMPLEMENTED, "import-bag needs Pillow for raw images: pip install 'vic[bag]'") from None
    Image.fromarray(image).save(path, format="PNG")


def _compressed_suffix(data: bytes, where: str) -> str:
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return ".png"
    if data[:3] == b"\xff\xd8\xff":
        return ".jpg"
    raise Error(Status.BAD_INPUT, f"{where}: compressed image is neither PNG nor JPEG")


def _strictly_increasing(rows: List[Tuple[int, Any]], what: str) -> List[Tuple[int, Any]]:
    """Sorted by stamp; exact duplicate stamps dropped (with a note on stderr)."""
    rows.sort(key=lambda row: row[0])
    kept = [row for i, row in enumerate(rows) if i == 0 or row[0] != rows[i - 1][0]]
    if len(kept) < len(rows):
        print(f"vic: import-bag: {what}: dropped {len(rows) - len(kept)} messages with repeated stamps",
              file=sys.stderr)
    return kept


def _write_text(path: Path, lines: Sequence[str]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def import_bag(bag: os.PathLike, out_dir: os.PathLike, imu_topic: str, image_topics: Sequence[str],
               camchain: Optional[os.PathLike] = None, imu_yaml: Optional[os.PathLike] = None,
               target: Optional[os.PathLike] = None, bag_time: bool = False,
               progress: bool = True) -> Dict[str, int]:
    """Converts the bag into the dataset folder out_dir (new, or an empty folder); returns
    {"imu": samples, "cam0": images, ...}. The folder appears whole or not at all."""
    bag_path, out_path = Path(bag), Path(out_dir)
    if not bag_path.exists():
        raise Error(Status.BAD_INPUT, f"{bag_path}: no such bag")
    if out_path.exists() and (not out_path.is_dir() or any(out_path.iterdir())):
        raise Error(Status.BAD_INPUT, f"{out_path}: exists and is not an empty folder; choose a new one")
    for yaml_file in (camchain, imu_yaml, target):
        if yaml_file is not None and not Path(yaml_file).is_file():
            raise Error(Status.BAD_INPUT, f"{yaml_file}: no such file")
    if not image_topics:
        raise Error(Status.INVALID_ARGUMENT, "import-bag: give at least one --image-topic")
    AnyReader, default_typestore = _rosbags()

    out_path.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_path.name}.", dir=out_path.parent))
    counts: Dict[str, int] = {}
    try:
        try:
            reader_context = AnyReader([bag_path], default_typestore=default_typestore)
            reader = reader_context.__enter__()
        except Exception as e:  # rosbags raises its own error types for unreadable bags
            raise Error(Status.BAD_INPUT, f"{bag_path}: not a readable ROS bag: {e}") from None
        try:
            counts = _convert(reader, bag_path, staging, imu_topic, list(image_topics), bag_time, progress)
        finally:
            reader_context.__exit__(None, None, None)
        for source, name in ((camchain, "camchain.yaml"), (imu_yaml, "imu.yaml"), (target, "target.yaml")):
            if source is not None:
                shutil.copyfile(source, staging / name)
        if out_path.exists():
            out_path.rmdir()  # empty, checked above
        give_default_mode(staging, directory=True)
        os.replace(staging, out_path)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
    return counts


def _convert(reader: Any, bag_path: Path, staging: Path, imu_topic: str, image_topics: List[str],
             bag_time: bool, progress: bool) -> Dict[str, int]:
    topics = {c.topic: c.msgtype for c in reader.connections}
    known = ", ".join(f"{t} ({m})" for t, m in sorted(topics.items())) or "none"
    for topic, types in [(imu_topic, (IMU_TYPE,))] + [(t, IMAGE_TYPES) for t in image_topics]:
        if topic not in topics:
            raise Error(Status.BAD_INPUT, f"{bag_path}: no topic {topic} (topics: {known})")
        if topics[topic] not in types:
            raise Error(Status.BAD_INPUT, f"{bag_path}: topic {topic} is {topics[topic]}, not {' or '.join(types)}")

    wanted = [c for c in reader.connections if c.topic == imu_topic or c.topic in image_topics]
    imu_rows: List[Tuple[int, Any]] = []
    image_rows: Dict[str, List[Tuple[int, Any]]] = {topic: [] for topic in image_topics}
    seen = 0
    for connection, bag_stamp, raw in reader.messages(connections=wanted):
        msg = reader.deserialize(raw, connection.msgtype)
        stamp = int(bag_stamp) if bag_time else _stamp_ns(msg)
        if connection.topic == imu_topic:
            w, a = msg.angular_velocity, msg.linear_acceleration
            imu_rows.append((stamp, (w.x, w.y, w.z, a.x, a.y, a.z)))
        else:
            camera = image_topics.index(connection.topic)
            where = f"{bag_path}: {connection.topic} at {stamp} ns"
            folder = staging / "mav0" / f"cam{camera}" / "data"
            folder.mkdir(parents=True, exist_ok=True)
            if connection.msgtype.endswith("CompressedImage"):
                data = bytes(msg.data)
                name = f"{stamp}{_compressed_suffix(data, where)}"
                (folder / name).write_bytes(data)
            else:
                name = f"{stamp}.png"
                _write_png(folder / name, _grey_image(msg, where))
            image_rows[connection.topic].append((stamp, name))
            seen += 1
            if progress and seen % PROGRESS_EVERY == 0:
                print(f"vic: import-bag: {seen} images", file=sys.stderr, flush=True)

    if not imu_rows:
        raise Error(Status.BAD_INPUT, f"{bag_path}: no messages on {imu_topic}")
    counts = {}
    imu_rows = _strictly_increasing(imu_rows, imu_topic)
    _write_text(staging / "mav0" / "imu0" / "data.csv",
                [IMU_HEADER] + [",".join([str(t)] + [repr(float(v)) for v in values]) for t, values in imu_rows])
    counts["imu"] = len(imu_rows)
    for camera, topic in enumerate(image_topics):
        rows = image_rows[topic]
        if not rows:
            raise Error(Status.BAD_INPUT, f"{bag_path}: no messages on {topic}")
        rows = _strictly_increasing(rows, topic)
        _write_text(staging / "mav0" / f"cam{camera}" / "data.csv",
                    [CAMERA_HEADER] + [f"{t},{name}" for t, name in rows])
        counts[f"cam{camera}"] = len(rows)
    if progress:
        summary = ", ".join(f"{key}: {value}" for key, value in counts.items())
        print(f"vic: import-bag: {summary}", file=sys.stderr, flush=True)
    return counts


def main(argv: List[str]) -> int:
    p = parser("import-bag", "Convert a ROS 1 (.bag) or ROS 2 (folder) bag of sensor_msgs/Imu and "
                             "Image/CompressedImage into a dataset folder (EuRoC layout).")
    p.add_argument("bag", metavar="BAG", help="ROS 1 .bag file or ROS 2 bag folder")
    p.add_argument("out_dir", metavar="OUT_DIR", help="dataset folder to create")
    p.add_argument("--imu-topic", required=True, help="sensor_msgs/Imu topic")
    p.add_argument("--image-topic", action="append", required=True, dest="image_topics",
                   help="Image or CompressedImage topic; repeat for cam1, cam2, ...")
    p.add_argument("--camchain", help="Kalibr camchain.yaml to copy into the dataset")
    p.add_argument("--imu", dest="imu_yaml", help="Kalibr imu.yaml to copy into the dataset")
    p.add_argument("--target", help="Kalibr target.yaml to copy into the dataset")
    p.add_argument("--bag-time", action="store_true", help="stamp samples with the bag's receive time, "
                                                           "not the message header's")
    args = p.parse_args(argv)
    counts = import_bag(args.bag, args.out_dir, args.imu_topic, args.image_topics, args.camchain,
                        args.imu_yaml, args.target, args.bag_time)
    print(f"wrote {args.out_dir}: " + ", ".join(f"{key} {value}" for key, value in counts.items()))
    return 0
