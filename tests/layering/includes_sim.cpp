// Compiled as a target that links hexapod_core only: must fail, since the simulator's headers
// are not reachable from the core (see CMakeLists.txt).
#include "hexapod/sim/world.hpp"
