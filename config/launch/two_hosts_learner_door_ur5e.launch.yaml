# The learner's host of the two-host Door/UR5e transfer (docs/node_graph.md, "Across hosts"):
# the Fast DDS discovery server (listening on `listen`, port `port`) and the learner, QAvatar
# with the shipped Panda Door source:
#   qavatar launch config/launch/two_hosts_learner_door_ur5e.launch.yaml listen:=10.0.0.2 out:=DIR
# then, on the arm's host, two_hosts_arm_door_ur5e.launch.yaml server:=10.0.0.2:11811 out:=DIR.
launch:
- arg: {name: listen, description: "this host's address the arm's host reaches"}
- arg: {name: port, default: "11811"}
- arg: {name: task, default: door}
- arg: {name: source, default: "$(dirname)/../../src/qavatar_bringup/sources/door_panda"}
- arg: {name: out, default: runs/graph_door_ur5e_qavatar_s0}
- arg: {name: steps, default: "100000"}
- arg: {name: seed, default: "0"}
- arg: {name: method, default: qavatar}
- executable:
    cmd: fastdds discovery -i 0 -l $(var listen) -p $(var port)
    name: discovery_server
    respawn: true   # the graph keeps running while it is down; new processes join once it is back
- set_env: {name: ROS_DISCOVERY_SERVER, value: "$(var listen):$(var port)"}
- node:
    pkg: qavatar_core
    exec: learner_node
    name: learner
    enclave: /learner   # DDS-Security when ROS_SECURITY_ENABLE=true (docs/security.md)
    required: true
    respawn: true
    respawn_delay: 2
    param:
    - from: $(dirname)/../sac.yaml
    - from: $(dirname)/../graph_$(var task)_ur5e.yaml
    - {name: source, value: $(var source)}
    - {name: out, value: $(var out)}
    - {name: seed, value: $(var seed)}
    - {name: resume_if_present, value: true}
    - {name: qavatar.method, value: $(var method)}
    - {name: train.total_steps, value: $(var steps)}
