# strider command line
