// assignment_jv (in progress)
