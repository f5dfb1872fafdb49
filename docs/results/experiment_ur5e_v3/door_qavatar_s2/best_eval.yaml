task: door
robot: ur5e
steps: 96000
eval_episodes: 5
eval_mean_return: 385.6818944
eval_std_return: 350.9710978
eval_success_rate: 0.6
