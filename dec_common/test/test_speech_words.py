"""Word progress estimated from the audio: bookmarks, word starts by letters, one call per word."""
import pytest

from dec_common.speech_words import WordProgress, spoken_text, word_schedule


def test_bookmarks_are_taken_out_and_carried_by_the_following_words():
    text = r"\mrk=1\ Welcome to \mrk=2\ the museum"
    assert spoken_text(text) == "Welcome to the museum"
    schedule = word_schedule(text)
    assert [(w.text, w.bookmark) for w in schedule] == [("Welcome", "1"), ("to", "1"), ("the", "2"),
                                                         ("museum", "2")]
    # starts in proportion to letters plus a gap: 0, 8, 11, 15 of 22
    assert [w.start for w in schedule] == pytest.approx([0.0, 8 / 22, 11 / 22, 15 / 22])


def test_progress_reports_each_word_once_as_playback_passes_it():
    heard = []
    progress = WordProgress("one two three", 1.4, lambda word, mark: heard.append(word))
    for t in (0.0, 0.1, 0.39, 0.41, 0.79, 0.81, 2.0):
        progress.update(t)
        if t == 0.39:
            assert heard == ["one"]
    assert heard == ["one", "two", "three"]
    WordProgress("nothing happens", 1.0, None).update(5.0)
