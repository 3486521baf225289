# A tour event for logs, transcripts and tests.
string LEVEL_DEBUG='debug'
string LEVEL_INFO='info'
string LEVEL_WARN='warn'
string LEVEL_ERROR='error'
std_msgs/Header header          # stamp: when the data was produced; frame_id: its frame
string level                    # debug | info | warn | error
string source                   # node or behaviour that reported it
string event                    # machine-readable event name, e.g. "exhibit_reached"
string message                  # human-readable text
string[] keys                   # extra key/value pairs: keys[i] goes with values[i]
string[] values                 # values[i] belongs to keys[i]
