"""Word error rate, and the shipped Whisper tiny.en hearing espeak-ng speech."""
from dec_common.audio import espeak
from dec_common.speech_recognition import transcribe, word_error_rate, words


def test_word_error_rate():
    assert word_error_rate("the cat sat", "the cat sat") == 0.0
    assert word_error_rate("the cat sat", "the bat sat down") == 2 / 3       # one substitution, one insertion
    assert word_error_rate("", "") == 0.0 and word_error_rate("", "noise") == 1.0
    assert words("Don't stop, Pepper!") == ["don't", "stop", "pepper"]


def test_whisper_hears_synthetic_speech():
    samples, rate = espeak("How does mobile money work?", voice="en-us")
    assert word_error_rate("How does mobile money work?", transcribe(samples, rate)) <= 0.2
