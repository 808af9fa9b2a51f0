# A misspelt key: seed.
experiment: dataset
objects: [soda_can]
sede: 3
