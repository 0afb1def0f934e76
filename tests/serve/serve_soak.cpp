// The soak test of `gnnav serve`: N requests (1,000,000 by default) over stdin, valid,
// malformed and oversized mixed, sent one at a time. The server must answer every one with one
// line of JSON, in order; its resident memory at the end must be where it was after the
// warm-up (200,000 requests); and the round-trip latency of each request is recorded (p50, p99, max).
//
//   serve_soak GNNAV MODEL [--requests N] [--report FILE]
//
// Prints the figures as JSON (and writes them to FILE); exits 1 when a check fails.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "serve_soak: FAILED: %s\n", what.c_str());
  std::exit(1);
}

long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  fail("cannot read VmRSS of the server");
}

class Server {
 public:
  Server(const std::string& bin, const std::string& model) {
    int to[2], from[2];
    if (::pipe(to) != 0 || ::pipe(from) != 0) fail("pipe");
    pid_ = ::fork();
    if (pid_ < 0) fail("fork");
    if (pid_ == 0) {
      ::dup2(to[0], STDIN_FILENO);
      ::dup2(from[1], STDOUT_FILENO);
      ::close(to[0]);
      ::close(to[1]);
      ::close(from[0]);
      ::close(from[1]);
      ::execl(bin.c_str(), bin.c_str(), "serve", "--model", model.c_str(), static_cast<char*>(nullptr));
      std::_Exit(127);
    }
    ::close(to[0]);
    ::close(from[1]);
    in_ = to[1];
    out_ = ::fdopen(from[0], "r");
  }

  // Sends one request line and returns the one answer line.
  std::string ask(const std::string& line) {
    std::string l = line + "\n";
    const char* p = l.data();
    size_t left = l.size();
    while (left > 0) {
      const ssize_t n = ::write(in_, p, left);
      if (n <= 0) fail("the server stopped reading");
      p += n;
      left -= static_cast<size_t>(n);
    }
    std::string answer;
    int c;
    while ((c = std::getc(out_)) != EOF && c != '\n') answer.push_back(static_cast<char>(c));
    if (c == EOF) fail("the server closed its output after " + std::to_string(answered_) + " answers");
    ++answered_;
    return answer;
  }

  int finish() {
    ::close(in_);
    int c = std::getc(out_);
    if (c != EOF) fail("output after the last answer");
    std::fclose(out_);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    return status;
  }

  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int in_ = -1;
  std::FILE* out_ = nullptr;
  long answered_ = 0;
};

const char* kFurniture[] = {"Bed",  "CounterTop", "Sink",   "Sofa",    "DiningTable",
                            "Desk", "Shelf",      "Toilet", "Dresser", "Nightstand"};
const char* kTargets[] = {"Knife", "Pillow", "Book", "Mug", "Towel", "Laptop", "Plate", "Cup"};

// One request of the mix. Sessions of about 40 requests (reset, add_objects, start, then
// next_area/observe) keep the scene bounded, as a robot's episodes do; between them come
// malformed requests of every kind and, rarely, a line over the 1 MiB limit.
struct Mix {
  std::mt19937_64 rng{20261212};
  int in_session = 0;
  long oversized = 0, malformed = 0, valid = 0;

  double uniform() { return std::uniform_real_distribution<double>(0, 1)(rng); }
  int pick(int n) { return static_cast<int>(rng() % static_cast<uint64_t>(n)); }

  std::string position() {
    char b[96];
    std::snprintf(b, sizeof b, "[%.2f, %.2f, %.2f]", uniform() * 8 - 4, uniform() * 1.5, uniform() * 8 - 4);
    return b;
  }

  // Returns the request and whether it must be answered with ok:true.
  std::pair<std::string, bool> next(long i) {
    if (i % 20000 == 19999) {
      ++oversized;
      return {"{\"op\":\"map_label\",\"label\":\"" + std::string((1 << 20) + 1000, 'x') + "\"}", false};
    }
    if (uniform() < 0.25) {
      ++malformed;
      switch (pick(8)) {
        case 0: return {"not json at all", false};
        case 1: return {"{\"op\":\"observe\",\"detections\":[{\"label\":\"cup\",\"position\":[1,2]}]", false};
        case 2: return {"{\"op\":\"fly\",\"id\":" + std::to_string(i) + "}", false};
        case 3: return {"[" + std::string(static_cast<size_t>(pick(300)), '['), false};
        case 4: return {"{\"op\":\"add_objects\",\"objects\":\"none\"}", false};
        case 5: return {"{\"op\":\"plan_path\",\"from\":[0,0,0],\"position\":[1,0,1]}", false};  // no map
        case 6: {
          std::string junk(static_cast<size_t>(1 + pick(200)), ' ');
          for (char& c : junk) c = static_cast<char>(1 + pick(255));
          for (char& c : junk)
            if (c == '\n') c = '?';
          return {"{" + junk, false};
        }
        default: return {"{\"op\":\"start\",\"target\":42}", false};
      }
    }
    ++valid;
    if (in_session == 0) {
      ++in_session;
      return {"{\"op\":\"reset\",\"id\":" + std::to_string(i) + "}", true};
    }
    if (in_session == 1) {
      ++in_session;
      std::string objs;
      for (int k = 0; k < 10; ++k) {
        objs += std::string(k ? "," : "") + "{\"label\":\"" + kFurniture[k] + "\",\"position\":" + position() +
                ",\"stationary\":true}";
      }
      return {"{\"op\":\"add_objects\",\"id\":" + std::to_string(i) + ",\"objects\":[" + objs + "]}", true};
    }
    if (in_session == 2) {
      ++in_session;
      return {"{\"op\":\"start\",\"id\":" + std::to_string(i) + ",\"target\":\"" + kTargets[pick(8)] +
                  "\",\"max_steps\":1000}",
              true};
    }
    if (++in_session > 40) in_session = 0;
    if (in_session % 2 == 0) return {"{\"op\":\"next_area\",\"id\":" + std::to_string(i) + "}", true};
    if (pick(10) == 0)
      return {"{\"op\":\"map_label\",\"id\":" + std::to_string(i) + ",\"label\":\"coffee table\"}", true};
    std::string dets;
    const int n = pick(3);
    for (int k = 0; k < n; ++k)
      dets += std::string(k ? "," : "") + "{\"label\":\"" + kTargets[pick(8)] + "\",\"position\":" + position() + "}";
    return {"{\"op\":\"observe\",\"id\":" + std::to_string(i) + ",\"steps\":3,\"detections\":[" + dets + "]}", true};
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || std::string(argv[1]) == "--help") {
    std::printf("usage: serve_soak GNNAV MODEL [--requests N] [--report FILE]\n");
    return argc < 3 ? 2 : 0;
  }
  long requests = 1000000;
  std::string report;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--requests")
      requests = std::atol(argv[i + 1]);
    else if (std::string(argv[i]) == "--report")
      report = argv[i + 1];
  }
  // The warm-up: 200,000 requests, enough for every pool to reach its working size (under
  // AddressSanitizer that includes its 256 MB quarantine of freed memory, full after ~100,000).
  // At most half of a short run: the sanitizers' 400,000 once had a fifth, 80,000, and the
  // quarantine was still filling when the level was taken (+7.8 MB, a false "RSS grew").
  const long warmup = std::min<long>(200000, requests / 2);
  Server server(argv[1], argv[2]);
  Mix mix;
  std::vector<float> latency_us;
  latency_us.reserve(static_cast<size_t>(requests));
  long rss_start = 0, rss_peak = 0, ok_answers = 0;
  std::vector<std::pair<long, long>> rss_trace;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < requests; ++i) {
    if (i == warmup) rss_start = rss_kib(server.pid());
    if (i % 100000 == 10000) rss_trace.emplace_back(i, rss_kib(server.pid()));
    const auto [req, must_be_ok] = mix.next(i);
    const auto s = std::chrono::steady_clock::now();
    const std::string answer = server.ask(req);
    latency_us.push_back(std::chrono::duration<float, std::micro>(std::chrono::steady_clock::now() - s).count());
    if (answer.size() < 2 || answer.front() != '{' || answer.back() != '}')
      fail("answer " + std::to_string(i) + " is not a JSON object: " + answer.substr(0, 200));
    const bool ok = answer.find("\"ok\":true") != std::string::npos;
    if (!ok && answer.find("\"ok\":false") == std::string::npos)
      fail("answer " + std::to_string(i) + " has no \"ok\": " + answer.substr(0, 200));
    if (must_be_ok && !ok)
      fail("request " + std::to_string(i) + " should have succeeded: " + req.substr(0, 200) + " -> " +
           answer.substr(0, 300));
    if (!must_be_ok && ok) fail("request " + std::to_string(i) + " should have been refused: " + req.substr(0, 200));
    ok_answers += ok;
  }
  const long rss_end = rss_kib(server.pid());
  for (const auto& [i, r] : rss_trace) rss_peak = std::max(rss_peak, r);
  rss_peak = std::max(rss_peak, rss_end);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int status = server.finish();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail("the server did not exit cleanly when stdin closed (status " + std::to_string(status) + ")");

  std::vector<float> sorted = latency_us;
  std::sort(sorted.begin(), sorted.end());
  auto q = [&](double p) {
    return sorted[std::min(sorted.size() - 1, static_cast<size_t>(p * static_cast<double>(sorted.size())))];
  };
  char json[1024];
  std::snprintf(json, sizeof json,
                "{\"requests\": %ld, \"valid\": %ld, \"malformed\": %ld, \"oversized\": %ld, \"answered_ok\": %ld, "
                "\"seconds\": %.1f, \"requests_per_second\": %.0f, \"latency_us\": {\"p50\": %.1f, \"p99\": %.1f, "
                "\"max\": %.1f}, "
                "\"rss_kib\": {\"after_warmup\": %ld, \"end\": %ld, \"peak_sampled\": %ld, \"warmup_requests\": %ld}}",
                requests, mix.valid, mix.malformed, mix.oversized, ok_answers, seconds,
                static_cast<double>(requests) / seconds, static_cast<double>(q(0.5)), static_cast<double>(q(0.99)),
                static_cast<double>(sorted.back()), rss_start, rss_end, rss_peak, warmup);
  // The RSS samples, every 100,000 requests after the warm-up: a leak shows as a slope.
  std::string trace = "[";
  for (const auto& [i, r] : rss_trace)
    trace += (trace.size() > 1 ? ", [" : "[") + std::to_string(i) + ", " + std::to_string(r) + "]";
  trace += "]";
  std::string out(json);
  out.insert(out.size() - 2, ", \"samples\": " + trace);
  std::printf("%s\n", out.c_str());
  if (!report.empty()) std::ofstream(report) << out << "\n";
  // Flat memory: the end is within 4 MiB (allocator slack) of the level after the warm-up.
  if (rss_end > rss_start + 4096)
    fail("RSS grew from " + std::to_string(rss_start) + " KiB to " + std::to_string(rss_end) + " KiB");
  return 0;
}
