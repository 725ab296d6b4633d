// gromov_entropic (in progress)
