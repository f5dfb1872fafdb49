test_node:
  ros__parameters:
    env_id: 7
