// Typed, validated access to one JSON object (a penalty's parameters, a settings block),
// with errors that name the file and the field.
#pragma once

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/types.hpp"

namespace omnitraj {

class Params {
 public:
  Params(const nlohmann::json& object, std::string file, std::string path)
      : j_(object), file_(std::move(file)), path_(std::move(path)) {}

  bool has(const std::string& key) const { return j_.is_object() && j_.contains(key); }
  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw InputError(file_, field(key), problem);
  }

  double number(const std::string& key, double fallback) const {
    if (!has(key)) return fallback;
    return number_at(key);
  }
  double required_number(const std::string& key) const {
    if (!has(key)) fail(key, "is required");
    return number_at(key);
  }
  double positive(const std::string& key, double fallback) const {
    double v = number(key, fallback);
    if (!(v > 0.0)) fail(key, "must be > 0 (got " + to_string(v) + ")");
    return v;
  }
  double non_negative(const std::string& key, double fallback) const {
    double v = number(key, fallback);
    if (!(v >= 0.0)) fail(key, "must be >= 0 (got " + to_string(v) + ")");
    return v;
  }
  bool boolean(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const auto& v = j_.at(key);
    if (!v.is_boolean()) fail(key, "must be true or false");
    return v.get<bool>();
  }
  Vec3 vec3(const std::string& key, const Vec3& fallback) const {
    if (!has(key)) return fallback;
    const auto& a = j_.at(key);
    if (!a.is_array() || a.size() != 3)
      fail(key, "must be an array of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
      if (!a[i].is_number()) fail(key, "must be an array of 3 numbers");
      v[i] = a[i].get<double>();
      if (!std::isfinite(v[i])) fail(key, "must be finite");
    }
    return v;
  }
  // Rejects keys outside `known` (plus the keys every term has: type, weight, enabled), so a
  // typo such as "maxx" is an error instead of a silently ignored default.
  void allow_only(std::initializer_list<const char*> known) const {
    if (!j_.is_object()) return;
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      const std::string& key = it.key();
      if (key == "type" || key == "weight" || key == "enabled") continue;
      bool ok = false;
      for (const char* k : known) ok = ok || key == k;
      if (!ok) {
        std::string list = "type, weight, enabled";
        for (const char* k : known) list += std::string(", ") + k;
        fail(key, "is not a known key (known: " + list + ")");
      }
    }
  }
  const nlohmann::json& json() const { return j_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  double number_at(const std::string& key) const {
    const auto& v = j_.at(key);
    if (!v.is_number()) fail(key, "must be a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(key, "must be finite");
    return d;
  }
  static std::string to_string(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
  const nlohmann::json& j_;
  std::string file_, path_;
};

}  // namespace omnitraj
