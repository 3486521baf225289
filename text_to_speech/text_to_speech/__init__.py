"""text_to_speech: speech synthesis engines, playback sinks and the sentence pipeline."""
