<?xml version="1.0" encoding="UTF-8"?>
<!-- Who may publish and subscribe what in the UR5e graphs (docs/security.md), in sros2's policy
     format: one enclave per node of config/launch/transfer_door_ur5e.launch.yaml (also
     transfer_wipe_ur5e, multi_sim_door_ur5e) and deploy_door_ur5e.launch.yaml, the real-arm path's ros2_control
     driver, driver-check, and a read-only enclave for `qavatar topic` / `qavatar node`.
     Names without a leading slash are under the profile's ns, as ROS 2 resolves them.
       qavatar security create-permission KEYSTORE /ur5e/sim config/security/policy_ur5e.xml -->
<policy version="0.2.0">
  <enclaves>
    <!-- sim_node: the arm's state and the task's observations, transitions and episodes; it
         takes actions (or ros2_control velocity commands) and its learner's feedback. -->
    <enclave path="/ur5e/sim">
      <profiles>
        <profile ns="/ur5e" node="sim">
          <topics publish="ALLOW">
            <topic>robot_state</topic>
            <topic>observation</topic>
            <topic>transition</topic>
            <topic>episode</topic>
            <topic>env_spec</topic>
            <topic>/joint_states</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>action</topic>
            <topic>/forward_velocity_controller/commands</topic>
            <topic>/qavatar/learner_feedback</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- policy_node: observations and the environment's spec in, actions out; the learner's (or
         weights_node's) policy weights. -->
    <enclave path="/ur5e/policy">
      <profiles>
        <profile ns="/ur5e" node="policy">
          <topics publish="ALLOW">
            <topic>action</topic>
            <topic>/forward_velocity_controller/commands</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>observation</topic>
            <topic>env_spec</topic>
            <topic>/qavatar/policy</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- The evaluation arm of the transfer graph: the same nodes under /ur5e_eval. -->
    <enclave path="/ur5e_eval/sim">
      <profiles>
        <profile ns="/ur5e_eval" node="eval_sim">
          <topics publish="ALLOW">
            <topic>robot_state</topic>
            <topic>observation</topic>
            <topic>transition</topic>
            <topic>episode</topic>
            <topic>env_spec</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>action</topic>
            <topic>/qavatar/learner_feedback</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/ur5e_eval/policy">
      <profiles>
        <profile ns="/ur5e_eval" node="eval_policy">
          <topics publish="ALLOW">
            <topic>action</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>observation</topic>
            <topic>env_spec</topic>
            <topic>/qavatar/policy</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- The two training arms of multi_sim_door_ur5e.launch.yaml: the same nodes under
         /ur5e_0 and /ur5e_1. -->
    <enclave path="/ur5e_0/sim">
      <profiles>
        <profile ns="/ur5e_0" node="sim">
          <topics publish="ALLOW">
            <topic>robot_state</topic>
            <topic>observation</topic>
            <topic>transition</topic>
            <topic>episode</topic>
            <topic>env_spec</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>action</topic>
            <topic>/qavatar/learner_feedback</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/ur5e_0/policy">
      <profiles>
        <profile ns="/ur5e_0" node="policy">
          <topics publish="ALLOW">
            <topic>action</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>observation</topic>
            <topic>env_spec</topic>
            <topic>/qavatar/policy</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/ur5e_1/sim">
      <profiles>
        <profile ns="/ur5e_1" node="sim">
          <topics publish="ALLOW">
            <topic>robot_state</topic>
            <topic>observation</topic>
            <topic>transition</topic>
            <topic>episode</topic>
            <topic>env_spec</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>action</topic>
            <topic>/qavatar/learner_feedback</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/ur5e_1/policy">
      <profiles>
        <profile ns="/ur5e_1" node="policy">
          <topics publish="ALLOW">
            <topic>action</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>observation</topic>
            <topic>env_spec</topic>
            <topic>/qavatar/policy</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- learner_node: transitions and specs of its arms, the evaluation arm's episodes; it
         publishes the policy, its feedback to the sims and its status. -->
    <enclave path="/learner">
      <profiles>
        <profile ns="/" node="learner">
          <topics publish="ALLOW">
            <topic>/qavatar/policy</topic>
            <topic>/qavatar/learner_feedback</topic>
            <topic>/qavatar/status</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/ur5e/transition</topic>
            <topic>/ur5e/env_spec</topic>
            <topic>/ur5e_0/transition</topic>
            <topic>/ur5e_0/env_spec</topic>
            <topic>/ur5e_1/transition</topic>
            <topic>/ur5e_1/env_spec</topic>
            <topic>/ur5e_eval/env_spec</topic>
            <topic>/ur5e_eval/episode</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- weights_node (deploy graph): a trained policy's weights, nothing else. -->
    <enclave path="/weights">
      <profiles>
        <profile ns="/" node="weights">
          <topics publish="ALLOW">
            <topic>/qavatar/policy</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- The real arm's ROS 2 driver (docs/real_arm.md): joint states out, velocity commands in. -->
    <enclave path="/ur5e/driver">
      <profiles>
        <profile ns="/" node="ur_ros2_driver">
          <topics publish="ALLOW">
            <topic>/joint_states</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/forward_velocity_controller/commands</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- `qavatar driver-check ur5e`: commands the arm and reads what it reports. -->
    <enclave path="/ur5e/driver_check">
      <profiles>
        <profile ns="/ur5e" node="driver_check">
          <topics publish="ALLOW">
            <topic>action</topic>
            <topic>/forward_velocity_controller/commands</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>robot_state</topic>
            <topic>observation</topic>
            <topic>/joint_states</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
    <!-- `qavatar topic` / `qavatar node`: may read every topic, publish none. -->
    <enclave path="/introspection">
      <profiles>
        <profile ns="/" node="qavatar_cli">
          <topics subscribe="ALLOW">
            <topic>/*</topic>
          </topics>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
