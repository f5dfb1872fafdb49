task: door
robot: ur5e
steps: 86000
eval_episodes: 5
eval_mean_return: 932.7243582
eval_std_return: 34.36228882
eval_success_rate: 1
