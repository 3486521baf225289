# pepper_navmap: one file for its three nodes (DEC's Nav2 and AMCL values where DEC had them).

map_server:
  ros__parameters:
    yaml_filename: "maps/dec_exhibition.yaml"
    keepout_mask_yaml: ""
    frame_id: "map"
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []

localization:
  ros__parameters:
    use_laser: true
    set_initial_pose: true
    start_pose_knowledge_base: ""   # an environment knowledge base: its start replaces initial_pose_*
    initial_pose_x: 1.5
    initial_pose_y: 4.5
    initial_pose_theta: 0.0
    initial_sd_xy: 0.1
    initial_sd_theta: 0.05
    min_particles: 500
    max_particles: 2000
    # motion noise and update distances are not DEC's AMCL values (0.2, 0.25 m, 0.2 rad): with those the
    # estimate wandered up to 0.16 m where the laser constrains one direction only (README)
    alpha1: 0.05
    alpha2: 0.05
    alpha3: 0.05
    alpha4: 0.05
    alpha5: 0.05
    max_beams: 60
    z_hit: 0.5
    z_rand: 0.5
    sigma_hit: 0.2
    laser_likelihood_max_dist: 2.0
    beam_model: "product"
    beam_temperature: 1.0
    update_min_d: 0.15
    update_min_a: 0.15
    resample_interval: 1
    pf_err: 0.05
    pf_z: 0.99
    transform_tolerance: 0.3
    global_frame: "map"
    odom_frame: "odom"
    base_frame: "base_footprint"
    publish_tf: true
    seed: -1
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []

navigator:
  ros__parameters:
    control_rate: 20.0
    robot_radius: 0.25
    global_inflation_radius: 0.3
    local_inflation_radius: 0.4
    cost_scaling_factor: 4.0
    use_keepout: true
    local_costmap_size: 3.0
    planner_clearance: 0.55
    planner_min_clearance: 0.4     # not DEC's: hairpins round a door jamb hugged it (README)
    planner_cost_weight: 0.5
    planner_tolerance: 0.5
    allow_unknown: false
    replan_period: 1.0
    max_vel_x: 0.5
    max_vel_theta: 0.5
    max_linear_accel: 0.5
    max_linear_decel: 1.0
    max_angular_accel: 1.6
    lookahead_dist: 0.6
    min_lookahead_dist: 0.3
    max_lookahead_dist: 0.9
    lookahead_time: 1.5
    regulated_min_radius: 0.9
    regulated_min_speed: 0.25
    approach_dist: 0.6
    min_approach_vel: 0.05
    rotate_to_heading_min_angle: 0.785
    collision_time: 1.0
    xy_goal_tolerance: 0.15
    yaw_goal_tolerance: 0.15
    social_distance: 0.5
    person_slow_distance: 1.5
    person_timeout: 1.0
    blocked_replan_after: 2.0
    blocked_timeout: 8.0
    max_recoveries: 6
    progress_radius: 0.5
    progress_time: 10.0
    wait_duration: 5.0
    spin_angle: 1.57
    backup_distance: 0.3
    backup_speed: 0.1
    goal_timeout: 0.0
    pose_timeout: 1.0
    startup_timeout: 5.0
    feedback_rate: 5.0
    global_frame: "map"
    base_frame: "base_footprint"
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []
