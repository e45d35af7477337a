#include "io/euroc.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "common/error.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/kalibr_yaml.hpp"
#include "io/number_format.hpp"

namespace vic {
namespace {

namespace fs = std::filesystem;

constexpr const char* kImuHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
constexpr const char* kImagesHeader = "#timestamp [ns],filename\n";
constexpr const char* kCornersHeader = "#timestamp [ns],point_id,u [px],v [px],x [m],y [m],z [m]\n";

// No MEMS gyroscope measures beyond +-2000 deg/s = 34.9 rad/s; a larger reading is in deg/s.
constexpr double kMaxGyroRadPerS = 35.0;
// corners.csv stores target positions in metres, often rounded to micrometres (EuRoC: 6 decimals).
constexpr double kTargetPositionTolerance = 1e-5;
// How far (px) a corner may lie beyond the edge of the image (in_image's box) before it is rejected.
constexpr double kImageMargin = 0.5;

std::string path_in(const fs::path& folder, const char* a, const std::string& b = "", const char* c = "") {
  fs::path path = folder / a;
  if (!b.empty()) path /= b;
  if (*c != '\0') path /= c;
  return path.string();
}

std::string point_text(const Eigen::Vector3d& p) {
  return "(" + format_double(p.x()) + ", " + format_double(p.y()) + ", " + format_double(p.z()) + ")";
}

// The Kalibr file to read: the override if given (it must exist), else the folder's own file
// (empty when it is absent and `optional`).
std::string choose_file(const fs::path& root, const char* name, const std::string& override_path,
                        bool optional) {
  if (!override_path.empty()) return override_path;
  const std::string path = (root / name).string();
  std::error_code ec;
  if (optional && !fs::exists(path, ec)) return {};
  return path;
}

// The rules a sample or an observation must satisfy, shared by reading and writing (so that
// whatever write_dataset writes loads back). Each returns the reason it is broken, or "".
std::string gyro_problem(const Eigen::Vector3d& gyro) {
  Eigen::Index axis = 0;
  const double max_rate = gyro.cwiseAbs().maxCoeff(&axis);
  if (max_rate <= kMaxGyroRadPerS) return {};
  return "gyro values look like deg/s; expected rad/s (|w_" + std::string(1, static_cast<char>('x' + axis)) +
         "| = " + format_double(max_rate) + " exceeds any MEMS gyro's range of 35 rad/s)";
}

std::string observation_problem(const Observation& o, const CameraModel& camera, const Target* target) {
  if (o.point_id < 0) return "point id " + std::to_string(o.point_id) + " is negative";
  if (target != nullptr) {
    if (!target->valid_id(o.point_id)) {
      return "point id " + std::to_string(o.point_id) + " is not on the target (its ids are 0.." +
             std::to_string(target->num_points() - 1) + ")";
    }
    const Eigen::Vector3d p_expected = target->point(o.point_id);
    if (!((o.p_T - p_expected).cwiseAbs().maxCoeff() <= kTargetPositionTolerance)) {
      return "point id " + std::to_string(o.point_id) + " has (x, y, z) = " + point_text(o.p_T) +
             " but the target geometry puts it at " + point_text(p_expected);
    }
  }
  const double u_min = -0.5 - kImageMargin, u_max = camera.width() - 0.5 + kImageMargin;
  const double v_min = -0.5 - kImageMargin, v_max = camera.height() - 0.5 + kImageMargin;
  if (!(o.uv.x() >= u_min && o.uv.x() <= u_max && o.uv.y() >= v_min && o.uv.y() <= v_max)) {
    return "corner (u, v) = (" + format_double(o.uv.x()) + ", " + format_double(o.uv.y()) + ") lies outside the " +
           std::to_string(camera.width()) + "x" + std::to_string(camera.height()) + " image";
  }
  return {};
}

// Sorts `ids` (point id, its row) and returns the index of a repeated id's second row, or 0 if
// every id is unique.
size_t find_repeated_id(std::vector<std::pair<int32_t, long>>* ids) {
  std::sort(ids->begin(), ids->end());
  for (size_t i = 1; i < ids->size(); ++i) {
    if ((*ids)[i].first == (*ids)[i - 1].first) return i;
  }
  return 0;
}

// Fails if two observations of the frame share a point id. `ids` pairs each id with its line.
void check_unique_ids(const std::string& path, int64_t t_ns, std::vector<std::pair<int32_t, long>>* ids) {
  if (const size_t i = find_repeated_id(ids); i > 0) {
    throw_bad_input(path, (*ids)[i].second,
                    "point id " + std::to_string((*ids)[i].first) + " appears twice in frame " + std::to_string(t_ns) +
                        " (lines " + std::to_string((*ids)[i - 1].second) + " and " +
                        std::to_string((*ids)[i].second) + ")");
  }
  ids->clear();
}

bool has_image_at(const std::vector<ImageRef>& images, int64_t t_ns) {
  const auto it = std::lower_bound(images.begin(), images.end(), t_ns,
                                   [](const ImageRef& image, int64_t t) { return image.t_ns < t; });
  return it != images.end() && it->t_ns == t_ns;
}

// --- writing ------------------------------------------------------------------------------------

[[noreturn]] void fail_write(const std::string& file, const std::string& reason) {
  throw_bad_input(file, 0, "cannot write the dataset: " + reason);
}

std::string imu_csv(const std::vector<ImuSample>& imu, const std::string& file) {
  std::string out = kImuHeader;
  out.reserve(out.size() + imu.size() * 96);
  for (size_t i = 0; i < imu.size(); ++i) {
    const ImuSample& s = imu[i];
    const std::string at = "at t = " + std::to_string(s.t_ns);
    if (i > 0 && s.t_ns <= imu[i - 1].t_ns) fail_write(file, "IMU stamps not strictly increasing " + at);
    if (!s.gyro.allFinite() || !s.accel.allFinite()) fail_write(file, "non-finite value " + at);
    if (const std::string problem = gyro_problem(s.gyro); !problem.empty()) {
      fail_write(file, "sample " + at + ": " + problem);
    }
    append_int(out, s.t_ns);
    for (int k = 0; k < 3; ++k) {
      out += ',';
      append_double(out, s.gyro[k]);
    }
    for (int k = 0; k < 3; ++k) {
      out += ',';
      append_double(out, s.accel[k]);
    }
    out += '\n';
  }
  return out;
}

std::string images_csv(const std::vector<ImageRef>& images, const std::string& file) {
  std::string out = kImagesHeader;
  for (size_t i = 0; i < images.size(); ++i) {
    const ImageRef& image = images[i];
    if (i > 0 && image.t_ns <= images[i - 1].t_ns) {
      fail_write(file, "image stamps not strictly increasing at t = " + std::to_string(image.t_ns));
    }
    if (image.filename.empty() || image.filename.find_first_of(",\n\r") != std::string::npos) {
      fail_write(file, "image file name '" + image.filename + "' is empty or contains ',' or a line break");
    }
    append_int(out, image.t_ns);
    out += ',';
    out += image.filename;
    out += '\n';
  }
  return out;
}

std::string corners_csv(const CameraStream& stream, const Target* target, const std::string& file) {
  const std::vector<Frame>& frames = stream.frames;
  std::vector<std::pair<int32_t, long>> ids;
  size_t n = 0;
  for (const Frame& frame : frames) n += frame.observations.size();
  std::string out = kCornersHeader;
  out.reserve(out.size() + n * 120);
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& frame = frames[i];
    const std::string frame_name = "frame " + std::to_string(frame.t_ns);
    if (i > 0 && frame.t_ns <= frames[i - 1].t_ns) {
      fail_write(file, "frame stamps not strictly increasing at " + frame_name);
    }
    if (frame.observations.empty()) fail_write(file, frame_name + " has no observation");
    if (!stream.images.empty() && !has_image_at(stream.images, frame.t_ns)) {
      fail_write(file, frame_name + " has no image");
    }
    ids.clear();
    for (const Observation& o : frame.observations) {
      if (!o.uv.allFinite() || !o.p_T.allFinite()) fail_write(file, frame_name + ": non-finite value");
      if (const std::string problem = observation_problem(o, *stream.model, target); !problem.empty()) {
        fail_write(file, frame_name + ": " + problem);
      }
      ids.emplace_back(o.point_id, 0);
      append_int(out, frame.t_ns);
      out += ',';
      append_int(out, o.point_id);
      for (int k = 0; k < 2; ++k) {
        out += ',';
        append_double(out, o.uv[k]);
      }
      for (int k = 0; k < 3; ++k) {
        out += ',';
        append_double(out, o.p_T[k]);
      }
      out += '\n';
    }
    if (const size_t repeat = find_repeated_id(&ids); repeat > 0) {
      fail_write(file, frame_name + ": point id " + std::to_string(ids[repeat].first) + " appears twice");
    }
  }
  return out;
}

}  // namespace

std::vector<ImuSample> load_imu_csv(const std::string& path) {
  CsvReader csv(path);
  std::vector<ImuSample> samples;
  long previous_line = 0;
  while (csv.next_row()) {
    csv.require_fields(7, "timestamp,w_RS_S_x,w_RS_S_y,w_RS_S_z,a_RS_S_x,a_RS_S_y,a_RS_S_z");
    ImuSample s;
    s.t_ns = csv.get_timestamp_ns(0);
    s.gyro = Eigen::Vector3d(csv.get_double(1, "w_RS_S_x"), csv.get_double(2, "w_RS_S_y"),
                             csv.get_double(3, "w_RS_S_z"));
    s.accel = Eigen::Vector3d(csv.get_double(4, "a_RS_S_x"), csv.get_double(5, "a_RS_S_y"),
                              csv.get_double(6, "a_RS_S_z"));
    if (!samples.empty() && s.t_ns <= samples.back().t_ns) {
      const std::string previous_at = "line " + std::to_string(previous_line);
      csv.fail(s.t_ns == samples.back().t_ns
                   ? "duplicate timestamp " + std::to_string(s.t_ns) + ": the previous sample has it too, " +
                         previous_at
                   : "timestamp " + std::to_string(s.t_ns) + " is before the previous sample's " +
                         std::to_string(samples.back().t_ns) + " (" + previous_at +
                         "); IMU timestamps must increase strictly");
    }
    if (const std::string problem = gyro_problem(s.gyro); !problem.empty()) csv.fail(problem);
    samples.push_back(s);
    previous_line = csv.line();
  }
  if (samples.empty()) throw_bad_input(path, 1, "empty IMU file: no samples");
  return samples;
}

std::vector<ImageRef> load_images_csv(const std::string& path, const std::string& image_folder) {
  CsvReader csv(path);
  std::vector<ImageRef> images;
  while (csv.next_row()) {
    csv.require_fields(2, "timestamp,filename");
    ImageRef image;
    image.t_ns = csv.get_timestamp_ns(0);
    if (csv.field(1).empty()) csv.fail("empty filename");
    image.filename = std::string(csv.field(1));
    if (!images.empty() && image.t_ns <= images.back().t_ns) {
      csv.fail(image.t_ns == images.back().t_ns
                   ? "duplicate timestamp " + std::to_string(image.t_ns)
                   : "timestamp " + std::to_string(image.t_ns) + " is before the previous image's " +
                         std::to_string(images.back().t_ns) + "; image timestamps must increase strictly");
    }
    if (!image_folder.empty()) {
      std::error_code ec;
      if (!fs::is_regular_file(fs::path(image_folder) / image.filename, ec)) {
        csv.fail("image '" + image.filename + "' not found in " + image_folder);
      }
    }
    images.push_back(std::move(image));
  }
  return images;
}

std::vector<Frame> load_corners_csv(const std::string& path, const CameraModel& camera,
                                    const Target* target, const std::vector<ImageRef>* images) {
  CsvReader csv(path);
  std::vector<Frame> frames;
  std::vector<long> frame_lines;                      // the line of each frame's first row
  std::vector<std::pair<int32_t, long>> frame_ids;    // the current frame's ids and their lines
  while (csv.next_row()) {
    csv.require_fields(7, "timestamp,point_id,u,v,x,y,z");
    const int64_t t_ns = csv.get_timestamp_ns(0);
    Observation o;
    o.point_id = csv.get_int32(1, "point_id");
    o.uv = Eigen::Vector2d(csv.get_double(2, "u"), csv.get_double(3, "v"));
    o.p_T = Eigen::Vector3d(csv.get_double(4, "x"), csv.get_double(5, "y"), csv.get_double(6, "z"));

    if (frames.empty() || t_ns > frames.back().t_ns) {
      if (!frames.empty()) check_unique_ids(path, frames.back().t_ns, &frame_ids);
      if (images != nullptr && !has_image_at(*images, t_ns)) {
        csv.fail("frame " + std::to_string(t_ns) + " has no image in the camera's data.csv");
      }
      const size_t previous_size = frames.empty() ? 0 : frames.back().observations.size();
      frames.emplace_back();
      frames.back().t_ns = t_ns;
      frames.back().observations.reserve(previous_size);  // neighbouring frames see similar counts
      frame_lines.push_back(csv.line());
    } else if (t_ns < frames.back().t_ns) {
      const auto earlier = std::lower_bound(frames.begin(), frames.end(), t_ns,
                                            [](const Frame& f, int64_t t) { return f.t_ns < t; });
      if (earlier->t_ns == t_ns) {
        csv.fail("rows of frame " + std::to_string(t_ns) + " are not contiguous (the frame began on line " +
                 std::to_string(frame_lines[earlier - frames.begin()]) + ")");
      }
      csv.fail("timestamp " + std::to_string(t_ns) + " is before the previous frame's " +
               std::to_string(frames.back().t_ns) + "; frames must be in increasing time");
    }

    if (const std::string problem = observation_problem(o, camera, target); !problem.empty()) csv.fail(problem);
    frames.back().observations.push_back(o);
    frame_ids.emplace_back(o.point_id, csv.line());
  }
  if (!frames.empty()) check_unique_ids(path, frames.back().t_ns, &frame_ids);
  return frames;
}

Dataset load_dataset(const std::string& folder, const DatasetFiles& overrides) {
  const fs::path root(folder);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    throw_bad_input(folder, 0, fs::exists(root, ec) ? "not a folder" : "no such folder");
  }
  Dataset dataset;
  dataset.root = folder;
  dataset.imu = load_imu_csv(path_in(root, "mav0", "imu0", "data.csv"));

  const std::vector<CamchainCamera> camchain =
      read_camchain_yaml(choose_file(root, "camchain.yaml", overrides.camchain, false));
  if (const std::string imu_yaml_path = choose_file(root, "imu.yaml", overrides.imu, true); !imu_yaml_path.empty()) {
    dataset.imu_noise = read_imu_yaml(imu_yaml_path);
    dataset.has_imu_noise = true;
  }
  if (const std::string target_path = choose_file(root, "target.yaml", overrides.target, true); !target_path.empty()) {
    dataset.target = read_target_yaml(target_path);
    dataset.has_target = true;
  }

  for (const CamchainCamera& entry : camchain) {
    CameraStream stream;
    stream.name = entry.name;
    stream.model = entry.model;
    stream.folder = path_in(root, "mav0", entry.name);
    const std::string images_path = path_in(root, "mav0", entry.name, "data.csv");
    const std::string corners_path = path_in(root, "mav0", entry.name, "corners.csv");
    const bool has_images = fs::exists(images_path, ec);
    const bool has_corners = fs::exists(corners_path, ec);
    if (!has_images && !has_corners) {
      throw_bad_input(stream.folder, 0, "the camchain names " + entry.name +
                                            " but this folder has neither data.csv nor corners.csv");
    }
    if (has_images) {
      stream.images = load_images_csv(images_path, has_corners ? "" : path_in(root, "mav0", entry.name, "data"));
    }
    if (has_corners) {
      stream.frames = load_corners_csv(corners_path, *stream.model, dataset.has_target ? &dataset.target : nullptr,
                                       has_images ? &stream.images : nullptr);
    }
    dataset.cameras.push_back(std::move(stream));
  }
  return dataset;
}

void write_corners_csv(const CameraStream& stream, const Target* target, const std::string& path) {
  if (!stream.model) fail_write(path, stream.name + " has no camera model");
  write_file_atomic(path, corners_csv(stream, target, path));
}

void write_dataset(const Dataset& dataset, const std::string& folder) {
  const fs::path root(folder);
  if (dataset.cameras.empty()) fail_write(folder, "it has no camera (camchain.yaml needs cam0)");

  if (dataset.has_target) {
    try {
      dataset.target.validate();
    } catch (const Error& e) {
      fail_write((root / "target.yaml").string(), e.what());
    }
  }
  // Every file's content first, so that a dataset that cannot be written leaves the folder alone.
  std::vector<std::pair<std::string, std::string>> files;
  const std::string imu_path = path_in(root, "mav0", "imu0", "data.csv");
  files.emplace_back(imu_path, imu_csv(dataset.imu, imu_path));
  std::vector<CamchainCamera> camchain;
  for (size_t i = 0; i < dataset.cameras.size(); ++i) {
    const CameraStream& stream = dataset.cameras[i];
    const std::string name = "cam" + std::to_string(i);
    if (stream.name != name) {
      fail_write(folder, "camera " + std::to_string(i) + " is named '" + stream.name + "'; the layout needs " + name);
    }
    if (!stream.model) fail_write(folder, name + " has no camera model");
    if (!stream.images.empty()) {
      const std::string path = path_in(root, "mav0", name, "data.csv");
      files.emplace_back(path, images_csv(stream.images, path));
    }
    if (!stream.frames.empty() || stream.images.empty()) {
      const std::string path = path_in(root, "mav0", name, "corners.csv");
      files.emplace_back(path, corners_csv(stream, dataset.has_target ? &dataset.target : nullptr, path));
    }
    CamchainCamera entry;
    entry.name = name;
    entry.model = stream.model;
    camchain.push_back(std::move(entry));
  }
  files.emplace_back((root / "camchain.yaml").string(), camchain_yaml(camchain));
  if (dataset.has_imu_noise) {
    const ImuNoise& n = dataset.imu_noise;
    for (const double value : {n.gyroscope_noise_density, n.gyroscope_random_walk, n.accelerometer_noise_density,
                               n.accelerometer_random_walk, n.update_rate}) {
      if (!(value > 0.0 && std::isfinite(value))) fail_write(folder, "IMU noise values must be finite and positive");
    }
    files.emplace_back((root / "imu.yaml").string(), imu_yaml(n));
  }
  if (dataset.has_target) files.emplace_back((root / "target.yaml").string(), target_yaml(dataset.target));

  for (const auto& [path, content] : files) write_file_atomic(path, content);
}

}  // namespace vic
