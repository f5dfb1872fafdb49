# sim_node parameters (ROS 2 params-file layout). Use: sim_node --params-file sim_node.yaml
# [-p name:=value ...]; `sim_node --help` lists every parameter with its range.
sim_node:
  ros__parameters:
    env_id: 0             # carried by every message; one env per process
    task: door            # door | wipe
    robot: ur5e           # panda | ur5e
    mode: lockstep        # lockstep (training, deterministic) | realtime (20 Hz, like hardware)
    namespace: ""         # topics under /<namespace>/...; empty: the robot name
    episodes: 0           # stop after this many episodes; 0: run until SIGINT/SIGTERM
    seed: 0               # episode k resets with seed + k
    horizon: 1000         # control steps per episode
    horizon_is_terminal: true    # the horizon step is also `terminated` (robosuite v1.3, the paper)
    models_dir: ""        # empty: the installed share/qavatar_sim/models
    observation_resend_s: 1.0    # lockstep: re-send the pending observation after this long
    wait_for_subscribers: 0      # wait for this many transition readers before the first step
    qos_profiles_file: ""        # Fast DDS XML profiles (empty: the built-in QoS presets)
    transition_queue_mib: 64.0   # memory bound of unacknowledged transitions (about 115 000 for
                                 # Door/UR5e); when full the task pauses, robot_state goes on
    exclusive: false             # true: refuse to start (or stop) when another node publishes here
