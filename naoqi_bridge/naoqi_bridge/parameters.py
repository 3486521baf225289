"""The bridge node's parameters: the backend, the NAOqi connection, the sensor streams and commands, and the
simulator's (pepper_sim.parameters), which the bridge passes on when it builds the sim backend."""
from dec_common.parameters import ParamSpec
from pepper_sim.parameters import SIM_PARAMETERS

PARAMETERS = (
    ParamSpec("backend", "sim", "sim: the simulated Pepper; naoqi: a real robot through libqi.",
              choices=("sim", "naoqi")),
    ParamSpec("robot_ip", "127.0.0.1", "NAOqi address of the robot (naoqi backend)."),
    ParamSpec("port", 9559, "NAOqi port (9559; 9503 for NAOqi 2.9 with TLS).", minimum=1, maximum=65535),
    ParamSpec("transport", "tcp", "tcp, or tcps for NAOqi 2.9 (then user and password are used).",
              choices=("tcp", "tcps")),
    ParamSpec("user", "", "NAOqi 2.9 user name (tcps)."),
    ParamSpec("password", "", "NAOqi 2.9 password (tcps); never logged."),
    ParamSpec("call_timeout", 2.0, "Longest wait for one NAOqi call (s) before it counts as failed.",
              minimum=0.1, maximum=30.0),
    ParamSpec("reconnect_max_delay", 10.0, "Longest wait between reconnection attempts (s).",
              minimum=0.5, maximum=120.0),
    ParamSpec("wake_up", True, "Wake the robot up (stiff, standing) on activation: NAOqi refuses motion "
              "while it rests (naoqi backend)."),
    ParamSpec("rest_on_cleanup", True, "Put the robot to rest (crouched, not stiff) on cleanup (naoqi backend)."),
    ParamSpec("autonomous_life", "keep", "ALAutonomousLife state on connection: keep (leave it), disabled, "
              "solitary or safeguard (disabled also puts the robot to rest before wake_up).",
              choices=("keep", "disabled", "solitary", "safeguard")),
    ParamSpec("basic_awareness", "off", "ALBasicAwareness on connection: off (it turns the head towards people "
              "and sounds, against overt_attention), on, or keep.", choices=("keep", "on", "off")),
    ParamSpec("camera_type", "pepper", "Camera topic names of the interface registry: pepper or realsense.",
              choices=("pepper", "realsense")),
    ParamSpec("joint_states_rate", 50.0, "Rate of /joint_states (Hz).", minimum=1.0, maximum=200.0),
    ParamSpec("odom_rate", 15.0, "Rate of the odometry (Hz).", minimum=1.0, maximum=100.0),
    ParamSpec("tf_rate", 10.0, "Rate of the joint-driven frames on tf (base_link, Head and the cameras "
              "below it; Hz); 0 = none. odom -> base_footprint comes with each odometry message.",
              minimum=0.0, maximum=100.0),
    ParamSpec("laser_rate", 10.0, "Rate of the laser scan (Hz).", minimum=0.0, maximum=40.0),
    ParamSpec("imu_rate", 20.0, "Rate of the IMUs, sonars and contact sensors (Hz); 0 = none.", minimum=0.0,
              maximum=100.0),
    ParamSpec("camera_fps", 15.0, "Front camera frame rate (Hz); 0 = no camera.", minimum=0.0, maximum=30.0),
    ParamSpec("camera_width", 640, "Camera image width (px).", minimum=80, maximum=1280),
    ParamSpec("camera_height", 480, "Camera image height (px).", minimum=60, maximum=960),
    ParamSpec("publish_depth", True, "Publish the depth image (16UC1, mm) and its camera_info (aligned with "
              "colour in the simulator; a real Pepper's Xtion is its own camera, in its own frame)."),
    ParamSpec("publish_compressed", True, "Also publish the colour image as JPEG on <topic>/compressed."),
    ParamSpec("jpeg_quality", 80, "JPEG quality of the compressed image.", minimum=10, maximum=100),
    ParamSpec("cmd_vel_timeout", 1.0, "Stop the base when no cmd_vel arrives for this long (s); 0 = never.",
              minimum=0.0, maximum=10.0),
    ParamSpec("max_audio_file_bytes", 50_000_000, "Largest WAV accepted by load_audio_file.",
              minimum=1000, maximum=500_000_000),
    *SIM_PARAMETERS,
    ParamSpec("hear_robot_speech", True,
              "Pass the mission's TourEvents whose event is 'robot_speech' to the backend's robot-speech hook "
              "(the simulated visitors hear what the robot said; a real robot ignores them)."),
)
