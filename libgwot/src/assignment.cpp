// assignment (in progress)
