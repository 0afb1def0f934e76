// gnnav model inspect: what a model file holds, for people and scripts; gnnav model export
// (model_export_command.cpp): the model in PyTorch's layout.
#include <cstdio>

#include "command_table.h"
#include "commands.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/models/model_file.h"

namespace gnnav::cli {

void add_model_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("model", std::string(summary_of("model")));
  cmd->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto tensor = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* inspect = cmd->add_subcommand("inspect", "Print the config, metadata and tensors (validates the whole file)");
  inspect->add_option("file", *file, "The .safetensors model")->required();
  inspect->add_option("--tensor", *tensor, "Also print this tensor's values (row-major)");
  inspect->add_flag("--json", *json, "Print JSON");
  inspect->callback([file, tensor, json] {
    const models::ModelFile m = models::load_model(*file);
    if (*json) {
      JsonWriter j;
      j.begin_object().field("file", *file).key("config").raw(m.params.config.to_json());
      j.field("vocabulary_size", static_cast<uint64_t>(m.vocabulary.size()));
      j.key("calibration").begin_object().field("a", m.calibration.a).field("b", m.calibration.b).end_object();
      j.key("tensors").begin_array();
      for (const auto& t : m.params.layout.tensors())
        j.begin_object()
            .field("name", t.name)
            .key("shape")
            .begin_array()
            .value(t.rows)
            .value(t.cols)
            .end_array()
            .end_object();
      j.end_array();
      j.key("metadata").begin_object();
      for (const auto& [k, v] : m.metadata) j.field(k, v);
      j.end_object();
      if (!tensor->empty()) {
        const auto values = m.params.tensor(*tensor);
        j.key("values").begin_array();
        for (Eigen::Index i = 0; i < values.size(); ++i) j.value(static_cast<double>(values.data()[i]));
        j.end_array();
      }
      j.end_object();
      std::fputs(j.str().c_str(), stdout);
      return;
    }
    std::printf("%s\n  config %s\n  vocabulary %zu categories, calibration a=%.4f b=%.4f\n", file->c_str(),
                m.params.config.to_json().c_str(), m.vocabulary.size(), m.calibration.a, m.calibration.b);
    for (const auto& t : m.params.layout.tensors()) std::printf("  %-24s [%d, %d]\n", t.name.c_str(), t.rows, t.cols);
    for (const auto& [k, v] : m.metadata) std::printf("  %s: %.200s\n", k.c_str(), v.c_str());
  });
  add_model_export_subcommand(*cmd);
}

}  // namespace gnnav::cli
