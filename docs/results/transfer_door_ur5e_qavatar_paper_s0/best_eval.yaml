task: door
robot: ur5e
steps: 20000
eval_episodes: 5
eval_mean_return: 32.45913347
eval_std_return: 4.187225426
eval_success_rate: 0
