#include "io/actuators_json.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/input_limits.hpp"

namespace omnitraj {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxRotors = 64;

class Fields {
 public:
  Fields(const std::string& file) : file_(file) {}
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file_, field, problem);
  }
  void only(const json& v, const std::string& field, std::initializer_list<const char*> keys) const {
    for (auto it = v.begin(); it != v.end(); ++it) {
      bool known = false;
      std::string list;
      for (const char* k : keys) {
        known = known || it.key() == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!known) fail(field + "." + it.key().substr(0, 64), "unknown key (known: " + list + ")");
    }
  }
  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "must be finite");
    return d;
  }
  Vec3 vec3(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3) fail(field, "must be an array of 3 numbers");
    return Vec3(number(v[0], field + "[0]"), number(v[1], field + "[1]"), number(v[2], field + "[2]"));
  }
  void range(const json& v, const std::string& field, double& lo, double& hi) const {
    if (!v.is_array() || v.size() != 2) fail(field, "must be [min, max]");
    lo = number(v[0], field + "[0]");
    hi = number(v[1], field + "[1]");
  }

 private:
  const std::string& file_;
};

Rotor read_rotor(const Fields& r, const json& v, const std::string& f) {
  if (!v.is_object()) r.fail(f, "must be an object");
  r.only(v, f, {"position", "direction", "tilt_axis", "tilt_range", "thrust_range",
                "thrust_coefficient", "drag_ratio", "spin"});
  Rotor rotor;
  if (!v.contains("position")) r.fail(f + ".position", "is required");
  rotor.position = r.vec3(v["position"], f + ".position");
  if (!v.contains("direction")) r.fail(f + ".direction", "is required");
  rotor.direction = r.vec3(v["direction"], f + ".direction");
  if (!v.contains("thrust_range")) r.fail(f + ".thrust_range", "is required ([f_min, f_max], N)");
  r.range(v["thrust_range"], f + ".thrust_range", rotor.f_min, rotor.f_max);
  if (v.contains("tilt_axis")) {
    rotor.tilting = true;
    rotor.tilt_axis = r.vec3(v["tilt_axis"], f + ".tilt_axis");
    if (!v.contains("tilt_range")) r.fail(f + ".tilt_range", "is required with tilt_axis ([min, max], rad)");
    r.range(v["tilt_range"], f + ".tilt_range", rotor.tilt_min, rotor.tilt_max);
  } else if (v.contains("tilt_range")) {
    r.fail(f + ".tilt_range", "needs tilt_axis (a rotor without one does not tilt)");
  }
  if (v.contains("thrust_coefficient")) rotor.thrust_coefficient = r.number(v["thrust_coefficient"], f + ".thrust_coefficient");
  if (v.contains("drag_ratio")) rotor.drag_ratio = r.number(v["drag_ratio"], f + ".drag_ratio");
  if (v.contains("spin")) {
    const double s = r.number(v["spin"], f + ".spin");
    if (s != 1.0 && s != -1.0) r.fail(f + ".spin", "must be 1 (counter-clockwise seen from above the thrust direction) or -1");
    rotor.spin = static_cast<int>(s);
  }
  return rotor;
}

// Allocation's "rotors[2].position: problem" as InputError(file, field.rotors[2].position, problem).
void validate(const Actuators& a, const Fields& r, const std::string& field) {
  try {
    const Allocation check(a);
    (void)check;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const auto colon = what.find(": ");
    if (colon == std::string::npos) r.fail(field, what);
    r.fail(field + "." + what.substr(0, colon), what.substr(colon + 2));
  }
}

}  // namespace

Actuators actuators_from_json(const json& v, const std::string& file, const std::string& field) {
  const Fields r(file);
  Actuators a;
  const auto preset = [&](const json& name, const std::string& f) {
    if (!name.is_string()) r.fail(f, "must be a preset name");
    try {
      return actuator_preset(name.get<std::string>().substr(0, kMaxNameLength));
    } catch (const std::invalid_argument& e) {
      r.fail(f, e.what());
    }
  };
  if (v.is_string()) {
    a = preset(v, field);
    validate(a, r, field);
    return a;
  }
  if (!v.is_object()) r.fail(field, "must be a preset name or an object (preset with overrides, or rotors)");
  r.only(v, field, {"preset", "rotors", "f_min", "f_max", "tilt_min", "tilt_max", "drag_ratio",
                    "thrust_coefficient", "tilt_rate_limit", "motor_time_constant"});
  if (v.contains("rotors")) {
    for (const char* k : {"f_min", "f_max", "tilt_min", "tilt_max", "drag_ratio", "thrust_coefficient"})
      if (v.contains(k))
        r.fail(field + "." + k, "overrides a preset's rotors; with \"rotors\" give it per rotor");
    const json& rotors = v["rotors"];
    if (!rotors.is_array() || rotors.empty()) r.fail(field + ".rotors", "must be a non-empty array of rotors");
    if (rotors.size() > kMaxRotors)
      r.fail(field + ".rotors", fmt::format("has {} rotors, more than the {} allowed", rotors.size(), kMaxRotors));
    for (std::size_t i = 0; i < rotors.size(); ++i)
      a.rotors.push_back(read_rotor(r, rotors[i], fmt::format("{}.rotors[{}]", field, i)));
    if (v.contains("preset")) {
      // A label only (what the rotors were made from), but a known one.
      a.preset = preset(v["preset"], field + ".preset").preset;
    }
  } else {
    if (!v.contains("preset")) r.fail(field, "needs \"preset\" or \"rotors\"");
    a = preset(v["preset"], field + ".preset");
    for (Rotor& rotor : a.rotors) {
      if (v.contains("f_min")) rotor.f_min = r.number(v["f_min"], field + ".f_min");
      if (v.contains("f_max")) rotor.f_max = r.number(v["f_max"], field + ".f_max");
      if (v.contains("drag_ratio")) rotor.drag_ratio = r.number(v["drag_ratio"], field + ".drag_ratio");
      if (v.contains("thrust_coefficient"))
        rotor.thrust_coefficient = r.number(v["thrust_coefficient"], field + ".thrust_coefficient");
      for (const char* k : {"tilt_min", "tilt_max"})
        if (v.contains(k)) {
          if (!rotor.tilting) r.fail(field + "." + k, "the preset's rotors do not tilt");
          (std::string(k) == "tilt_min" ? rotor.tilt_min : rotor.tilt_max) = r.number(v[k], field + "." + k);
        }
    }
  }
  if (v.contains("tilt_rate_limit")) a.tilt_rate_limit = r.number(v["tilt_rate_limit"], field + ".tilt_rate_limit");
  if (v.contains("motor_time_constant"))
    a.motor_time_constant = r.number(v["motor_time_constant"], field + ".motor_time_constant");
  validate(a, r, field);
  return a;
}

json actuators_to_json(const Actuators& a) {
  const auto vec = [](const Vec3& x) { return json::array({x.x(), x.y(), x.z()}); };
  json rotors = json::array();
  for (const Rotor& r : a.rotors) {
    json j = {{"position", vec(r.position)}, {"direction", vec(r.direction)},
              {"thrust_range", {r.f_min, r.f_max}}, {"thrust_coefficient", r.thrust_coefficient},
              {"drag_ratio", r.drag_ratio}, {"spin", r.spin}};
    if (r.tilting) {
      j["tilt_axis"] = vec(r.tilt_axis);
      j["tilt_range"] = {r.tilt_min, r.tilt_max};
    }
    rotors.push_back(std::move(j));
  }
  json out = {{"rotors", rotors}, {"tilt_rate_limit", a.tilt_rate_limit},
              {"motor_time_constant", a.motor_time_constant}};
  if (!a.preset.empty()) out["preset"] = a.preset;
  return out;
}

}  // namespace omnitraj
