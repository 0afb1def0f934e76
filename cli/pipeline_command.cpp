// gnnav pipeline: the whole job from data to deployable weights, as one command (docs/pipeline.md).
// Each stage is one of gnnav's own commands, run as a child process with its output in a log:
// a crash or a bad input in one stage is reported with its log, and every artefact is written
// by the command that owns it (atomically, as all gnnav writers do).
#include <fcntl.h>
#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "command_table.h"
#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/dataset/graph_file.h"
#include "gnnav/eval/linkpred_report.h"
#include "gnnav/pipeline/pipeline_config.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/train/train_report.h"

extern char** environ;
// The sample kitchen (sim/data/sample_thor), compiled in so the embedded default needs no path.
std::string_view gnnav_sample_kitchen_scene();
std::string_view gnnav_sample_kitchen_reachable();

namespace gnnav::cli {
namespace fs = std::filesystem;

namespace {

struct PipelineArgs {
  std::string config, out;
  std::vector<std::string> vg;
  bool quiet = false, force = false;
  int jobs = 0;  // runs trained at once; 0: as many as there are cores
};

std::string tail_of(const fs::path& log, size_t bytes = 2000) {
  std::string s;
  try {
    s = read_whole_file(log);
  } catch (const Error&) {
    return "";
  }
  return s.size() > bytes ? "..." + s.substr(s.size() - bytes) : s;
}

// Runs `gnnav ARGS...` with stderr (and stdout, unless `stdout_file`) appended to `log`.
// Throws gnnav::Error with the log's end when the stage fails.
void run_gnnav(const std::string& stage, const std::vector<std::string>& args, const fs::path& log,
               const fs::path& stdout_file = {}) {
  static const fs::path exe = gnnav_executable();
  std::vector<std::string> argv_s = {exe.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);

  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0) throw Error(log.string() + ": cannot open the stage log");
  std::string command;
  for (size_t i = 1; i < argv_s.size(); ++i) command += (i > 1 ? " " : "") + argv_s[i];
  const std::string header = "$ gnnav " + command + "\n";
  [[maybe_unused]] ssize_t w = ::write(log_fd, header.data(), header.size());
  int out_fd = log_fd;
  if (!stdout_file.empty()) {
    out_fd = ::open(stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out_fd < 0) {
      ::close(log_fd);
      throw Error(stdout_file.string() + ": cannot create");
    }
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, log_fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  if (rc == 0) {
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (out_fd != log_fd) ::close(out_fd);
  ::close(log_fd);
  if (rc != 0) throw Error("gnnav pipeline: cannot start the " + stage + " stage: " + std::strerror(rc));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                : "exited with status " + std::to_string(WEXITSTATUS(status));
    throw Error("gnnav pipeline: the " + stage + " stage " + how + " (log: " + log.string() + "):\n" + tail_of(log));
  }
}

JsonValue read_json(const fs::path& p) { return JsonValue::parse(read_whole_file(p), p.string()); }

// Stage lines on stderr (plain lines, so a log of a batch job shows them as they happen), with
// elapsed time and, for the runs, an ETA; nothing with -q.
class Progress {
 public:
  explicit Progress(bool quiet) : on_(!quiet), start_(Clock::now()) {}
  void stage(const std::string& what) {
    if (on_) std::fprintf(stderr, "[%6.1f s] %s\n", seconds(), what.c_str());
  }
  // `at_once`: how many runs train side by side; the runs left share that many slots.
  void run_done(size_t done, size_t total, double run_seconds_sum, int at_once) {
    if (!on_) return;
    const size_t left = total - done,
                 slots = std::clamp<size_t>(static_cast<size_t>(at_once), 1, std::max<size_t>(left, 1));
    const double eta =
        run_seconds_sum / static_cast<double>(done) * static_cast<double>(left) / static_cast<double>(slots);
    std::fprintf(stderr, "[%6.1f s]   %zu/%zu runs done, %.1f s per run, ETA %.0f s\n", seconds(), done, total,
                 run_seconds_sum / static_cast<double>(done), eta);
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  bool on_;
  Clock::time_point start_;
};

struct RunResult {
  pipeline::PipelineRun run;
  fs::path dir;
  double val_auc = 0, test_accuracy = 0, test_auc = 0, test_ap = 0, seconds = 0;
  int epochs = 0, best_epoch = 0;
  bool reused = false;
  std::string heuristic;  // the best classic heuristic on the same split (by test AUC), if scored
  double heuristic_accuracy = 0, heuristic_auc = 0;
  std::optional<double> thor_balanced, thor_auc;
};

std::string fmt(double v, int digits = 4) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// The search's first ranking by furniture type, the top few: each type's share of where the
// target is (the sum over its objects, which tie within a type) and what its first object leaned
// on, "CounterTop x3 0.41, because of Sink, Toaster". Four shelves at 0.08 each read as one
// choice, not four.
void print_ranking(const JsonValue& search, const std::string& file) {
  const JsonValue* ranking = search.find("ranking");
  if (ranking == nullptr || !ranking->is(JsonValue::Type::kArray)) return;
  struct TypeShare {
    std::string type, because;
    double share = 0;
    int objects = 0;
  };
  std::vector<TypeShare> types;
  for (const JsonValue& item : ranking->array()) {
    const JsonValue* type = item.find("type");
    const std::string name = type ? type->string() : "?";
    auto it = std::find_if(types.begin(), types.end(), [&](const TypeShare& t) { return t.type == name; });
    if (it == types.end()) {
      types.push_back({name, "", 0, 0});
      it = types.end() - 1;
      if (const JsonValue* because = item.find("because"); because && !because->array().empty())
        for (size_t k = 0; k < because->array().size(); ++k)
          it->because += (k ? ", " : "") + because->array()[k].string();
    }
    it->share += item.required_number("share", file);
    ++it->objects;
  }
  std::stable_sort(types.begin(), types.end(),
                   [](const TypeShare& a, const TypeShare& b) { return a.share > b.share; });
  for (size_t i = 0; i < types.size() && i < 4; ++i) {
    const TypeShare& t = types[i];
    std::string line = t.type + (t.objects > 1 ? " x" + std::to_string(t.objects) : "") + " " + fmt(t.share, 2);
    if (!t.because.empty()) line += ", because of " + t.because;
    std::printf("            %zu. %s\n", i + 1, line.c_str());
  }
}

std::string options_json(const std::map<std::string, std::string>& shared, const pipeline::PipelineRun& run) {
  JsonWriter j(0);
  j.begin_object();
  for (const auto& [k, v] : shared) j.field(k, v);
  for (const auto& [k, v] : run.options) j.field(k, v);
  j.end_object();
  return j.str();
}

// What the steps of one job share: its config (with the embedded default filled in), where its
// files go, and its stage lines.
struct PipelineJob {
  std::string config_file;  // empty: the embedded default
  pipeline::PipelineConfig config;
  std::vector<pipeline::PipelineRun> runs;
  fs::path out, logs, graph_dir, embeddings, exported;
  Progress progress;
  int jobs = 1;  // runs (and the goal parser's training) side by side
};

// What the job produced, for its record and its summary.
struct PipelineOutcome {
  dataset::CooccurrenceGraph graph;
  std::vector<RunResult> results;
  const RunResult* best = nullptr;  // into results
  std::optional<JsonValue> search, home_search, plan, simulated;
};

pipeline::PipelineConfig resolve_pipeline_config(const PipelineArgs& a) {
  pipeline::PipelineConfig c = a.config.empty() ? pipeline::PipelineConfig{} : pipeline::load_pipeline_config(a.config);
  if (!a.vg.empty()) {
    // A user's Visual Genome in place of the config's (or the embedded) graph source.
    c.graph_source = pipeline::PipelineConfig::GraphSource::kVg;
    c.graph_files.assign(a.vg.begin(), a.vg.end());
    if (a.config.empty()) c.name = "vg";
  }
  if (a.config.empty() && a.vg.empty()) c.name = "sample";
  return c;
}

// The embedded default: the household sample and the VG150 spatial counts, one run, and a
// search and a plan in the compiled-in sample kitchen, written out for the stages (and the user) to read.
void use_sample_kitchen(const fs::path& out, pipeline::PipelineConfig& c) {
  const fs::path thor = out / "sample_thor";
  fs::create_directories(thor / "scenes");
  fs::create_directories(thor / "reachable");
  const fs::path scene = thor / "scenes" / "SampleKitchen.json", reachable = thor / "reachable" / "SampleKitchen.json";
  write_file_atomically(scene, gnnav_sample_kitchen_scene());
  write_file_atomically(reachable, gnnav_sample_kitchen_reachable());
  c.search = {scene, reachable, "Book"};  // not known in advance: it lies on one of the shelves and tables
  // The support head (docs/train.md), as the real-data model's: a ranking by where the target
  // rests, with shares that differ, rather than link probabilities near 1 for every neighbour.
  c.train.emplace("support-hidden", "64");
  c.train.emplace("support-dropout", "0.3");
  c.train.emplace("support-recipe", "holder-affinity");
  c.train.emplace("support-holder-power", "0.65");
  c.train.emplace("support-named-weight", "3");
  c.plan.scene = scene;
  c.plan.instruction = "Cut the bread with the knife.";
  c.plan.open_containers = true;  // the knife is in a closed drawer
}

fs::path pipeline_embeddings(const pipeline::PipelineConfig& c) {
  const fs::path embeddings =
      !c.embeddings.empty()
          ? c.embeddings
          : fs::path(build_model(kBuildWordVectors, "scripts/build.sh imports it; or set embeddings: in the config"));
  if (!fs::exists(embeddings))
    throw Error(embeddings.string() + ": no word-vector cache there (gnnav embeddings import)");
  return embeddings;
}

// The scenes and data the config names, checked before any stage runs.
void check_pipeline_inputs(const std::string& config_file, const pipeline::PipelineConfig& c) {
  for (const auto& p : {c.search.scene, c.search.reachable, c.home_search.data, c.plan.scene, c.thor})
    if (!p.empty() && !fs::exists(p))
      throw Error((config_file.empty() ? std::string("gnnav pipeline") : config_file) + ": " + p.string() +
                  " does not exist");
}

// The cores this process may run on (its affinity mask, so a container's limit counts).
int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// How many runs train at once, and on how many threads (docs/pipeline.md, "Runs side by
// side"). A run's weights depend on its seed and its thread count, and a GAT of this size gains
// little from a second thread (thor101: 1.2x), so a sweep trains each run on one thread, as many
// at once as there are cores: the weights are then the same on any machine, and two cores
// finish thor101's three runs in about 0.6x the time. A single run keeps the trainer's default
// (2 threads); the config's train.threads, if it is given, wins.
void plan_side_by_side(int jobs_arg, PipelineJob& job) {
  const int runs = static_cast<int>(job.runs.size());
  job.jobs = jobs_arg > 0 ? jobs_arg : std::clamp(available_cores(), 1, std::max(1, runs));
  if (runs > 1 && job.config.train.count("threads") == 0) job.config.train["threads"] = "1";
}

PipelineJob prepare_pipeline_job(const PipelineArgs& a) {
  pipeline::PipelineConfig c = resolve_pipeline_config(a);
  const fs::path out = !a.out.empty() ? fs::path(a.out) : !c.out.empty() ? c.out : fs::path("out") / c.name;
  fs::create_directories(out / "logs");
  if (a.config.empty()) use_sample_kitchen(out, c);
  std::vector<pipeline::PipelineRun> runs = pipeline::expand_sweep(c);
  const fs::path embeddings = pipeline_embeddings(c);
  check_pipeline_inputs(a.config, c);
  return PipelineJob{.config_file = a.config,
                     .config = std::move(c),
                     .runs = std::move(runs),
                     .out = out,
                     .logs = out / "logs",
                     .graph_dir = out / "graph",
                     .embeddings = embeddings,
                     .exported = out / "model.safetensors",
                     .progress = Progress(a.quiet)};
}

const char* graph_source_description(pipeline::PipelineConfig::GraphSource source) {
  if (source == pipeline::PipelineConfig::GraphSource::kSample)
    return "the embedded default (household sample, VG150 spatial counts)";
  return source == pipeline::PipelineConfig::GraphSource::kVg ? "Visual Genome relationships" : "count tables";
}

std::vector<std::string> graph_stage_args(const pipeline::PipelineConfig& c, const fs::path& graph_dir) {
  std::vector<std::string> g = {"graph", "-q", "--out", graph_dir.string()};
  if (c.graph_source == pipeline::PipelineConfig::GraphSource::kSample)
    g.insert(g.end(), {"--sample", "--vg150-sample"});
  for (const auto& f : c.graph_files) {
    g.push_back(c.graph_source == pipeline::PipelineConfig::GraphSource::kVg ? "--vg" : "--counts");
    g.push_back(f.string());
  }
  if (!c.object_aliases.empty()) g.insert(g.end(), {"--object-aliases", c.object_aliases.string()});
  if (!c.graph_synsets.empty()) g.insert(g.end(), {"--synsets", c.graph_synsets.string()});
  if (!c.extra_categories.empty()) g.insert(g.end(), {"--extra-categories", c.extra_categories.string()});
  if (!c.predicate_aliases.empty()) g.insert(g.end(), {"--predicate-aliases", c.predicate_aliases.string()});
  for (const auto& [k, v] : c.graph_options) {
    g.push_back("--" + k);
    if (v != "true") g.push_back(v);
  }
  return g;
}

// 1. The graph.
dataset::CooccurrenceGraph build_graph(PipelineJob& job) {
  job.progress.stage("graph: " + std::string(graph_source_description(job.config.graph_source)));
  run_gnnav("graph", graph_stage_args(job.config, job.graph_dir), job.logs / "graph.log");
  return dataset::load_graph(job.graph_dir.string());
}

// The shared train options with the run's own over them.
std::vector<std::string> train_stage_args(const PipelineJob& job, const RunResult& r, const fs::path& model,
                                          const fs::path& report) {
  std::vector<std::string> t = {
      "train", "-q",           "--graph",  job.graph_dir.string(), "--embeddings", job.embeddings.string(),
      "--out", model.string(), "--report", report.string()};
  std::map<std::string, std::string> all = job.config.train;
  for (const auto& [k, v] : r.run.options) all[k] = v;
  for (const auto& [k, v] : all) t.insert(t.end(), {"--" + k, v});
  if (all.count("checkpoint-every")) t.insert(t.end(), {"--checkpoint-dir", (r.dir / "checkpoint").string()});
  return t;
}

// The run's figures from its train.json, and the best classic heuristic there (by test AUC).
void read_train_figures(RunResult& r, const fs::path& report) {
  const train::TrainReportSummary rep = train::TrainReportSummary::from_json(read_json(report), report.string());
  r.val_auc = rep.val.auc;
  r.test_accuracy = rep.test.accuracy, r.test_auc = rep.test.auc, r.test_ap = rep.test.ap;
  r.epochs = rep.epochs_run, r.best_epoch = rep.best_epoch;
  for (const auto& [name, m] : rep.heuristics)
    if (r.heuristic.empty() || m.auc > r.heuristic_auc)
      r.heuristic = name, r.heuristic_auc = m.auc, r.heuristic_accuracy = m.accuracy;
}

// Zero-shot link prediction of the run's model on the AI2-THOR floorplans; a kept run keeps its
// scores too when they are there.
void score_run_on_thor(PipelineJob& job, RunResult& r, const std::string& id, const fs::path& model) {
  const fs::path lp = r.dir / "linkpred-thor.json";
  if (!r.reused || !fs::exists(lp)) {
    job.progress.stage("run " + id + ": zero-shot link prediction on the AI2-THOR floorplans");
    run_gnnav("linkpred-thor " + r.run.name,
              {"eval", "linkpred-thor", "-q", "--model", model.string(), "--data", job.config.thor.string(), "--graph",
               job.graph_dir.string(), "--report", lp.string()},
              r.dir / "linkpred-thor.log");
  }
  const auto l = eval::LinkPredThorSummary::from_json(read_whole_file(lp), lp.string());
  r.thor_balanced = l.all.accuracy_balanced_sample;
  r.thor_auc = l.all.auc;
}

// Run `i` of the sweep, in OUT/runs/NNN.
RunResult train_run(PipelineJob& job, size_t i, bool force) {
  RunResult r;
  r.run = job.runs[i];
  char id[32];
  std::snprintf(id, sizeof id, "%03zu", i + 1);
  r.dir = job.out / "runs" / id;
  fs::create_directories(r.dir);
  const std::string opts = options_json(job.config.train, r.run);
  const fs::path model = r.dir / "model.safetensors", report = r.dir / "train.json", done = r.dir / "options.json";
  const auto t0 = std::chrono::steady_clock::now();
  r.reused = !force && fs::exists(model) && fs::exists(report) && fs::exists(done) && read_whole_file(done) == opts;
  job.progress.stage("run " + std::string(id) + "/" + std::to_string(job.runs.size()) + " (" + r.run.name + ")" +
                     (r.reused ? ": kept from an earlier job" : ": training"));
  if (!r.reused) run_gnnav("train " + r.run.name, train_stage_args(job, r, model, report), r.dir / "train.log");
  read_train_figures(r, report);
  if (!job.config.thor.empty()) score_run_on_thor(job, r, id, model);
  if (!r.reused) write_file_atomically(done, opts);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// Runs `tasks` on `slots` threads, in the list's order. Each task waits on a child process, so
// the threads only wait. After a failure no task starts; the first failure is rethrown once the
// started ones have ended.
void run_side_by_side(const std::vector<std::function<void()>>& tasks, int slots) {
  std::mutex m;
  size_t next = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      size_t i = 0;
      {
        const std::lock_guard lock(m);
        if (failure || next == tasks.size()) return;
        i = next++;
      }
      try {
        tasks[i]();
      } catch (...) {
        const std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (size_t k = 1; k < std::min(static_cast<size_t>(std::max(1, slots)), tasks.size()); ++k)
    threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

// 2. Training, one run per sweep point, job.jobs of them side by side, and `beside` (the goal
// parser's training, if the plan needs one) in the same queue after them; a run whose model,
// report and options are already there from an earlier (interrupted) job is kept unless --force.
std::vector<RunResult> train_runs(PipelineJob& job, bool force, const std::function<void()>& beside) {
  std::vector<RunResult> results(job.runs.size());
  std::mutex m;
  double run_seconds = 0;
  size_t done = 0;
  std::vector<std::function<void()>> tasks;
  for (size_t i = 0; i < job.runs.size(); ++i)
    tasks.emplace_back([&, i] {
      results[i] = train_run(job, i, force);
      const std::lock_guard lock(m);
      run_seconds += results[i].seconds;
      job.progress.run_done(++done, job.runs.size(), run_seconds, job.jobs);
    });
  if (beside) tasks.push_back(beside);
  run_side_by_side(tasks, job.jobs);
  return results;
}

// 3. Export: the run with the best validation AUC (the test split stays untouched by the
// choice), checked by the runtime's own loader before it is published.
const RunResult& export_best(PipelineJob& job, const std::vector<RunResult>& results) {
  const auto best = std::max_element(results.begin(), results.end(),
                                     [](const RunResult& x, const RunResult& y) { return x.val_auc < y.val_auc; });
  job.progress.stage("export: run " + best->dir.filename().string() + " (" + best->run.name + ") -> " +
                     job.exported.string());
  const std::string bytes = read_whole_file(best->dir / "model.safetensors");
  (void)runtime::RuntimeModel::from_bytes(bytes, (best->dir / "model.safetensors").string());
  write_file_atomically(job.exported, bytes);
  return *best;
}

std::string comparison_json(const PipelineJob& job, const std::vector<RunResult>& results, const RunResult& best) {
  JsonWriter j;
  j.begin_object()
      .field("name", job.config.name)
      .field("graph", job.graph_dir.string())
      .field("best_run", best.dir.filename().string());
  j.field("selected_by", "val_auc").key("runs").begin_array();
  for (const auto& r : results) {
    j.begin_object().field("run", r.dir.filename().string()).field("name", r.run.name).field("dir", r.dir.string());
    j.key("options").raw(options_json(job.config.train, r.run));
    j.field("val_auc", r.val_auc)
        .field("test_accuracy", r.test_accuracy)
        .field("test_auc", r.test_auc)
        .field("test_ap", r.test_ap);
    j.field("epochs", r.epochs).field("best_epoch", r.best_epoch).field("seconds", r.seconds).field("reused", r.reused);
    if (r.thor_balanced) j.field("thor_accuracy_balanced_sample", *r.thor_balanced).field("thor_auc", *r.thor_auc);
    j.end_object();
  }
  j.end_array().end_object();
  return j.str() + "\n";
}

// One table row per run: the swept values first, then its scores.
std::string comparison_markdown(const pipeline::PipelineConfig& c, const std::vector<RunResult>& results,
                                const RunResult& best) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : c.sweep) keys.push_back(k);
  std::string md = "# " + c.name + ": " + std::to_string(results.size()) + " runs\n\n| run |";
  for (const auto& k : keys) md += " " + k + " |";
  md += " val AUC | test accuracy | test AUC | test AP | epochs |";
  if (!c.thor.empty()) md += " THOR balanced-sample acc. | THOR AUC |";
  md += "\n|---|";
  for (size_t k = 0; k < keys.size() + 5 + (c.thor.empty() ? 0 : 2); ++k) md += "---|";
  md += "\n";
  for (const auto& r : results) {
    md += "| " + r.dir.filename().string() + (&r == &best ? " (best)" : "") + " |";
    for (const auto& k : keys) md += " " + r.run.options.at(k) + " |";
    md += " " + fmt(r.val_auc) + " | " + fmt(r.test_accuracy) + " | " + fmt(r.test_auc) + " | " + fmt(r.test_ap) +
          " | " + std::to_string(r.epochs) + " |";
    if (r.thor_balanced) md += " " + fmt(*r.thor_balanced) + " | " + fmt(*r.thor_auc) + " |";
    md += "\n";
  }
  md +=
      "\nThe best run is chosen by validation AUC; test figures are on the held-out test edges of the graph's split, "
      "which no choice saw.\n";
  return md;
}

// 4. The comparison across runs.
void write_comparison(const PipelineJob& job, const std::vector<RunResult>& results, const RunResult& best) {
  write_file_atomically(job.out / "comparison.json", comparison_json(job, results, best));
  write_file_atomically(job.out / "comparison.md", comparison_markdown(job.config, results, best));
}

// A stage's stdout, captured in `tmp`, published at `file` (atomically, as every artefact is).
std::string publish_stage_output(const fs::path& tmp, const fs::path& file) {
  const std::string s = read_whole_file(tmp);
  fs::remove(tmp);
  write_file_atomically(file, s);
  return s;
}

// 5a. A search with the exported model.
std::optional<JsonValue> run_search(PipelineJob& job) {
  const pipeline::PipelineConfig& c = job.config;
  if (!c.search.enabled()) return std::nullopt;
  job.progress.stage("search: " + c.search.target + " in " + c.search.scene.stem().string());
  run_gnnav("search",
            {"search", "--model", job.exported.string(), "--scene", c.search.scene.string(), "--reachable",
             c.search.reachable.string(), "--target", c.search.target, "--vectors", job.embeddings.string(), "--png",
             (job.out / "search.png").string(), "--json"},
            job.logs / "search.log", job.out / "search.json.tmp");
  const std::string s = publish_stage_output(job.out / "search.json.tmp", job.out / "search.json");
  return JsonValue::parse(s, (job.out / "search.json").string());
}

// 5b. A search in a whole home with the exported model (the home's own budget and prior weight).
std::optional<JsonValue> run_home_search(PipelineJob& job) {
  const auto& h = job.config.home_search;
  if (!h.enabled()) return std::nullopt;
  const std::string home = std::to_string(h.home);
  job.progress.stage("home search: " + h.target + " in Home" + home);
  run_gnnav("home search",
            {"search", "--model", job.exported.string(), "--home", home, "--data", h.data.string(), "--target",
             h.target, "--vectors", job.embeddings.string(), "--room-vectors", job.embeddings.string(), "--png",
             (job.out / "home-search.png").string(), "--json"},
            job.logs / "home-search.log", job.out / "home-search.json.tmp");
  const std::string s = publish_stage_output(job.out / "home-search.json.tmp", job.out / "home-search.json");
  return JsonValue::parse(s, (job.out / "home-search.json").string());
}

// The config's goal parser, or the one trained in the job's directory.
fs::path plan_goal_parser(const PipelineJob& job) {
  const pipeline::PipelineConfig& c = job.config;
  return !c.plan.goal_parser.empty() ? c.plan.goal_parser : job.out / "goal-parser.safetensors";
}

// The goal parser's training, when the plan needs one (none named in the config): a task for
// train_runs' queue, since it needs neither the graph nor the GAT. Beside other tasks it runs on
// one thread, as the runs do.
std::function<void()> goal_parser_training(PipelineJob& job) {
  if (!job.config.plan.enabled() || !job.config.plan.goal_parser.empty()) return {};
  return [&job] {
    const pipeline::PipelineConfig& c = job.config;
    job.progress.stage(std::string("goal parser: training on ") +
                       (c.plan.templates.empty() ? "the built-in cut templates" : c.plan.templates.string()));
    std::vector<std::string> g = {"goal",
                                  "train",
                                  "-q",
                                  "--embeddings",
                                  job.embeddings.string(),
                                  "--out",
                                  plan_goal_parser(job).string(),
                                  "--report",
                                  (job.out / "goal-parser.json").string()};
    if (job.jobs > 1) g.insert(g.end(), {"--threads", "1"});
    if (!c.plan.templates.empty()) {
      g.insert(g.end(), {"--templates", c.plan.templates.string()});
    } else {
      // The cut templates alone make 205 sentences: 500 steps fit them (100% on the held-out
      // cut templates), a sixth of what the SGL templates' 8,000 sentences take.
      g.insert(g.end(), {"--steps", "500"});
    }
    run_gnnav("goal parser", g, job.logs / "goal-parser.log");
  };
}

// 5b. A plan with the exported model, and the same plan carried out in the simulator.
void run_plan(PipelineJob& job, PipelineOutcome& o) {
  const pipeline::PipelineConfig& c = job.config;
  if (!c.plan.enabled()) return;
  const fs::path goal_parser = plan_goal_parser(job);
  job.progress.stage("plan: \"" + c.plan.instruction + "\" in " + c.plan.scene.stem().string());
  for (const bool simulate : {false, true}) {
    const fs::path file = job.out / (simulate ? "plan-simulated.json" : "plan.json");
    std::vector<std::string> p = {"plan",    c.plan.instruction,   "--scene", c.plan.scene.string(),
                                  "--model", goal_parser.string(), "--json"};
    if (simulate) p.insert(p.end(), {"--simulate", "--link-model", job.exported.string()});
    if (simulate && c.plan.open_containers) p.push_back("--open-containers");
    const fs::path tmp = file.string() + ".part";
    run_gnnav(simulate ? "simulated plan" : "plan", p, job.logs / "plan.log", tmp);
    (simulate ? o.simulated : o.plan) = JsonValue::parse(publish_stage_output(tmp, file), file.string());
  }
}

// 6a. The job's record.
void write_record(const PipelineJob& job, const PipelineOutcome& o, double total) {
  const fs::path& out = job.out;
  JsonWriter j;
  j.begin_object()
      .field("name", job.config.name)
      .field("config", job.config_file.empty() ? std::string("(embedded default)") : job.config_file);
  j.field("out", out.string()).field("seconds", total).field("jobs", static_cast<uint64_t>(job.jobs));
  j.key("graph")
      .begin_object()
      .field("dir", job.graph_dir.string())
      .field("categories", static_cast<uint64_t>(o.graph.num_nodes()));
  j.field("edges", static_cast<uint64_t>(o.graph.num_edges()))
      .field("test_edges", static_cast<uint64_t>(o.graph.split.test_edges.size()))
      .end_object();
  j.field("runs", static_cast<uint64_t>(o.results.size()))
      .field("best_run", o.best->dir.string())
      .field("model", job.exported.string());
  j.field("comparison", (out / "comparison.md").string());
  if (o.search) j.field("search", (out / "search.json").string()).field("search_png", (out / "search.png").string());
  if (o.home_search)
    j.field("home_search", (out / "home-search.json").string())
        .field("home_search_png", (out / "home-search.png").string());
  if (o.plan)
    j.field("plan", (out / "plan.json").string()).field("plan_simulated", (out / "plan-simulated.json").string());
  j.end_object();
  write_file_atomically(out / "pipeline.json", j.str() + "\n");
}

// The best eight runs by validation AUC, and the best classic heuristic beside the best run.
void print_runs_summary(const PipelineJob& job, const PipelineOutcome& o) {
  const std::vector<RunResult>& results = o.results;
  std::printf("  runs      %-28s %8s %9s %9s%s\n", "", "val AUC", "test acc", "test AUC",
              job.config.thor.empty() ? "" : "  THOR bal.acc");
  const size_t shown = std::min<size_t>(results.size(), 8);
  std::vector<const RunResult*> order;
  for (const auto& r : results) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(),
                   [](const RunResult* x, const RunResult* y) { return x->val_auc > y->val_auc; });
  for (size_t i = 0; i < shown; ++i) {
    const RunResult& r = *order[i];
    std::printf("  %s %-30s %8.4f %9.4f %9.4f", &r == o.best ? "best" : "    ",
                (r.dir.filename().string() + " " + r.run.name).substr(0, 30).c_str(), r.val_auc, r.test_accuracy,
                r.test_auc);
    if (r.thor_balanced) std::printf("  %12.4f", *r.thor_balanced);
    std::printf("\n");
  }
  if (results.size() > shown)
    std::printf("            ... %zu more in %s\n", results.size() - shown,
                (job.out / "comparison.md").string().c_str());
  if (!o.best->heuristic.empty())
    std::printf("  baseline  %-28s %8s %9.4f %9.4f   (the best classic heuristic on the same test edges)\n",
                o.best->heuristic.c_str(), "", o.best->heuristic_accuracy, o.best->heuristic_auc);
}

// One search's line: what, where, how it ended, and the picture; then its first ranking.
void print_search_line(const char* stage, const std::string& target, const std::string& where, const JsonValue& search,
                       const fs::path& json, const fs::path& png) {
  const JsonValue* areas = search.find("areas");
  std::printf("  %-9s %s in %s: %s after %d steps, %zu areas   %s\n", stage, target.c_str(), where.c_str(),
              search.find("found") != nullptr && search.find("found")->boolean() ? "found" : "not found",
              static_cast<int>(search.required_number("steps", json.string())),
              areas != nullptr ? areas->array().size() : size_t{0}, png.string().c_str());
  print_ranking(search, json.string());
}

void print_search_summary(const PipelineJob& job, const JsonValue& search) {
  print_search_line("search", job.config.search.target, job.config.search.scene.stem().string(), search,
                    job.out / "search.json", job.out / "search.png");
}

void print_plan_summary(const PipelineJob& job, const JsonValue& plan, const JsonValue& simulated) {
  const JsonValue* steps = plan.find("plan");
  const JsonValue* goal = plan.find("goal");
  std::printf(
      "  plan      \"%s\" -> %s: %zu steps, %d searches; simulated: %s\n", job.config.plan.instruction.c_str(),
      goal != nullptr && goal->is(JsonValue::Type::kString) ? goal->string().c_str() : "?",
      steps != nullptr ? steps->array().size() : size_t{0},
      static_cast<int>(plan.required_number("search_steps", "the plan")),
      simulated.find("exe_success") != nullptr && simulated.find("exe_success")->boolean() ? "carried out" : "failed");
}

// 6b. The one-screen summary.
void summarise(const PipelineJob& job, const PipelineOutcome& o, double total) {
  const dataset::CooccurrenceGraph& graph = o.graph;
  std::printf("gnnav pipeline \"%s\": %zu run%s in %.1f s -> %s\n", job.config.name.c_str(), o.results.size(),
              o.results.size() == 1 ? "" : "s", total, job.out.string().c_str());
  std::printf("  graph     %u categories, %u edges (train/val/test %zu/%zu/%zu)   %s\n", graph.num_nodes(),
              graph.num_edges(), graph.split.train_edges.size(), graph.split.val_edges.size(),
              graph.split.test_edges.size(), job.graph_dir.string().c_str());
  print_runs_summary(job, o);
  std::printf("  model     %s (run %s)\n", job.exported.string().c_str(), o.best->dir.filename().string().c_str());
  if (o.search) print_search_summary(job, *o.search);
  if (o.home_search)
    print_search_line("home", job.config.home_search.target, "Home" + std::to_string(job.config.home_search.home),
                      *o.home_search, job.out / "home-search.json", job.out / "home-search.png");
  if (o.plan) print_plan_summary(job, *o.plan, *o.simulated);
  std::printf("  record    %s, %s\n", (job.out / "pipeline.json").string().c_str(),
              (job.out / "comparison.md").string().c_str());
}

void run_pipeline(const PipelineArgs& a) {
  PipelineJob job = prepare_pipeline_job(a);
  plan_side_by_side(a.jobs, job);
  PipelineOutcome o;
  o.graph = build_graph(job);
  o.results = train_runs(job, a.force, goal_parser_training(job));
  o.best = &export_best(job, o.results);
  write_comparison(job, o.results, *o.best);
  o.search = run_search(job);
  o.home_search = run_home_search(job);
  run_plan(job, o);
  const double total = job.progress.seconds();
  write_record(job, o, total);
  summarise(job, o, total);
}

}  // namespace

void add_pipeline_command(CLI::App& app) {
  auto a = std::make_shared<PipelineArgs>();
  auto* cmd = app.add_subcommand("pipeline", std::string(summary_of("pipeline")) + " (docs/pipeline.md)");
  cmd->footer(
      "Without --config: the embedded household sample, one run, and a search and a plan in the sample kitchen.\n"
      "Writes OUT/graph, OUT/runs/NNN/{model.safetensors,train.json,...}, OUT/model.safetensors (the best run),\n"
      "OUT/comparison.{md,json}, OUT/search.{json,png}, OUT/plan.json, OUT/plan-simulated.json, OUT/pipeline.json\n"
      "and the stages' logs in OUT/logs.");
  cmd->add_option("--config", a->config, "The job as YAML (see configs/ and docs/pipeline.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--vg", a->vg,
                  "Build the graph from these VG relationships files instead (.json, .json.gz, .json.zip)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "The job's directory (default: the config's out:, or out/NAME)");
  cmd->add_flag("--force", a->force, "Retrain runs an earlier job already finished");
  cmd->add_option("--jobs", a->jobs,
                  "Runs trained side by side (default: one per core, at most the runs); a sweep's runs train on\n"
                  "one thread each unless the config's train.threads says otherwise")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("-q,--quiet", a->quiet, "No stage lines (the summary is still printed)");
  cmd->callback([a] { run_pipeline(*a); });
}

}  // namespace gnnav::cli
