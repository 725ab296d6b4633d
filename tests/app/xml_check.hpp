#pragma once
// Checks on the SVG text spd_app writes: counting occurrences and a small XML
// well-formedness test.
#include <cctype>
#include <string>
#include <vector>

namespace spd::test {

inline std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A small XML well-formedness check: one root, every tag closed in order, attributes quoted,
// only the five predefined entities.
inline bool well_formed(const std::string& xml, std::string* why) {
  std::vector<std::string> open;
  std::size_t i = 0, roots = 0;
  if (xml.rfind("<?xml", 0) == 0) i = xml.find("?>") + 2;
  while (i < xml.size()) {
    if (xml[i] == '&') {
      const auto end = xml.find(';', i);
      const std::string entity = xml.substr(i, end == std::string::npos ? 0 : end - i + 1);
      if (entity != "&amp;" && entity != "&lt;" && entity != "&gt;" && entity != "&quot;" && entity != "&apos;") {
        *why = "bad entity at " + std::to_string(i);
        return false;
      }
      i = end + 1;
      continue;
    }
    if (xml[i] != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(xml[i]))) {
        *why = "text outside the root at " + std::to_string(i);
        return false;
      }
      ++i;
      continue;
    }
    // A tag: scan to '>' outside quotes.
    std::size_t j = i + 1;
    char quote = 0;
    while (j < xml.size() && (quote || xml[j] != '>')) {
      if (quote && xml[j] == quote) quote = 0;
      else if (!quote && (xml[j] == '"' || xml[j] == '\'')) quote = xml[j];
      else if (!quote && xml[j] == '<') {
        *why = "'<' inside a tag at " + std::to_string(j);
        return false;
      }
      ++j;
    }
    if (j >= xml.size()) {
      *why = "unterminated tag";
      return false;
    }
    const std::string tag = xml.substr(i + 1, j - i - 1);
    if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1)) {
        *why = "mismatched </" + tag.substr(1) + ">";
        return false;
      }
      open.pop_back();
    } else {
      const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
      if (open.empty()) ++roots;
      if (tag.back() != '/') open.push_back(name);
      // Every attribute has a quoted value.
      for (std::size_t eq = tag.find('='); eq != std::string::npos; eq = tag.find('=', eq + 1)) {
        std::size_t k = eq + 1;
        bool inside = false;
        char q = 0;
        for (std::size_t m = 0; m < eq; ++m) {  // '=' inside an earlier quoted value does not count
          if (q && tag[m] == q) q = 0;
          else if (!q && (tag[m] == '"' || tag[m] == '\'')) q = tag[m];
        }
        inside = q != 0;
        if (!inside && (k >= tag.size() || (tag[k] != '"' && tag[k] != '\''))) {
          *why = "unquoted attribute in <" + name + ">";
          return false;
        }
      }
    }
    i = j + 1;
  }
  if (!open.empty()) {
    *why = "unclosed <" + open.back() + ">";
    return false;
  }
  if (roots != 1) {
    *why = "expected one root element";
    return false;
  }
  return true;
}

inline bool well_formed(const std::string& xml) {
  std::string why;
  return well_formed(xml, &why);
}

}  // namespace spd::test
