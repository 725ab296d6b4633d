// gromov_cg (in progress)
