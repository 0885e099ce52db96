// Reading options structs from JSON objects (private to the library; used by the model and
// optimiser factories): strict keys, and typed reads whose errors name the key.
#pragma once

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detail {

/// Throws ValueError if `j` is not an object or has a key outside `allowed`; `what` names the
/// object ("ggcnn2 options").
inline void check_keys(const nlohmann::json& j, const std::vector<std::string>& allowed,
                       const std::string& what) {
  if (!j.is_object()) throw ValueError(what + " must be a JSON object, not " + j.dump());
  for (const auto& item : j.items())
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
      throw ValueError(what + ": unknown option '" + item.key() + "'");
}

/// Reads j[key] into `value` when present (else leaves the default).
template <typename T>
void read_option(const nlohmann::json& j, const char* key, T& value, const std::string& what) {
  if (!j.contains(key)) return;
  try {
    value = j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw ValueError(what + ": option '" + key + "' has the wrong type: " + j.at(key).dump());
  }
}

/// Parses `text` ("" means {}), with a ValueError naming `what` on bad JSON.
inline nlohmann::json parse_options(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text.empty() ? "{}" : text);
  } catch (const nlohmann::json::exception& e) {
    throw ValueError(what + " are not valid JSON: " + e.what());
  }
}

}  // namespace vqgrasp::detail
