// The control for includes_sim.cpp: the same kind of target including its own library's header.
#include "hexapod/core/model.hpp"
