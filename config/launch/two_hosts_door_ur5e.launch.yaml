# The two-host Door/UR5e transfer on one machine, through the discovery server at `listen`
# (loopback by default): both halves, for trying the layout before splitting it across hosts
# (docs/node_graph.md, "Across hosts"):
#   qavatar launch config/launch/two_hosts_door_ur5e.launch.yaml [listen:=ADDRESS] [steps:=N]
launch:
- arg: {name: listen, default: 127.0.0.1}
- arg: {name: port, default: "11811"}
- arg: {name: out, default: runs/graph_door_ur5e_two_hosts_s0}
- arg: {name: steps, default: "100000"}
- arg: {name: seed, default: "0"}
- include:
    file: $(dirname)/two_hosts_learner_door_ur5e.launch.yaml
    arg:
    - {name: listen, value: $(var listen)}
    - {name: port, value: $(var port)}
    - {name: out, value: $(var out)}
    - {name: steps, value: $(var steps)}
    - {name: seed, value: $(var seed)}
- include:
    file: $(dirname)/two_hosts_arm_door_ur5e.launch.yaml
    arg:
    - {name: server, value: "$(var listen):$(var port)"}
    - {name: out, value: $(var out)}
    - {name: seed, value: $(var seed)}
