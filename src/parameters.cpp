#include "meshdenoise/parameters.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "meshdenoise/errors.h"

namespace meshdenoise {

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo = min_open ? v > min : v >= min;
  const bool hi = max_open ? v < max : v <= max;
  return lo && hi;
}

std::string Range::text() const {
  return std::string(min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) +
         (max_open ? ")" : "]");
}

std::string snake_name(std::string_view name) {
  std::string out(name);
  for (char& c : out)
    if (c == '-') c = '_';
  return out;
}

std::string format_number(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  char buf[32];
  if (value == std::floor(value) && std::abs(value) < 1e6) {
    std::snprintf(buf, sizeof buf, "%.0f", value);
    return buf;
  }
  // Shortest text that reads back as the same double, then "1e+08" -> "1e8".
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  std::string s = buf;
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent.erase(0, exponent.find_first_not_of("+-0"));
    s = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return s;
}

std::string format_value(const ParameterValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return format_number(*d);
  if (const auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  return std::get<std::string>(value);
}

namespace {

[[noreturn]] void fail(const ParameterInfo& info, std::string_view owner, const std::string& what) {
  throw InvalidParameterError(std::string(owner) + ": " + std::string(info.name) + " " + what);
}

std::string choices_text(const ParameterInfo& info) {
  std::string out;
  for (std::size_t i = 0; i < info.choices.size(); ++i) {
    if (i) out += i + 1 == info.choices.size() ? " or " : ", ";
    out += info.choices[i];
  }
  return out;
}

}  // namespace

void check_parameter_value(const ParameterInfo& info, const ParameterValue& value,
                           std::string_view owner) {
  switch (info.kind) {
    case ParameterKind::Real:
    case ParameterKind::Integer: {
      const double* d = std::get_if<double>(&value);
      if (!d) fail(info, owner, "takes a number, got " + format_value(value));
      if (!info.range.contains(*d))
        fail(info, owner, "= " + format_number(*d) + " is out of range " + info.range.text());
      if (info.kind == ParameterKind::Integer && *d != std::floor(*d))
        fail(info, owner, "= " + format_number(*d) + " is not an integer");
      return;
    }
    case ParameterKind::Flag:
      if (!std::holds_alternative<bool>(value))
        fail(info, owner, "takes true or false, got " + format_value(value));
      return;
    case ParameterKind::Choice: {
      const std::string* s = std::get_if<std::string>(&value);
      bool known = false;
      if (s)
        for (std::string_view c : info.choices) known = known || c == *s;
      if (!known)
        fail(info, owner, "= '" + format_value(value) + "' is not " + choices_text(info));
      return;
    }
  }
}

ParameterValue parse_parameter_value(const ParameterInfo& info, std::string_view text,
                                     std::string_view owner) {
  ParameterValue value;
  switch (info.kind) {
    case ParameterKind::Real:
    case ParameterKind::Integer: {
      double d = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, d);
      if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(d))
        fail(info, owner, "= '" + std::string(text) + "' is not a number");
      value = d;
      break;
    }
    case ParameterKind::Flag:
      if (text == "true" || text == "yes" || text == "1") value = true;
      else if (text == "false" || text == "no" || text == "0") value = false;
      else fail(info, owner, "= '" + std::string(text) + "' is not true or false");
      break;
    case ParameterKind::Choice:
      value = std::string(text);
      break;
  }
  check_parameter_value(info, value, owner);
  return value;
}

}  // namespace meshdenoise
