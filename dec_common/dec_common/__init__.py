"""Shared base of the pepper-tour packages: lifecycle node, parameters, topic map, QoS, calls, tests."""
