// `foresight figures`: redraws the figures of a detect, repeats or roc run from the data file
// that its --figures wrote (DIR/KIND_data.json), without computing anything again.
#include <cstdio>
#include <string>

#include "cli/detect_shared.hpp"
#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"
#include "study/figure_data.hpp"

namespace foresight::cli {
namespace {
namespace figures_verb {

struct FiguresOptions {
  std::string data;
  std::string out_dir;
  CommonOptions common;
};

void run_figures(const FiguresOptions& o) {
  // The data first: bad data is refused whether or not matplotlib is there.
  const nlohmann::json data = read_figure_data(o.data);
  require_figures_possible(o.out_dir);
  const std::string kind = data["figure_kind"].get<std::string>();
  StagedOutputs outputs;
  const std::vector<std::string> written = write_figures(kind, data, o.out_dir, outputs);
  outputs.commit();
  if (o.common.json) {
    print_json({{"data", o.data}, {"figure_kind", kind}, {"figures", written}});
    return;
  }
  for (const std::string& f : written) std::printf("wrote %s\n", f.c_str());
}

void add_figures_verb(CLI::App& app) {
  auto [cmd, o] = add_verb<FiguresOptions>(
      app, "figures",
      "redraw the figures of detect, repeats or roc from the data their --figures saved",
      run_figures);
  cmd->add_option("--data", o->data, "a KIND_data.json written by --figures")->required();
  cmd->add_option("--out", o->out_dir, "directory for the PNG and SVG files")->required();
  add_json_option(*cmd, o->common.json);
}

const bool kRegistered = register_verb(65, add_figures_verb);

}  // namespace figures_verb
}  // namespace

}  // namespace foresight::cli
