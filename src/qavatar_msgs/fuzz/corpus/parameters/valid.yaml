# Two sections: the wildcard applies to every node, the node's own section wins over it.
/**:
  ros__parameters:
    env_id: 1
    rate_hz: 10        # an integer where a double is declared is accepted
    mode: "lockstep"
test_node:
  ros__parameters:
    env_id: 4
    gains: [1, 2.5, 3]
    names: ["a", "b"]
    sac:
      lr: 0.0003
      enabled: true
other_node:
  ros__parameters:
    something_else: 1  # other nodes' sections are ignored
