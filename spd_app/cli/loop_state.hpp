#pragma once
// loop.json, the training loop's part of a checkpoint: where the metrics rows and checkpoints
// stood and the wall time so far, with the task's own fields (its statistics since the last
// row) beside them in the same object. One codec for train, pretrain and finetune; the layout is
// the one each command wrote when it had its own loop, so their older checkpoints resume.
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace spd::cli {

struct LoopCounters {
  long long last_row_t = 0, last_ckpt_t = 0;  // t_env of the last metrics row / checkpoint
  std::size_t metrics_rows = 0;                // rows the checkpoint counts (the rest is dropped on resume)
  double elapsed_s = 0.0;                      // wall time of the run so far, over all its processes
};

// task_fields: the task's fields (an object); the counters' names are reserved.
std::string encode_loop_state(const LoopCounters& counters, const nlohmann::json& task_fields);

// Parses text, hands the whole object to read_task_fields and returns the counters. Throws
// std::runtime_error "checkpoint: loop.json is corrupt: ..." on bad JSON, a missing counter, or
// whatever read_task_fields throws.
LoopCounters decode_loop_state(const std::string& text,
                               const std::function<void(const nlohmann::json&)>& read_task_fields);

// A double that may be NaN (a mean over nothing) as JSON: null when not finite, and back.
nlohmann::json json_number(double v);
double number_or_nan(const nlohmann::json& v);

}  // namespace spd::cli
