// Internal: config sections of the completion pipelines, shared by the experiments that complete
// shapes (symmetry, superquadric, extrusion). Each reader documents its keys as it reads them.
#pragma once

#include "app/app.hpp"
#include "completion/extrusion/extrusion.hpp"
#include "completion/superquadric/superquadric.hpp"
#include "completion/symmetry/symmetry.hpp"

namespace symgrasp::app {

/// `symmetry:` the mirror-plane search (Bohg et al. 2011).
completion::SymmetryOptions read_symmetry(const io::ConfigSection& config);
/// `superquadric:` the fit; `size_max_factor` times the observed cloud's largest extent bounds
/// every half-axis. `defaults` are the experiment's own (documented in docs/CONFIG.md).
completion::SuperquadricOptions read_superquadric(const io::ConfigSection& config, double& size_max_factor,
                                                  const completion::SuperquadricOptions& defaults = {});
/// `extrusion:` the rotational analysis and the choice between rotational, linear and none.
void read_extrusion(const io::ConfigSection& config, completion::RotationalOptions& rotational,
                    completion::ExtrusionChoiceOptions& choice);

}  // namespace symgrasp::app
