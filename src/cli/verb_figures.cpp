// `foresight figures`: redraws the figures of a detect, repeats or roc run from the data file
// that its --figures wrote (DIR/KIND_data.json), without computing anything again.
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "cli/detect_shared.hpp"
#include "cli/verbs.hpp"
#include "foresight/core/error.hpp"

namespace foresight::cli {
namespace {
namespace figures_verb {

struct FiguresOptions {
  std::string data;
  std::string out_dir;
  CommonOptions common;
};

nlohmann::json read_data(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::in_file(path, "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().empty()) throw InputError::in_file(path, "file is empty");
  nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw InputError::in_file(path, "not a JSON object (expected a KIND_data.json of --figures)");
  const auto kind = j.find("figure_kind");
  if (kind == j.end() || !kind->is_string())
    throw InputError::in_file(path, "no 'figure_kind' (expected a KIND_data.json of --figures)");
  const std::string k = kind->get<std::string>();
  if (k != "detect" && k != "repeats" && k != "roc")
    throw InputError::in_file(path, "unknown figure_kind '" + k + "'");
  return j;
}

void run_figures(const FiguresOptions& o) {
  require_figures_possible(o.out_dir);
  const nlohmann::json data = read_data(o.data);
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
  add_json_option(*cmd, o->common);
}

const bool kRegistered = register_verb(65, add_figures_verb);

}  // namespace figures_verb
}  // namespace

}  // namespace foresight::cli
