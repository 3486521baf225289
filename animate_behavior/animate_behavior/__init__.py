"""animate_behavior: lifelike idle animation for Pepper."""
