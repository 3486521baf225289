"""Streaming sentence splitting: abbreviations, numbers, quotes, ellipses; chunked input gives the same
sentences as the whole text, each as soon as it is complete."""
import pytest

from conversation_manager.sentences import SentenceSplitter, split_sentences

TEXT = ('Dr. Mwangi built the kiosk in 2019. It cost 3.5 million shillings! "Wow," she said. "Really?" '
        'Yes... it is true. Wait... Then we go. See e.g. the U.S. model. J. K. Njoroge wrote it. The end')
EXPECTED = ['Dr. Mwangi built the kiosk in 2019.', 'It cost 3.5 million shillings!', '"Wow," she said.',
            '"Really?"', 'Yes... it is true.', 'Wait...', 'Then we go.', 'See e.g. the U.S. model.',
            'J. K. Njoroge wrote it.', 'The end']


def test_whole_text_splits_at_real_sentence_ends_only():
    assert split_sentences(TEXT) == EXPECTED
    assert split_sentences("") == []
    assert split_sentences("First paragraph without a stop\n\nSecond one.") == [
        "First paragraph without a stop", "Second one."]


@pytest.mark.parametrize("size", [1, 2, 3, 7, 50])
def test_chunked_input_gives_the_same_sentences(size):
    splitter = SentenceSplitter()
    out = []
    for i in range(0, len(TEXT), size):
        out += splitter.feed(TEXT[i:i + size])
    assert out + splitter.flush() == EXPECTED


def test_a_sentence_is_released_as_soon_as_the_next_character_shows_it_ended():
    s = SentenceSplitter()
    assert s.feed("The drone flies 2.") == []          # could be 2.5
    assert s.feed("5 km. It") == ["The drone flies 2.5 km."]
    assert s.feed(" lands.") == []                     # the end of the stream is not known yet
    assert s.feed(" ") == ["It lands."]
    assert s.feed("Mr.") == [] and s.feed(" Bean") == []   # an abbreviation does not end a sentence
    assert s.flush() == ["Mr. Bean"]
