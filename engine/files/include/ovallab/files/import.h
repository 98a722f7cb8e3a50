// Packings from other codes: a CSV of id, x, y, theta, a, b[, r_end] (SI units, one header
// row), in a rectangular periodic cell given by the scene.
#pragma once

#include "ovallab/engine/sample.h"

namespace ovallab {

struct Scene;

// Throws ovallab::Error naming the file and line of a malformed row.
Sample import_packing_csv(const Scene& scene);

}  // namespace ovallab
