# Wipe/UR5e with QAvatar and the shipped Panda Wipe source, as separate processes:
#   qavatar launch config/launch/transfer_wipe_ur5e.launch.yaml [steps:=N] [out:=DIR] [seed:=S]
# A training sim and its policy node, an evaluation sim and its deploy-mode policy node, and
# the learner (docs/node_graph.md). The launch ends when the learner has finished its run.
launch:
- arg: {name: task, default: wipe}
- arg: {name: source, default: "$(dirname)/../../src/qavatar_bringup/sources/wipe_panda"}
- arg: {name: out, default: runs/graph_wipe_ur5e_qavatar_s0}
- arg: {name: steps, default: "100000"}
- arg: {name: seed, default: "0"}
- arg: {name: method, default: qavatar}
- arg: {name: resume, default: "false"}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: sim
    namespace: ur5e
    enclave: /ur5e/sim   # DDS-Security when ROS_SECURITY_ENABLE=true (docs/security.md)
    respawn: true   # e.g. after a Fast DDS deadlock (exit 3): qavatar_msgs/README.md
    respawn_delay: 2
    param:
    - {name: run, value: $(var out)}   # the learner admits the sims of its own run
    - from: $(dirname)/../graph_$(var task)_ur5e.yaml
    - {name: seed, value: $(var seed)}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: policy
    namespace: ur5e
    enclave: /ur5e/policy
    respawn: true   # e.g. after a Fast DDS deadlock (exit 3): qavatar_msgs/README.md
    respawn_delay: 2
    param:
    - from: $(dirname)/../graph_$(var task)_ur5e.yaml
    - {name: seed, value: $(var seed)}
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
    - from: $(dirname)/../graph_$(var task)_ur5e.yaml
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
    - from: $(dirname)/../graph_$(var task)_ur5e.yaml
    - {name: source, value: $(var source)}
    - {name: out, value: $(var out)}
    - {name: seed, value: $(var seed)}
    - {name: resume, value: $(var resume)}
    - {name: resume_if_present, value: true}
    - {name: qavatar.method, value: $(var method)}
    - {name: train.total_steps, value: $(var steps)}
