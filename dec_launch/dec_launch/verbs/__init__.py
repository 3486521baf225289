"""The `dec` verb families, one module each (HELP, USAGE, add_arguments, main); see dec_launch.cli."""
