# CI: the dataset experiment on every embedded object; checked against results/baseline/ci-dataset.json.
name: ci-dataset
experiment: dataset
seed: 1
objects: [household/*]
