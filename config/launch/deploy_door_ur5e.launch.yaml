# Run a trained UR5e Door policy without a learner: the sim in realtime (as hardware would
# run), a deploy-mode policy node (deterministic actions, one policy per episode) and the
# weights node publishing the model of a run directory:
#   qavatar launch config/launch/deploy_door_ur5e.launch.yaml policy:=runs/NAME/best
launch:
- arg: {name: policy, description: "a SAC checkpoint or a directory holding sac.ckpt"}
- arg: {name: mode, default: realtime}
- arg: {name: episodes, default: "5"}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: sim
    namespace: ur5e
    enclave: /ur5e/sim   # DDS-Security when ROS_SECURITY_ENABLE=true (docs/security.md)
    required: true
    param:
    - from: $(dirname)/../graph_door_ur5e.yaml
    - {name: learner_protocol, value: false}
    - {name: mode, value: $(var mode)}
    - {name: episodes, value: $(var episodes)}
- node:
    pkg: qavatar_core
    exec: policy_node
    name: policy
    namespace: ur5e
    enclave: /ur5e/policy
    param:
    - {name: mode, value: deploy}
- node:
    pkg: qavatar_core
    exec: weights_node
    name: weights
    enclave: /weights
    param:
    - {name: policy, value: $(var policy)}
