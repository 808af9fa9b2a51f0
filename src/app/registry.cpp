// The experiment registry: every experiment `bench run` knows, in listing order.
#include "app/experiments.hpp"

namespace symgrasp::app {

const std::vector<Experiment>& experiments() {
  static const std::vector<Experiment> all = {dataset_experiment(), simulate_experiment(), table1_experiment(), accuracy_experiment(),
                                                table2_experiment(), captures_experiment()};
  return all;
}

}  // namespace symgrasp::app
