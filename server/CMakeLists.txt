# GA server (issue 4)
