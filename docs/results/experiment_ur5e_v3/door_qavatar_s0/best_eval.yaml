task: door
robot: ur5e
steps: 86000
eval_episodes: 5
eval_mean_return: 565.600482
eval_std_return: 433.6806544
eval_success_rate: 0.6
