"""overt_attention: Boolean Map Saliency, attention arbitration with inhibition of return (WP5). Work in progress: the saliency core is here; the three nodes follow."""
