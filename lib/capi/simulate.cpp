// vic_simulate: a simulated dataset and its ground truth (lib/sim), optionally written to a folder.
#include <memory>
#include <string>

#include "capi/handles.hpp"
#include "sim/sim_config.hpp"
#include "sim/simulator.hpp"

using vic::capi::guard;
using vic::capi::throw_invalid_argument;

extern "C" {

vic_status vic_simulate(const char* config_yaml, const char* config_name, const char* out_dir,
                        vic_dataset** dataset, vic_result** truth) {
  return guard(nullptr, __func__, [&](const char* fn) {
    if (dataset != nullptr) *dataset = nullptr;
    if (truth != nullptr) *truth = nullptr;
    if (out_dir != nullptr && out_dir[0] == '\0') throw_invalid_argument(fn, "out_dir is empty");
    const std::string name = config_name != nullptr ? config_name : "<config>";
    const vic::SimConfig config = vic::parse_sim_config(config_yaml != nullptr ? config_yaml : "", name);
    vic::SimOutput output = vic::simulate(config);
    if (out_dir != nullptr) vic::write_simulation(output, out_dir);
    // Both handles are made before either is handed out, so a failure leaks nothing.
    std::unique_ptr<vic_dataset> dataset_handle;
    std::unique_ptr<vic_result> truth_handle;
    if (dataset != nullptr) {
      dataset_handle = std::make_unique<vic_dataset>();
      dataset_handle->dataset = std::move(output.dataset);
    }
    if (truth != nullptr) truth_handle = std::make_unique<vic_result>(std::move(output.truth));
    if (dataset != nullptr) *dataset = dataset_handle.release();
    if (truth != nullptr) *truth = truth_handle.release();
  });
}

}  // extern "C"
