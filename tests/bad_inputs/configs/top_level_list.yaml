# A list where a mapping of keys is expected.
- experiment: dataset
- objects: [soda_can]
