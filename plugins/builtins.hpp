// The built-in penalties, attitude maps and solvers. The registries (penalties(),
// attitude_maps(), solvers()) fill themselves on first use, so nothing has to call this; it
// remains for code that wants them made at a point of its choosing (and for older callers).
#pragma once

namespace omnitraj {
void register_builtins();
}  // namespace omnitraj
