// graph_matching (in progress)
