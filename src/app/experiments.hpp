// Internal: one factory per experiment, collected by experiments() (registry.cpp).
#pragma once

#include "app/app.hpp"

namespace symgrasp::app {

Experiment dataset_experiment();
Experiment simulate_experiment();
Experiment table1_experiment();
Experiment accuracy_experiment();
Experiment table2_experiment();
Experiment captures_experiment();

/// \brief The capture folder `simulate` writes with `outputs.captures: true`, for the captures
/// experiment's `captures.simulate`: every object at every location and trial, kinect view, from the
/// same keys (camera, sensor, perception, clutter, captures.cut_bottom_mm, captures.voxel), into
/// `<out>/captures`, with simulate.csv and simulate.md beside it; no depth PNGs or cloud PLYs.
/// Reads the keys now (config errors before any work) and returns the work.
std::function<void(ExperimentContext&)> prepare_simulated_captures(const io::ConfigSection& config);

}  // namespace symgrasp::app
