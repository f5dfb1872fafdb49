test_node:
  ros__parameters:
    env_id: "three"
