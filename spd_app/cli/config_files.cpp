// Configuration files in (TOML, JSON) and out (the resolved TOML, the key listing).
#include <algorithm>
#include <cctype>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "cli/config.hpp"

namespace spd::cli {

namespace {

std::string read_whole_file(const std::filesystem::path& file, const std::string& origin) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw UsageError(origin + ": is a directory, not a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UsageError(origin + ": cannot open (does it exist?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw UsageError(origin + ": read error");
  return text.str();
}

std::string join_key(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

// An empty table under an unknown name would otherwise pass unnoticed ([qmixx] with nothing in
// it yet); a non-empty one is reported through its keys, which get the better suggestions.
void check_empty_table(const std::string& key, bool empty, const std::string& origin) {
  if (!empty) return;
  for (const ConfigKey& k : config_keys())
    if (k.name.rfind(key + ".", 0) == 0) return;
  throw UsageError(origin + ": " + unknown_key_message(key));
}

void add_leaf(std::vector<Assignment>& out, const std::string& key, RawValue value, const std::string& origin) {
  if (!find_key(key)) throw UsageError(origin + ": " + unknown_key_message(key));
  out.push_back(Assignment{key, std::move(value), origin});
}

void walk_toml(const toml::table& table, const std::string& prefix, const std::string& origin,
               std::vector<Assignment>& out) {
  for (const auto& [k, node] : table) {
    const std::string key = join_key(prefix, k.str());
    if (const toml::table* sub = node.as_table(); sub && !find_key(key)) {
      check_empty_table(key, sub->empty(), origin);
      walk_toml(*sub, key, origin, out);
      continue;
    }
    RawValue value;
    if (const auto* b = node.as_boolean()) value = RawValue::of_bool(b->get());
    else if (const auto* i = node.as_integer()) value = RawValue::of_integer(i->get());
    else if (const auto* f = node.as_floating_point()) value = RawValue::of_float(f->get());
    else if (const auto* s = node.as_string()) value = RawValue::of_string(s->get());
    else if (node.is_array()) value = RawValue::of_other("an array");
    else if (node.is_table()) value = RawValue::of_other("a table");
    else value = RawValue::of_other("a date/time");
    add_leaf(out, key, std::move(value), origin);
  }
}

void walk_json(const nlohmann::json& object, const std::string& prefix, const std::string& origin,
               std::vector<Assignment>& out) {
  for (const auto& [k, node] : object.items()) {
    const std::string key = join_key(prefix, k);
    if (node.is_object() && !find_key(key)) {
      check_empty_table(key, node.empty(), origin);
      walk_json(node, key, origin, out);
      continue;
    }
    RawValue value;
    if (node.is_boolean()) {
      value = RawValue::of_bool(node.get<bool>());
    } else if (node.is_number_unsigned()) {
      const auto u = node.get<std::uint64_t>();
      // Beyond long long only run.seed can take it; its text form keeps every digit.
      value = u > static_cast<std::uint64_t>(std::numeric_limits<long long>::max())
                  ? RawValue::of_text(std::to_string(u))
                  : RawValue::of_integer(static_cast<long long>(u));
    } else if (node.is_number_integer()) {
      value = RawValue::of_integer(node.get<long long>());
    } else if (node.is_number_float()) {
      value = RawValue::of_float(node.get<double>());
    } else if (node.is_string()) {
      value = RawValue::of_string(node.get<std::string>());
    } else if (node.is_array()) {
      value = RawValue::of_other("an array");
    } else if (node.is_object()) {
      value = RawValue::of_other("an object");
    } else {
      value = RawValue::of_other("null");
    }
    add_leaf(out, key, std::move(value), origin);
  }
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

}  // namespace

std::vector<Assignment> read_config_file(const std::filesystem::path& file) {
  const std::string origin = "config file '" + file.string() + "'";
  const std::string ext = lower_extension(file);
  if (ext != ".toml" && ext != ".json")
    throw UsageError(origin + ": unknown format '" + ext + "' (expected a .toml or .json file)");
  const std::string text = read_whole_file(file, origin);
  std::vector<Assignment> out;
  if (ext == ".toml") {
    toml::table table;
    try {
      table = toml::parse(text, file.string());
    } catch (const toml::parse_error& e) {
      const auto& where = e.source().begin;
      throw UsageError(origin + ": line " + std::to_string(where.line) + ", column " + std::to_string(where.column) +
                       ": " + std::string(e.description()));
    }
    walk_toml(table, "", origin, out);
  } else {
    nlohmann::json json;
    try {
      json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
    } catch (const nlohmann::json::exception& e) {
      // parse_error, and out_of_range for a number beyond double (1e400: found by
      // tests/fuzz/app/fuzz_app_config, docs/reliability.md)
      throw UsageError(origin + ": " + e.what());
    }
    if (!json.is_object()) throw UsageError(origin + ": the top level must be an object of keys");
    walk_json(json, "", origin, out);
  }
  return out;
}

std::string dump_toml(const AppConfig& config) {
  std::string out =
      "# spd_app configuration, resolved: every key with its value. `spd_app config --list`\n"
      "# documents the keys. Read back, env.preset is applied first and the mpe.* keys below\n"
      "# then set every mpe value, so this file stands on its own.\n";
  const auto& keys = config_keys();
  std::size_t i = 0;
  while (i < keys.size()) {
    const std::string section = keys[i].name.substr(0, keys[i].name.find('.'));
    std::size_t end = i;
    std::vector<std::string> lines;
    std::size_t width = 0;
    while (end < keys.size() && keys[end].name.rfind(section + ".", 0) == 0) {
      lines.push_back(keys[end].name.substr(section.size() + 1) + " = " + toml_literal(keys[end].get(config)));
      width = std::max(width, lines.back().size());
      ++end;
    }
    width = std::min<std::size_t>(width, 44);
    out += "\n[" + section + "]\n";
    for (std::size_t j = i; j < end; ++j) out += pad(lines[j - i], width) + "  # " + keys[j].doc + "\n";
    i = end;
  }
  return out;
}

std::string list_keys(bool markdown) {
  const AppConfig defaults;
  const auto& keys = config_keys();
  std::string out;
  if (markdown) {
    out += "| key | type | default | description |\n|---|---|---|---|\n";
    for (const ConfigKey& k : keys) {
      std::string type = type_label(k);
      std::string escaped;
      for (const char c : type) escaped += c == '|' ? std::string("\\|") : std::string(1, c);
      std::string value = format_value(k.get(defaults));
      out += "| `" + k.name + "` | " + escaped + " | " + (value.empty() ? "(empty)" : "`" + value + "`") + " | " +
             k.doc + " |\n";
    }
    return out;
  }
  std::size_t wk = 3, wt = 4, wd = 7;
  for (const ConfigKey& k : keys) {
    wk = std::max(wk, k.name.size());
    wt = std::max(wt, type_label(k).size());
    wd = std::max(wd, format_value(k.get(defaults)).size());
  }
  out += pad("key", wk) + "  " + pad("type", wt) + "  " + pad("default", wd) + "  description\n";
  for (const ConfigKey& k : keys) {
    std::string value = format_value(k.get(defaults));
    if (value.empty()) value = "\"\"";
    out += pad(k.name, wk) + "  " + pad(type_label(k), wt) + "  " + pad(value, wd) + "  " + k.doc + "\n";
  }
  out += "\nmpe.* defaults are those of env.preset = " + defaults.env.preset +
         "; setting env.preset resets every mpe.* key before explicit ones apply.\n";
  return out;
}

}  // namespace spd::cli
