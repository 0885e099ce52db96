// Reading options structs from JSON objects (private to the library; used by the model and
// optimiser factories and the training options): strict keys, typed reads that take a value
// only of exactly the type asked for, bounded sizes, and errors that name the key.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detail {

template <typename T>
struct is_std_array : std::false_type {};
template <typename U, std::size_t N>
struct is_std_array<std::array<U, N>> : std::true_type {};

/// Throws ValueError if `j` is not an object or has a key outside `allowed`; `what` names the
/// object ("ggcnn2 options").
inline void check_keys(const nlohmann::json& j, const std::vector<std::string>& allowed,
                       const std::string& what) {
  if (!j.is_object()) throw ValueError(what + " must be a JSON object, not " + j.dump());
  for (const auto& item : j.items())
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
      throw ValueError(what + ": unknown option '" + item.key() + "'");
}

/// Whether `v` holds a T exactly: an integral T takes only a JSON integer within its range (a
/// float such as 1e300 cast to an integer is undefined behaviour, and a large integer would
/// wrap), a floating T any number, a std::array one of the same length; other types are left
/// to nlohmann's own checks.
template <typename T>
bool holds(const nlohmann::json& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v.is_boolean();
  } else if constexpr (std::is_integral_v<T>) {
    if (v.is_number_unsigned())
      return v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max());
    if (!v.is_number_integer()) return false;
    const std::int64_t x = v.get<std::int64_t>();
    return (std::is_signed_v<T> || x >= 0) &&
           (!std::is_signed_v<T> ||
            (x >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
             x <= static_cast<std::int64_t>(std::numeric_limits<T>::max())));
  } else if constexpr (std::is_floating_point_v<T>) {
    return v.is_number();
  } else if constexpr (is_std_array<T>::value) {
    if (!v.is_array() || v.size() != std::tuple_size_v<T>) return false;
    return std::all_of(v.begin(), v.end(),
                       [](const nlohmann::json& e) { return holds<typename T::value_type>(e); });
  } else {
    return true;
  }
}

/// `v` as a T, or ValueError naming `what` when it does not hold one (see holds).
template <typename T>
T get_exactly(const nlohmann::json& v, const std::string& what) {
  if (!holds<T>(v)) throw ValueError(what + " has the wrong type: " + v.dump());
  try {
    return v.get<T>();
  } catch (const nlohmann::json::exception&) {
    throw ValueError(what + " has the wrong type: " + v.dump());
  }
}

/// Reads j[key] into `value` when present (else leaves the default).
template <typename T>
void read_option(const nlohmann::json& j, const char* key, T& value, const std::string& what) {
  if (j.contains(key)) value = get_exactly<T>(j.at(key), what + ": option '" + key + "'");
}

/// read_option for a size or count (or an array of them), each in [low, high]: what a file may
/// ask of a model is bounded, so that no option makes it allocate without limit.
template <typename T>
void read_size_option(const nlohmann::json& j, const char* key, T& value, std::int64_t low,
                      std::int64_t high, const std::string& what) {
  read_option(j, key, value, what);
  const auto check = [&](std::int64_t v) {
    if (v < low || v > high)
      throw ValueError(what + ": option '" + key + "' must be in " + std::to_string(low) + ".." +
                       std::to_string(high) + ", not " + std::to_string(v));
  };
  if constexpr (is_std_array<T>::value) {
    for (const auto v : value) check(v);
  } else {
    check(value);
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
