// gromov_helpers (in progress)
