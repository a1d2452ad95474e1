// Fuzz target: a sweep spec (foresight/study/sweep_plan.hpp), with a recorded run (run.csv) and
// a manifest of it (runs.csv) beside it for the spec to name.
#include "foresight/study/sweep_plan.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool beside = [] {
    const std::string dir = foresight::fuzz::scratch_dir();
    std::ofstream(dir + "/run.csv") << "t_s,x_m,y_m,theta_rad\n0,0.2,-0.2,0.785\n"
                                    << "0.5,0.21,-0.19,0.79\n1,0.22,-0.18,0.8\n";
    std::ofstream(dir + "/runs.csv") << "file,fault_onset_s,fault\nrun.csv,0.5,left=0.9\n";
    return true;
  }();
  (void)beside;
  return foresight::fuzz::run_parser(
      "spec.yaml", data, size, [](const std::string& path) { (void)foresight::plan_sweep(path); });
}
