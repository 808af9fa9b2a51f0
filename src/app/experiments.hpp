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

}  // namespace symgrasp::app
