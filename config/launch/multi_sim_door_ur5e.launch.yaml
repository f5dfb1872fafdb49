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
    param:
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: env_id, value: 0}
    - {name: seed, value: $(var seed)}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: policy_0
    namespace: ur5e_0
    param:
    - {name: seed, value: $(var seed)}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: sim_1
    namespace: ur5e_1
    param:
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: env_id, value: 1}
    - {name: seed, value: "1$(var seed)"}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: policy_1
    namespace: ur5e_1
    param:
    - {name: seed, value: "1$(var seed)"}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: eval_sim
    namespace: ur5e_eval
    param:
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: role, value: evaluation}
    - {name: env_id, value: 100}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: eval_policy
    namespace: ur5e_eval
    param:
    - {name: mode, value: deploy}
- node:
    pkg: qavatar_core
    exec: learner_node
    name: learner
    required: true
    param:
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: learner.namespaces, value: "[ur5e_0, ur5e_1]"}
    - {name: source, value: $(var source)}
    - {name: out, value: $(var out)}
    - {name: seed, value: $(var seed)}
    - {name: train.total_steps, value: $(var steps)}
