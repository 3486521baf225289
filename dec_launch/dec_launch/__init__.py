"""Launcher, ros2-style command line and rosbag2 tools for the pepper-tour workspace."""
