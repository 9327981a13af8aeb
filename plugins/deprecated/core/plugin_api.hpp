// The plugin API's earlier path (it is plugins/plugin_api.hpp now), installed as
// <prefix>/include/omnitraj/core/plugin_api.hpp so that a plugin written against it still
// compiles, with a warning to change its include. Not in the source tree's core/: code of the
// tree cannot use the old path.
// #warning rather than #pragma message: CMake passes an installed package's include directory
// with -isystem, and clang prints no #pragma message from a system header while GCC and clang
// both print #warning there. Like any warning it stops only a -Werror build.
#pragma once

#warning "omnitraj: core/plugin_api.hpp is deprecated and will be removed; include plugins/plugin_api.hpp instead"

#include "plugins/plugin_api.hpp"
