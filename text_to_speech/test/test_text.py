"""Text cleaning and sentence splitting."""
from text_to_speech.text import clean_text, split_sentences, word_count


def test_sentences_split_on_their_ends_but_not_abbreviations_initials_or_numbers():
    text = ("Welcome to the Digital Experience Center! Dr. Mensah built this exhibit in 2019. It cost 3.5 "
            "million francs, e.g. less than a car. Do you like it? J. K. Nkurunziza said \"yes.\" Next")
    assert split_sentences(text) == [
        "Welcome to the Digital Experience Center!",
        "Dr. Mensah built this exhibit in 2019.",
        "It cost 3.5 million francs, e.g. less than a car.",
        "Do you like it?",
        "J. K. Nkurunziza said \"yes.\"",
        "Next",
    ]


def test_one_sentence_and_nothing_to_say():
    assert split_sentences("Hello there") == ["Hello there"]
    assert split_sentences("") == [] and split_sentences(" ... !! ") == []


def test_cleaning_keeps_words_of_every_script_and_drops_what_cannot_be_said():
    assert clean_text("Karibu \u2014 welcome\u2026 \U0001F600 to\tthe\x00 \u201cDEC\u201d & more") == \
        'Karibu , welcome... to the "DEC" and more'
    assert clean_text("Murakaza neza, caf\u00e9 \u00e0 Kigali") == "Murakaza neza, caf\u00e9 \u00e0 Kigali"
    assert clean_text("\u4f60\u597d 100% \u20ac5") == "\u4f60\u597d 100% \u20ac5"


def test_word_count():
    assert word_count("Welcome to the Digital Experience Center.") == 6
