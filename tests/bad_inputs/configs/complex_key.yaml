# A mapping used as a key.
experiment: dataset
{a: 1}: 2
