<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS profile of the pepper-tour processes (Fast DDS 2.14, ROS 2 Jazzy), set through
     FASTRTPS_DEFAULT_PROFILES_FILE by the workspace's setup (a value you set yourself wins).

     A reliable sample that does not reach its reader the first time (a receive queue that overflows on a
     busy machine) is resent after the writer's next heartbeat. The default heartbeat period is 3 s, so a
     lost service request or reply, action result or command waited 3 or 6 s: long enough for
     text_to_speech's audio stream to the robot to time out mid-sentence. Heartbeats every 100 ms recover
     a lost sample within about 0.1 s; they are only sent while a writer has unacknowledged samples. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="pepper_tour_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
