// The project's one JSON reader: the web view's control messages, summary.json read back by the
// report, and the tests that read /api/info and state messages back. RFC 8259: objects, arrays,
// strings (all escapes, \u surrogate pairs to UTF-8), numbers, true/false/null. Nesting deeper
// than 64 is refused.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hils::config {

struct JsonValue {
  // Declared here, defaulted in the .cc: a member vector of pair<string, JsonValue> needs the
  // type complete when the special members are defined (clang with libstdc++ refuses the
  // implicit ones, defined inside the class).
  JsonValue();
  JsonValue(const JsonValue&);
  JsonValue(JsonValue&&) noexcept;
  JsonValue& operator=(const JsonValue&);
  JsonValue& operator=(JsonValue&&) noexcept;
  ~JsonValue();

  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> array;
  std::vector<std::pair<std::string, JsonValue>> object;  // in document order

  bool is_null() const { return kind == Kind::kNull; }
  bool is_number() const { return kind == Kind::kNumber; }
  bool is_string() const { return kind == Kind::kString; }
  bool is_array() const { return kind == Kind::kArray; }
  bool is_object() const { return kind == Kind::kObject; }
  /// Member `key` of an object (the first one if repeated); nullptr if absent or not an object.
  const JsonValue* Get(std::string_view key) const;
};

/// Parses a whole document (surrounding whitespace allowed). nullopt and `*error` (with the
/// byte offset) when it is not valid JSON.
std::optional<JsonValue> ParseJson(std::string_view text, std::string* error = nullptr);

}  // namespace hils::config
