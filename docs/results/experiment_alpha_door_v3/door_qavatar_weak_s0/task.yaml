task: door
robot: ur5e
task_version: 3
