// libFuzzer target: the PDDL reader and the task planner. The input is a domain, optionally
// followed by a NUL byte and a problem; a problem that parses is planned with a small state
// limit (so the fuzzer explores the grounding and the search, not the run time). Everything
// must return or throw gnnav::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gnnav/common/error.h"
#include "gnnav/runtime/pddl.h"
#include "gnnav/runtime/task_planner.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const size_t nul = all.find('\0');
  try {
    const auto domain = gnnav::runtime::pddl::parse_domain(all.substr(0, nul), "fuzz-domain.pddl");
    if (nul == std::string_view::npos) return 0;
    const auto problem = gnnav::runtime::pddl::parse_problem(all.substr(nul + 1), "fuzz-problem.pddl", domain);
    // Bounded grounding: few objects and parameters.
    if (problem.objects.size() > 12) return 0;
    for (const auto& a : domain.actions)
      if (a.parameters.size() > 4) return 0;
    gnnav::runtime::TaskPlannerOptions o;
    o.max_states = 2000;
    gnnav::runtime::plan_task(domain, problem, o);
  } catch (const gnnav::Error&) {
  }
  return 0;
}
