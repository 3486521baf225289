"""The simulator's settings, declared as parameters of the bridge node that builds it (no rclpy)."""
from dec_common.parameters import ParamSpec

SIM_PARAMETERS = (
    ParamSpec("scenario", "tour_default", "Simulated visitors: a file, or a name under config/sim/."),
    ParamSpec("map_yaml", "", "Simulated room: a Nav2 map YAML (a path, or a name under config/ or config/maps/); "
              "with environment_knowledge_base the world is built from the two instead of the scenario's scene "
              "(empty: the scenario's scene file)."),
    ParamSpec("environment_knowledge_base", "", "Simulated exhibits and start pose: a DEC environment knowledge "
              "base (a path, or a name under config/tour/); set together with map_yaml."),
    ParamSpec("seed", -1, "Random seed of the simulation (-1: the scenario's).", minimum=-1),
    ParamSpec("physics_rate", 100.0, "Simulation step rate (Hz).", minimum=20.0, maximum=500.0),
    ParamSpec("odom_scale_error", 0.0, "Simulated odometry: relative error of measured distance.",
              minimum=-0.2, maximum=0.2),
    ParamSpec("odom_yaw_drift", 0.0, "Simulated odometry: heading drift (rad per metre).",
              minimum=-0.2, maximum=0.2),
    ParamSpec("odom_noise", 0.0, "Simulated odometry: velocity noise (m/s standard deviation).",
              minimum=0.0, maximum=0.2),
    ParamSpec("render_scale", 0.5, "Simulated camera: resolution of walls and floor (visitors and exhibits "
              "are always drawn at full resolution).", minimum=0.25, maximum=1.0),
    ParamSpec("visitor_gain", 0.6, "Simulated microphones: loudness of a visitor at 1 m (full scale).",
              minimum=0.0, maximum=1.0),
    ParamSpec("speaker_echo_gain", 0.0, "Simulated microphones: how loud the robot hears itself "
              "(0: NAOqi's echo cancellation removes it).", minimum=0.0, maximum=1.0),
    ParamSpec("audio_chunk_frames", 4096, "Microphone frames per AudioBuffer message.",
              minimum=256, maximum=16384),
    ParamSpec("output_dir", "", "Where the simulator writes robot audio (empty: $DEC_RUN_DIR, else "
              "runs/<time>-naoqi_bridge)."),
)
