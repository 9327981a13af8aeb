// Fuzzes the problem reader and the planner's set-up on hostile problem files: any bytes must
// end in a ProblemSpec or one InputError, and a spec the reader accepts must either build a
// Planner (corridor geometry, layout, initial guess) or raise InputError. Nothing else may
// escape, crash, leak or trip a sanitizer.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "planner/planner.hpp"
#include "fuzz/fuzz_support.hpp"
#include "io/json_file.hpp"
#include "io/problem_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omnitraj;
  fuzz::init_once();
  const std::string text(reinterpret_cast<const char*>(data), size);
  ProblemSpec spec;
  try {
    spec = parse_problem(parse_json_text(text, "fuzz.json"), "fuzz.json", "");
  } catch (const InputError&) {
    return 0;
  }
  if (!spec.plugins.empty()) return 0;  // would load arbitrary shared libraries
  try {
    Planner planner(spec);
    (void)planner.initial_guess();
  } catch (const InputError&) {
  }
  return 0;
}
