task: wipe
robot: ur5e
task_version: 3
