task: wipe
robot: ur5e
steps: 96000
eval_episodes: 5
eval_mean_return: 126.6458446
eval_std_return: 37.69324538
eval_success_rate: 0
