# A second document after ---: it would be ignored.
experiment: dataset
objects: [soda_can]
---
experiment: table1
