// assignment_hungarian (in progress)
