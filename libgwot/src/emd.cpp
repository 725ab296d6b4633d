// exact OT front end (in progress)
