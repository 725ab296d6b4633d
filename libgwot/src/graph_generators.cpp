// graph_generators (in progress)
