// gnnav serve: the runtime behind a JSON-lines protocol on stdin/stdout, for robot stacks in
// any language (serve/serve_protocol.h, docs/serve.md).
#include <csignal>
#include <cstdio>
#include <memory>

#include "command_table.h"
#include "commands.h"
#include "gnnav/serve/serve_protocol.h"

namespace gnnav::cli {

void add_serve_command(CLI::App& app) {
  auto a = std::make_shared<serve::ServeOptions>();
  auto* cmd = app.add_subcommand("serve", std::string(summary_of("serve")));
  cmd->add_option("--model", a->model, "The model (.safetensors) from gnnav train")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--vectors", a->vectors, "Word-vector cache, for zero-shot label mapping (gnnav embeddings import)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--aliases", a->labels.alias_files,
                  "Alias lists for label mapping ('canonical,alias,...'); repeatable")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--ai2thor-aliases", a->labels.ai2thor_aliases,
                "Map AI2-THOR 5.0 type names (DiningTable, SideTable, ...) as a detector trained there says them");
  cmd->callback([a] {
    serve::ServeProtocol protocol(*a);
    // A client that goes away must end the server with a message, not kill it with SIGPIPE.
    std::signal(SIGPIPE, SIG_IGN);
    if (serve::serve_stream(protocol, stdin, stdout) == serve::StreamEnd::kOutputClosed) {
      std::fprintf(stderr, "gnnav serve: the client closed the output; stopping\n");
    }
  });
}

}  // namespace gnnav::cli
