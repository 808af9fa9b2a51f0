// symgrasp core: the value types every module speaks, the project's conventions in code, seeded
// random streams, errors and timers, one concept a header; this umbrella includes them all.
// Units: SI (metres, radians) everywhere inside; millimetres and milliseconds appear only in
// reports. Poses are named world_T_thing: they map thing -> world. See docs/CONVENTIONS.md for the
// rules these types encode.
#pragma once

#include "core/build_info.hpp"
#include "core/conventions.hpp"
#include "core/errors.hpp"
#include "core/files.hpp"
#include "core/geometry.hpp"
#include "core/math.hpp"
#include "core/mesh_measures.hpp"
#include "core/rng.hpp"
#include "core/shapes.hpp"
#include "core/stopwatch.hpp"
#include "core/view.hpp"
