"""vic import-bag: bags written (with rosbags) from a simulated dataset with images, imported back."""
import os
import stat
from types import SimpleNamespace

import numpy as np
import pytest

import vic
from vic import bag as vic_bag
from conftest import run_vic

rosbags = pytest.importorskip("rosbags")
PIL_Image = pytest.importorskip("PIL.Image")
from rosbags.rosbag1 import Writer as Writer1  # noqa: E402
from rosbags.rosbag2 import Writer as Writer2  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402

IMU_TOPIC, IMAGE_TOPIC = "/imu0", "/cam0/image_raw"


@pytest.fixture(scope="module")
def source(tmp_path_factory):
    """A short simulated dataset with rendered images."""
    folder = tmp_path_factory.mktemp("bag") / "source"
    vic.simulate(folder, {"seed": 5, "duration_s": 2, "camera_rate_hz": 10, "images": True})
    return folder


def read_imu(folder):
    stamps = np.loadtxt(folder / "mav0/imu0/data.csv", delimiter=",", comments="#", dtype=np.int64, usecols=0)
    values = np.loadtxt(folder / "mav0/imu0/data.csv", delimiter=",", comments="#", usecols=range(1, 7))
    return stamps, values


def read_frames(folder):
    rows = [line.split(",") for line in (folder / "mav0/cam0/data.csv").read_text().splitlines()
            if line and not line.startswith("#")]
    return [(int(t), folder / "mav0/cam0/data" / name.strip()) for t, name in rows]


def stamp(typestore, t_ns, ros1):
    Time = typestore.types["builtin_interfaces/msg/Time"]
    Header = typestore.types["std_msgs/msg/Header"]
    time = Time(sec=int(t_ns // 1_000_000_000), nanosec=int(t_ns % 1_000_000_000))
    return Header(seq=0, stamp=time, frame_id="s") if ros1 else Header(stamp=time, frame_id="s")


def write_bag(path, folder, ros1, compressed):
    """Writes the dataset's IMU samples and images as sensor_msgs into a ROS 1 or ROS 2 bag."""
    typestore = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    serialize = typestore.serialize_ros1 if ros1 else typestore.serialize_cdr
    T = typestore.types
    imu_type = "sensor_msgs/msg/Imu"
    image_type = "sensor_msgs/msg/CompressedImage" if compressed else "sensor_msgs/msg/Image"
    writer = Writer1(path) if ros1 else Writer2(path, version=9)
    with writer:
        imu_connection = writer.add_connection(IMU_TOPIC, imu_type, typestore=typestore)
        image_connection = writer.add_connection(IMAGE_TOPIC, image_type, typestore=typestore)
        stamps, values = read_imu(folder)
        for t_ns, row in zip(stamps, values):
            msg = T[imu_type](
                header=stamp(typestore, t_ns, ros1),
                orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
                orientation_covariance=np.zeros(9), angular_velocity=T["geometry_msgs/msg/Vector3"](*row[:3]),
                angular_velocity_covariance=np.zeros(9),
                linear_acceleration=T["geometry_msgs/msg/Vector3"](*row[3:]),
                linear_acceleration_covariance=np.zeros(9))
            writer.write(imu_connection, int(t_ns) + 1000, serialize(msg, imu_type))  # receive time != stamp
        for t_ns, image_path in read_frames(folder):
            if compressed:
                msg = T[image_type](header=stamp(typestore, t_ns, ros1), format="png",
                                    data=np.frombuffer(image_path.read_bytes(), dtype=np.uint8))
            else:
                pixels = np.asarray(PIL_Image.open(image_path))
                msg = T[image_type](header=stamp(typestore, t_ns, ros1), height=pixels.shape[0],
                                    width=pixels.shape[1], encoding="mono8", is_bigendian=0,
                                    step=pixels.shape[1], data=pixels.reshape(-1).copy())
            writer.write(image_connection, int(t_ns) + 2000, serialize(msg, image_type))


@pytest.mark.parametrize("ros1,compressed", [(True, False), (False, False), (False, True), (True, True)],
                         ids=["ros1-image", "ros2-image", "ros2-compressed", "ros1-compressed"])
def test_bag_round_trip(source, tmp_path, ros1, compressed):
    bag_path = tmp_path / ("data.bag" if ros1 else "data_ros2")
    write_bag(bag_path, source, ros1, compressed)
    out = tmp_path / "imported"
    proc = run_vic("import-bag", bag_path, out, "--imu-topic", IMU_TOPIC, "--image-topic", IMAGE_TOPIC,
                   "--camchain", source / "camchain.yaml", "--imu", source / "imu.yaml",
                   "--target", source / "target.yaml", check_code=0)
    assert "imu" in proc.stdout

    stamps, values = read_imu(source)
    got_stamps, got_values = read_imu(out)
    np.testing.assert_array_equal(got_stamps, stamps)
    np.testing.assert_array_equal(got_values, values)  # float64 written to round-trip exactly
    frames, got_frames = read_frames(source), read_frames(out)
    assert [t for t, _ in got_frames] == [t for t, _ in frames]
    for (_, original), (_, imported) in zip(frames, got_frames):
        if compressed:
            assert imported.read_bytes() == original.read_bytes()
        else:
            np.testing.assert_array_equal(np.asarray(PIL_Image.open(imported)), np.asarray(PIL_Image.open(original)))
    for name in ("camchain.yaml", "imu.yaml", "target.yaml"):
        assert (out / name).read_text() == (source / name).read_text()

    dataset = vic.load_dataset(out)
    assert dataset.imu_count == len(stamps)
    if not ros1 and not compressed:  # the imported images detect as the originals do
        counts = vic.detect(dataset, redetect=True)
        original = vic.load_dataset(source)
        assert counts == vic.detect(original, redetect=True) and counts["frames"] > 0
        assert [f[0] for f in dataset.frames(0)] == [f[0] for f in original.frames(0)]


def test_bag_time_stamps_with_the_receive_time(source, tmp_path):
    bag_path = tmp_path / "data_ros2"
    write_bag(bag_path, source, ros1=False, compressed=True)
    vic_bag.import_bag(bag_path, tmp_path / "out", IMU_TOPIC, [IMAGE_TOPIC], bag_time=True, progress=False)
    stamps, _ = read_imu(source)
    np.testing.assert_array_equal(read_imu(tmp_path / "out")[0], stamps + 1000)
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((tmp_path / "out").stat().st_mode) == 0o777 & ~umask  # as mkdir(), not mkdtemp's 0700


def test_import_errors_name_the_problem(source, tmp_path):
    bag_path = tmp_path / "data.bag"
    write_bag(bag_path, source, ros1=True, compressed=True)
    proc = run_vic("import-bag", bag_path, tmp_path / "a", "--imu-topic", "/nope", "--image-topic", IMAGE_TOPIC,
                   check_code=2)
    assert "/nope" in proc.stderr and IMU_TOPIC in proc.stderr and not (tmp_path / "a").exists()
    proc = run_vic("import-bag", bag_path, tmp_path / "b", "--imu-topic", IMAGE_TOPIC, "--image-topic", IMAGE_TOPIC,
                   check_code=2)
    assert "sensor_msgs/msg/Imu" in proc.stderr
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "keep.txt").write_text("mine")
    run_vic("import-bag", bag_path, tmp_path / "full", "--imu-topic", IMU_TOPIC, "--image-topic", IMAGE_TOPIC,
            check_code=2)
    assert (tmp_path / "full" / "keep.txt").read_text() == "mine"
    run_vic("import-bag", tmp_path / "missing.bag", tmp_path / "c", "--imu-topic", IMU_TOPIC,
            "--image-topic", IMAGE_TOPIC, check_code=2)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.bag", "full"]  # no staging left behind


def test_colour_and_16_bit_images_become_grey():
    grey = (np.arange(12 * 5, dtype=np.uint16).reshape(5, 12) * 4).astype(np.uint8)
    bgr = np.repeat(grey[:, :, None], 3, axis=2)
    msg = SimpleNamespace(encoding="bgr8", height=5, width=12, step=12 * 3 + 4, is_bigendian=0,
                          data=np.pad(bgr.reshape(5, -1), ((0, 0), (0, 4))).reshape(-1))
    np.testing.assert_array_equal(vic_bag._grey_image(msg, "test"), grey)
    wide = grey.astype(np.uint16) * 257
    msg16 = SimpleNamespace(encoding="mono16", height=5, width=12, step=24, is_bigendian=1,
                            data=np.frombuffer(wide.astype(">u2").tobytes(), dtype=np.uint8))
    np.testing.assert_array_equal(vic_bag._grey_image(msg16, "test"), wide)
    with pytest.raises(vic.Error):
        vic_bag._grey_image(SimpleNamespace(encoding="bayer_rggb8", height=1, width=1, step=1, is_bigendian=0,
                                            data=np.zeros(1, np.uint8)), "test")
