# Door/UR5e with two training sims feeding one learner (each sim has its own namespace and
# policy node; the learner holds the update-to-data ratio across both by credit):
#   qavatar launch config/launch/multi_sim_door_ur5e.launch.yaml [steps:=N] [out:=DIR]
launch:
- arg: {name: source, default: "$(dirname)/../../src/qavatar_bringup/sources/door_panda"}
- arg: {name: out, default: runs/graph_door_ur5e_2sims_s0}
- arg: {name: steps, default: "100000"}
- arg: {name: seed, default: "0"}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: sim_0
    namespace: ur5e_0
    enclave: /ur5e_0/sim   # DDS-Security when ROS_SECURITY_ENABLE=true (docs/security.md)
    respawn: true   # e.g. after a Fast DDS deadlock (exit 3): qavatar_msgs/README.md
    respawn_delay: 2
    param:
    - {name: run, value: $(var out)}   # the learner admits the sims of its own run
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: env_id, value: 0}
    - {name: seed, value: $(var seed)}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: policy_0
    namespace: ur5e_0
    enclave: /ur5e_0/policy
    respawn: true   # e.g. after a Fast DDS deadlock (exit 3): qavatar_msgs/README.md
    respawn_delay: 2
    param:
    - {name: seed, value: $(var seed)}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: sim_1
    namespace: ur5e_1
    enclave: /ur5e_1/sim
    respawn: true   # e.g. after a Fast DDS deadlock (exit 3): qavatar_msgs/README.md
    respawn_delay: 2
    param:
    - {name: run, value: $(var out)}   # the learner admits the sims of its own run
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: env_id, value: 1}
    - {name: seed, value: "1$(var seed)"}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: policy_1
    namespace: ur5e_1
    enclave: /ur5e_1/policy
    respawn: true   # e.g. after a Fast DDS deadlock (exit 3): qavatar_msgs/README.md
    respawn_delay: 2
    param:
    - {name: seed, value: "1$(var seed)"}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: eval_sim
    namespace: ur5e_eval
    enclave: /ur5e_eval/sim
    respawn: true   # e.g. after a Fast DDS deadlock (exit 3): qavatar_msgs/README.md
    respawn_delay: 2
    param:
    - {name: run, value: $(var out)}   # the learner admits the sims of its own run
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: role, value: evaluation}
    - {name: env_id, value: 100}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: eval_policy
    namespace: ur5e_eval
    enclave: /ur5e_eval/policy
    respawn: true   # e.g. after a Fast DDS deadlock (exit 3): qavatar_msgs/README.md
    respawn_delay: 2
    param:
    - {name: mode, value: deploy}
- node:
    pkg: qavatar_core
    exec: learner_node
    name: learner
    enclave: /learner
    # Restarted when it fails (kill -9, a crash): it resumes from its newest checkpoint and the
    # sims, which keep what no checkpoint holds, re-send it. Its clean end ends the launch.
    required: true
    respawn: true
    respawn_delay: 2
    param:
    - from: $(dirname)/../sac.yaml   # SAC's settings, then the graph's
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: learner.namespaces, value: "[ur5e_0, ur5e_1]"}
    - {name: source, value: $(var source)}
    - {name: out, value: $(var out)}
    - {name: resume_if_present, value: true}
    - {name: seed, value: $(var seed)}
    - {name: train.total_steps, value: $(var steps)}
