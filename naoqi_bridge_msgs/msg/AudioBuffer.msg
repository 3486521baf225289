# A block of interleaved 16-bit audio (naoqi_bridge_msgs upstream).
uint8 CHANNEL_FRONT_LEFT=0
uint8 CHANNEL_FRONT_CENTER=1
uint8 CHANNEL_FRONT_RIGHT=2
uint8 CHANNEL_REAR_LEFT=3
uint8 CHANNEL_REAR_CENTER=4
uint8 CHANNEL_REAR_RIGHT=5
uint8 CHANNEL_SURROUND_LEFT=6
uint8 CHANNEL_SURROUND_RIGHT=7
uint8 CHANNEL_SUBWOOFER=8
uint8 CHANNEL_LFE=9
std_msgs/Header header          # stamp of the first sample
uint16 frequency                # sample rate in Hz (Pepper microphones: 48000)
uint8[] channel_map             # which microphone each interleaved channel is (CHANNEL_* values)
int16[] data                    # samples, interleaved by channel, full scale +-32767
