"""person_detection: people in the camera image, tracked, with metric depth."""
