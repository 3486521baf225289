# Fade an LED or LED group to a colour (naoqi_bridge_msgs upstream; ALLeds.fadeRGB).
string led_name                 # NAOqi LED or group name, e.g. "FaceLeds"
std_msgs/ColorRGBA color        # target colour, each component 0..1 (alpha ignored)
builtin_interfaces/Duration fade_duration   # time to reach the colour
