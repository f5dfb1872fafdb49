task: wipe
robot: ur5e
steps: 92000
eval_episodes: 5
eval_mean_return: 116.2218334
eval_std_return: 23.39774909
eval_success_rate: 0
