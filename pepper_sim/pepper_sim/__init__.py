"""The simulated Pepper: exhibition room, visitors, cameras, laser, microphones, speakers, joints and base."""
