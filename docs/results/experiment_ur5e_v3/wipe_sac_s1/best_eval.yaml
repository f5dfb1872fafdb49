task: wipe
robot: ur5e
steps: 100000
eval_episodes: 5
eval_mean_return: 132.3808312
eval_std_return: 33.60876255
eval_success_rate: 0
