// A vehicle file (--vehicle, a study's "vehicle"): a vehicle object as a problem file's
// "vehicle" (its shape may name a mesh, relative to the file's folder), a file {"vehicle":
// {...}}, or a problem file whose vehicle is taken. InputError names the file and the field.
#pragma once

#include <string>

#include "state/vehicle.hpp"

namespace omnitraj {

Vehicle read_vehicle_file(const std::string& path);

}  // namespace omnitraj
