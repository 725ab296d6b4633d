#include "cli/loop_state.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace spd::cli {

namespace {
constexpr const char* kCounters[] = {"version", "last_row_t", "last_ckpt_t", "metrics_rows", "elapsed_s"};
}

std::string encode_loop_state(const LoopCounters& c, const nlohmann::json& task_fields) {
  if (!task_fields.is_object() && !task_fields.is_null())
    throw std::invalid_argument("encode_loop_state: the task's fields must be a JSON object");
  for (const char* name : kCounters)
    if (task_fields.contains(name))
      throw std::invalid_argument(std::string("encode_loop_state: the task may not write the field '") + name + "'");
  nlohmann::json j = task_fields.is_null() ? nlohmann::json::object() : task_fields;
  j["version"] = 1;
  j["last_row_t"] = c.last_row_t;
  j["last_ckpt_t"] = c.last_ckpt_t;
  j["metrics_rows"] = c.metrics_rows;
  j["elapsed_s"] = c.elapsed_s;
  return j.dump(2);
}

LoopCounters decode_loop_state(const std::string& text,
                               const std::function<void(const nlohmann::json&)>& read_task_fields) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    LoopCounters c;
    c.last_row_t = j.at("last_row_t");
    c.last_ckpt_t = j.at("last_ckpt_t");
    c.metrics_rows = j.at("metrics_rows");
    c.elapsed_s = j.at("elapsed_s");
    read_task_fields(j);
    return c;
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("checkpoint: loop.json is corrupt: ") + e.what());
  }
}

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

double number_or_nan(const nlohmann::json& v) {
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

}  // namespace spd::cli
