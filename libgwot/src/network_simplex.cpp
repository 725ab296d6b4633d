// network simplex (in progress)
