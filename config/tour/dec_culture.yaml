# Culture knowledge base (DEC format: flat snake_case keys; utility phrases by language and number).
passing_distance: 100            # cm
expression_loudness: 40
pause_duration: 2                # s
eye_contact_duration: 2          # s
nod_extent_acknowledge: 30       # deg
nod_extent_greeting: 20
bow_extent_greeting: 20
bow_extent_goodbye: 15
deictic_shape: "PALM_UPWARDS"
symbolic_shape_respect: "BOTH_HANDS_UP"
phrase_greeting_english: "Hello, and welcome to the Digital Experience Center. I am Pepper, your guide today."
phrase_greeting_swahili: "Habari, karibu kwenye Kituo cha Uzoefu wa Kidijitali. Mimi ni Pepper, mwongozo wako leo."
phrase_offer_tour_english: "Would you like me to give you a tour?"
phrase_offer_tour_swahili: "Ungependa nikutembeze?"
phrase_goodbye_english: "Thank you for visiting us. I hope you enjoyed the tour. Goodbye!"
phrase_goodbye_swahili: "Asante kwa kututembelea. Kwaheri!"
phrase_decline_english: "No problem. Enjoy the exhibition, and come back any time."
phrase_tour_start_english: "Let me show you what we have in this hall."
phrase_go_ahead_english: "Please, go ahead."
phrase_last_question_english: "Do you have a question for me before we finish?"
phrase_still_there_english: "Are you still with me?"
phrase_stopped_english: "Of course, we will stop here. Thank you for your visit. Goodbye!"
phrase_visitor_gone_english: "It seems you had to go. Thank you for your visit. Goodbye!"
utility_phrases:
  english:
    1: "Please follow me."
    2: "Here we are."
    3: "Let us move on to the next exhibit."
    4: "That was our last exhibit."
    5: "Do you have a question?"
    6: "I am sorry, I did not catch that."
  swahili:
    1: "Tafadhali nifuate."
    2: "Tumefika."
    3: "Twende kwenye maonyesho yanayofuata."
    4: "Hayo ndiyo maonyesho yetu ya mwisho."
