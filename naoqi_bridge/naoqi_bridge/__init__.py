"""The NAOqi bridge: the only node that touches Pepper (simulated or real)."""
