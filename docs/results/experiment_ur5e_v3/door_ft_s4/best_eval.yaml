task: door
robot: ur5e
steps: 76000
eval_episodes: 5
eval_mean_return: 251.8375317
eval_std_return: 106.3692793
eval_success_rate: 0
