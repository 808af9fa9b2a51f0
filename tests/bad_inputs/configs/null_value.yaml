# A key without a value.
experiment: dataset
seed:
