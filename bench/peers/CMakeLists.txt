# peer comparison drivers (in progress)
