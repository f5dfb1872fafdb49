task: door
robot: ur5e
steps: 88000
eval_episodes: 5
eval_mean_return: 252.3973148
eval_std_return: 269.7395349
eval_success_rate: 0.2
