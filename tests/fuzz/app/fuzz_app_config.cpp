// Fuzz target: configuration loading (cli/config.hpp): a TOML file, a JSON file, or key=value
// overrides one per line, chosen by the first byte. Either spd::cli::UsageError, or a
// configuration that validates and survives dump_toml -> read_config_file -> resolve_config
// unchanged (what a resumed run reads back from its config.toml).
#include <string>
#include <vector>

#include "cli/config.hpp"
#include "cli/errors.hpp"
#include "fuzz_app_input.hpp"

namespace cli = spd::cli;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int mode = data[0] % 3;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto& dir = spd_fuzz::scratch_dir();
  cli::AppConfig config;
  try {
    std::vector<cli::Assignment> assignments;
    if (mode == 2) {
      std::size_t at = 0;
      while (at <= text.size()) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        const std::string line = text.substr(at, end - at);
        if (!line.empty()) assignments.push_back(cli::parse_override(line));
        at = end + 1;
      }
    } else {
      const auto file = dir / (mode == 0 ? "in.toml" : "in.json");
      spd_fuzz::write_file(file, text);
      assignments = cli::read_config_file(file);
    }
    config = cli::resolve_config(assignments);
    cli::require_valid(config);
  } catch (const cli::UsageError&) {
    return 0;
  }
  // A valid configuration: what dump_toml writes reads back to the same values.
  const auto again = dir / "dump.toml";
  spd_fuzz::write_file(again, cli::dump_toml(config));
  try {
    const cli::AppConfig back = cli::resolve_config(cli::read_config_file(again));
    const std::vector<std::string> changed = cli::config_differences(config, back);
    if (!changed.empty()) spd_fuzz::fail("dump_toml round trip changed " + changed.front());
  } catch (const cli::UsageError& e) {
    spd_fuzz::fail(std::string("dump_toml of a valid configuration does not read back: ") + e.what());
  }
  return 0;
}
