// A minimal JSON writer for the tool's --json output (one object per command).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace vela::cli {

inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// Numbers round-trip (17 significant digits); NaN and infinity become null.
inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Builds {"a": 1, "b": "x"} one field at a time.
class JsonObject {
 public:
  JsonObject& raw(const std::string& key, const std::string& json) {
    body_ += (body_.empty() ? "" : ", ") + json_string(key) + ": " + json;
    return *this;
  }
  JsonObject& add(const std::string& key, double v) { return raw(key, json_number(v)); }
  JsonObject& add(const std::string& key, const std::string& v) { return raw(key, json_string(v)); }
  JsonObject& add(const std::string& key, const char* v) { return raw(key, json_string(v)); }
  JsonObject& add_bool(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

}  // namespace vela::cli
