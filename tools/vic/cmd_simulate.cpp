// `vic simulate [CONFIG.yaml] OUT_DIR`: writes a simulated dataset folder and OUT_DIR/truth.yaml.
#include <iostream>
#include <optional>
#include <string>

#include "command.hpp"

namespace vic::cli {
namespace {

class SimulateCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.positionals_at_end();  // a single positional is OUT_DIR, not CONFIG
    app.add_option("CONFIG.yaml", config_path_, "Simulator configuration (default: the built-in defaults)")
        ->check(CLI::ExistingFile);
    app.add_option("OUT_DIR", out_dir_, "Folder that receives the dataset and truth.yaml")->required();
    app.add_flag("--images", images_,
                 "Also render every frame's image into OUT_DIR/mav0/cam0/data/ (the key `images: true`)");
  }

  int run() override {
    std::optional<std::string> config;
    if (!config_path_.empty()) config = read_text_file(config_path_);
    if (images_) config = with_images_key(config.value_or(""));
    std::cerr << "simulating " << (config_path_.empty() ? "the default configuration" : config_path_) << " into "
              << out_dir_ << std::endl;
    const Simulation simulation = simulate(config, config_path_, out_dir_);
    const DatasetHandle& dataset = simulation.dataset;
    std::cout << "wrote " << out_dir_ << ": " << dataset.imu_count() << " IMU samples";
    for (size_t camera = 0; camera < dataset.camera_count(); ++camera) {
      std::cout << "; " << dataset.camera(camera).name << ": " << dataset.frame_count(camera) << " frames, "
                << dataset.corner_count(camera) << " corners";
    }
    std::cout << "; truth in " << out_dir_ << "/truth.yaml" << std::endl;
    return kExitOk;
  }

 private:
  // The configuration text with the key `images: true` added: into a JSON object after its '{', else
  // as a last YAML line (a configuration that has the key already is then a duplicate-key error).
  static std::string with_images_key(const std::string& text) {
    const size_t first = text.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && text[first] == '{') {
      const size_t next = text.find_first_not_of(" \t\r\n", first + 1);
      const bool empty_object = next != std::string::npos && text[next] == '}';
      return text.substr(0, first + 1) + "\"images\": true" + (empty_object ? "" : ", ") + text.substr(first + 1);
    }
    return text + "\nimages: true\n";
  }

  bool images_ = false;
  std::string config_path_;
  std::string out_dir_;
};

const Registrar registrar("simulate", "Simulate a dataset folder and its ground truth (truth.yaml)",
                          [] { return std::make_unique<SimulateCommand>(); });

}  // namespace
}  // namespace vic::cli
