test_node:
  ros__parameters:
    env_id: 2
    env_idd: 3
