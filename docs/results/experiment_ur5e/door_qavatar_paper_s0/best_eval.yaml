task: door
robot: ur5e
steps: 82000
eval_episodes: 5
eval_mean_return: 385.0787192
eval_std_return: 40.94071632
eval_success_rate: 0
