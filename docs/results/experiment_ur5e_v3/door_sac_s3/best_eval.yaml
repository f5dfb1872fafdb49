task: door
robot: ur5e
steps: 74000
eval_episodes: 5
eval_mean_return: 100.9072945
eval_std_return: 54.57674548
eval_success_rate: 0
