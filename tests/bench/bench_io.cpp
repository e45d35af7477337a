// Dataset I/O speed on the EuRoC imu_april cam0 sequence (14374 IMU rows, 179524 corner rows):
// load_dataset, its two CSV parts alone, and write_dataset. Prints the median and best of N runs.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "euroc_reference.hpp"
#include "io/euroc.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double cpu_ms() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// Wall-clock and CPU time (the machine may be shared: CPU time is what the code costs).
void report(const char* what, int runs, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < runs; ++i) {
    const Clock::time_point start = Clock::now();
    const double cpu_start = cpu_ms();
    f();
    cpu.push_back(cpu_ms() - cpu_start);
    wall.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  std::printf("  %-40s wall median %7.2f ms, best %7.2f ms | CPU median %7.2f ms (%d runs)\n", what,
              wall[wall.size() / 2], wall.front(), cpu[cpu.size() / 2], runs);
}

}  // namespace

int main() {
  const std::string folder = vic::test::euroc_dir();
  if (!std::filesystem::is_directory(folder)) {
    std::printf("bench_io: %s not found; skipped\n", folder.c_str());
    return 0;
  }
  try {
    const vic::Dataset dataset = vic::load_dataset(folder);
    size_t corners = 0;
    for (const vic::Frame& frame : dataset.cameras[0].frames) corners += frame.observations.size();
    std::printf("bench_io: %s\n  %zu IMU rows, %zu corner rows in %zu frames, %zu images\n", folder.c_str(),
                dataset.imu.size(), corners, dataset.cameras[0].frames.size(), dataset.cameras[0].images.size());

    const int runs = 15;
    report("load_dataset (all files, every check)", runs, [&] { vic::load_dataset(folder); });
    report("load_imu_csv (mav0/imu0/data.csv)", runs, [&] { vic::load_imu_csv(folder + "/mav0/imu0/data.csv"); });
    report("load_corners_csv (with target checks)", runs, [&] {
      vic::load_corners_csv(folder + "/mav0/cam0/corners.csv", *dataset.cameras[0].model, &dataset.target,
                            &dataset.cameras[0].images);
    });

    const std::filesystem::path out =
        std::filesystem::temp_directory_path() / ("vic_bench_io_" + std::to_string(::getpid()));
    report("write_dataset (atomic files, fsync)", 5, [&] { vic::write_dataset(dataset, out.string()); });
    report("load_dataset of the written copy", runs, [&] { vic::load_dataset(out.string()); });
    std::filesystem::remove_all(out);
  } catch (const vic::Error& e) {
    std::fprintf(stderr, "bench_io: %s\n", e.what());
    return 1;
  }
  return 0;
}
