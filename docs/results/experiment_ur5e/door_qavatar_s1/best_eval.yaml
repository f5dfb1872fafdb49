task: door
robot: ur5e
steps: 98000
eval_episodes: 5
eval_mean_return: 273.2860186
eval_std_return: 30.59130414
eval_success_rate: 0
