# YAML forbids tabs in indentation.
experiment: dataset
measure:
	width_directions: 8
