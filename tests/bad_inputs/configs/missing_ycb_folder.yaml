# datasets.ycb points at a folder without MANIFEST.yaml.
experiment: dataset
dataset: ycb
datasets:
  ycb: nowhere
