// vic_dataset_load / vic_dataset_write: datasets as EuRoC/ASL folders (lib/io).
#include <memory>
#include <string>

#include "capi/handles.hpp"
#include "io/euroc.hpp"

using vic::capi::guard;
using vic::capi::require_non_null;
using vic::capi::slot_of;
using vic::capi::throw_invalid_argument;

extern "C" {

vic_status vic_dataset_load(const char* folder, const char* camchain_yaml, const char* imu_yaml,
                            const char* target_yaml, vic_dataset** dataset) {
  return guard(nullptr, __func__, [&](const char* fn) {
    require_non_null(fn, dataset, "dataset");
    *dataset = nullptr;
    require_non_null(fn, folder, "folder");
    if (folder[0] == '\0') throw_invalid_argument(fn, "folder is empty");
    vic::DatasetFiles overrides;
    if (camchain_yaml != nullptr) overrides.camchain = camchain_yaml;
    if (imu_yaml != nullptr) overrides.imu = imu_yaml;
    if (target_yaml != nullptr) overrides.target = target_yaml;
    auto loaded = std::make_unique<vic_dataset>();
    loaded->dataset = vic::load_dataset(folder, overrides);
    *dataset = loaded.release();
  });
}

vic_status vic_dataset_write(const vic_dataset* dataset, const char* folder) {
  return guard(slot_of(dataset), __func__, [&](const char* fn) {
    require_non_null(fn, dataset, "dataset");
    require_non_null(fn, folder, "folder");
    if (folder[0] == '\0') throw_invalid_argument(fn, "folder is empty");
    vic::write_dataset(dataset->dataset, folder);
  });
}

}  // extern "C"
