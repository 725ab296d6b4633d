// Fuzz target: `spd_app replay`'s inputs (envs/replay.hpp): STATE.json and ACTIONS.csv (the
// input cut in two) and num_prey from the first byte. Either std::runtime_error, or a trace of
// one row per entity and step (step 0 the start state) whose TRACE.csv the app's own CSV reader
// reads back with the same shape.
#include <string>

#include "cli/errors.hpp"
#include "cli/plot.hpp"
#include "envs/replay.hpp"
#include "fuzz_app_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int num_prey = data[0] % 4;
  const auto parts = spd_fuzz::split_parts(data + 1, size - 1, 2);
  spd::envs::MpeTrace trace;
  std::size_t steps = 0;
  try {
    const spd::envs::MpeStartState start = spd::envs::parse_mpe_state_json(parts[0]);
    const auto actions = spd::envs::parse_mpe_actions_csv(parts[1], int(start.agent_pos.size()));
    steps = actions.size();
    trace = spd::envs::replay_mpe(start, actions, num_prey);
    spd_fuzz::require(trace.num_predators + trace.num_prey == int(start.agent_pos.size()) &&
                          trace.num_landmarks == int(start.landmark_pos.size()),
                      "replay: the trace's entities differ from the start state's");
  } catch (const std::runtime_error&) {
    return 0;
  }
  const std::size_t entities = std::size_t(trace.num_predators + trace.num_prey + trace.num_landmarks);
  spd_fuzz::require(trace.rows.size() == (steps + 1) * entities, "replay: not one row per entity and step");
  try {
    const spd::cli::CsvTable t = spd::cli::parse_csv(spd::envs::format_mpe_trace_csv(trace), "TRACE.csv");
    spd_fuzz::require(t.columns.size() == 7 && t.rows.size() == trace.rows.size(),
                      "TRACE.csv does not read back with one row per trace row");
  } catch (const spd::cli::UsageError& e) {
    spd_fuzz::fail(std::string("TRACE.csv does not read back: ") + e.what());
  }
  return 0;
}
