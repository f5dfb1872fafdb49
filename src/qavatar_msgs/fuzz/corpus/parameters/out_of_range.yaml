test_node:
  ros__parameters:
    rate_hz: 5000.0
