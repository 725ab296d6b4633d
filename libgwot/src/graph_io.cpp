// graph_io (in progress)
