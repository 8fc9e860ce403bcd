#include "meshdenoise_tools/json.h"

#include <cmath>
#include <cstdio>

namespace meshdenoise::tools {

std::string json_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out += '"';
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;  // UTF-8 bytes pass through unchanged
        }
    }
  }
  out += '"';
  return out;
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

JsonObject& JsonObject::add(std::string_view key, double value) {
  members_.emplace_back(std::string(key), json_number(value));
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, int value) {
  members_.emplace_back(std::string(key), std::to_string(value));
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, std::uint64_t value) {
  members_.emplace_back(std::string(key), std::to_string(value));
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, bool value) {
  members_.emplace_back(std::string(key), value ? "true" : "false");
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, std::string_view value) {
  members_.emplace_back(std::string(key), json_escape(value));
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, const std::optional<double>& value) {
  members_.emplace_back(std::string(key), value ? json_number(*value) : "null");
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, const JsonObject& value) {
  members_.emplace_back(std::string(key), value.str());
  return *this;
}
JsonObject& JsonObject::add(std::string_view key, const std::vector<JsonObject>& items) {
  std::string text = "[";
  for (std::size_t i = 0; i < items.size(); ++i) text += (i ? ", " : "") + items[i].str();
  members_.emplace_back(std::string(key), text + "]");
  return *this;
}
JsonObject& JsonObject::add_null(std::string_view key) {
  members_.emplace_back(std::string(key), "null");
  return *this;
}

std::string JsonObject::str() const {
  std::string out = "{";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    if (i) out += ", ";
    out += json_escape(members_[i].first);
    out += ": ";
    out += members_[i].second;
  }
  out += '}';
  return out;
}

}  // namespace meshdenoise::tools
