# Z9 is not a table cell.
experiment: simulate
objects: [soda_can]
locations: [Z9]
