# simulator client (issue 4)
