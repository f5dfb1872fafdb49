task: door
robot: ur5e
steps: 44000
eval_episodes: 5
eval_mean_return: 348.0036231
eval_std_return: 193.5652728
eval_success_rate: 0.4
