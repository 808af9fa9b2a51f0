# datasets.household points at a file that does not exist.
experiment: dataset
datasets:
  household: nowhere/household.yaml
objects: [soda_can]
