<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS profile of the pepper-tour processes (Fast DDS 2.14, ROS 2 Jazzy), set through
     FASTRTPS_DEFAULT_PROFILES_FILE by the workspace's setup (a value you set yourself wins).

     Shared memory: each process writes what it publishes into its own segment, 512 KiB by default. The
     bridge's camera, depth and audio fill that while slow readers still hold their frames; a sample that
     finds no room is dropped and a reliable one waits for a resend, so joint states went missing for
     0.5 s and more. 4 MiB holds four 640x480 colour frames; ten processes use at most 40 MiB of /dev/shm
     (a container needs shm_size above that; Docker's default is 64 MiB).

     Heartbeats: a reliable sample that is lost is resent after the writer's next heartbeat, every 3 s by
     default, so a lost service reply or action result arrived 3 or 6 s late (long enough for the TTS
     audio stream to the robot to time out mid-sentence). Every 100 ms recovers it within about 0.1 s;
     heartbeats are only sent while a writer has unacknowledged samples. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pepper_tour_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>pepper_tour_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <!-- the transports Fast DDS uses by default (shared memory, then UDPv4), with the larger segment -->
    <participant profile_name="pepper_tour_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>pepper_tour_shm</transport_id>
          <transport_id>pepper_tour_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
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
