"""overt_attention: Boolean Map Saliency, attention arbitration with inhibition of return. """
