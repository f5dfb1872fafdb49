# The arm's host of the two-host Door/UR5e transfer (docs/node_graph.md, "Across hosts"): the
# training sim and its policy node, the evaluation sim and its deploy-mode policy node, found by
# the learner's host through the discovery server at `server`:
#   qavatar launch config/launch/two_hosts_arm_door_ur5e.launch.yaml server:=10.0.0.2:11811 out:=DIR
# `out` must name the learner's run (the learner admits the sims of its own run).
launch:
- arg: {name: server, description: "the discovery server, HOST:PORT (the learner host's)"}
- arg: {name: task, default: door}
- arg: {name: out, default: runs/graph_door_ur5e_qavatar_s0}
- arg: {name: seed, default: "0"}
- set_env: {name: ROS_DISCOVERY_SERVER, value: $(var server)}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: sim
    namespace: ur5e
    enclave: /ur5e/sim   # DDS-Security when ROS_SECURITY_ENABLE=true (docs/security.md)
    respawn: true
    respawn_delay: 2
    param:
    - {name: run, value: $(var out)}
    - from: $(dirname)/../graph_$(var task)_ur5e.yaml
    - {name: seed, value: $(var seed)}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: policy
    namespace: ur5e
    enclave: /ur5e/policy
    respawn: true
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
    respawn: true
    respawn_delay: 2
    param:
    - {name: run, value: $(var out)}
    - from: $(dirname)/../graph_$(var task)_ur5e.yaml
    - {name: role, value: evaluation}
    - {name: env_id, value: 100}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: eval_policy
    namespace: ur5e_eval
    enclave: /ur5e_eval/policy
    respawn: true
    respawn_delay: 2
    param:
    - {name: mode, value: deploy}
