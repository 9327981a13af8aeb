// `vehicle.actuators` of a problem file (docs/file-formats.md): a preset by name, a preset
// with overrides for every rotor, or the rotors one by one. Read with one clear error naming
// the field (the layout is checked by state/actuators.hpp's Allocation, whose messages name
// the rotor and field); written as the rotors one by one (with the preset's name, if any), so
// that a written file reads back to the same model.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "state/actuators.hpp"

namespace omnitraj {

// Throws InputError(file, field + ..., ...).
Actuators actuators_from_json(const nlohmann::json& v, const std::string& file,
                              const std::string& field);
nlohmann::json actuators_to_json(const Actuators& a);

}  // namespace omnitraj
